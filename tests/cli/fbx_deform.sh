#!/usr/bin/env bash
# `cagelab deform --fbx F` gives the same character as `--mesh M --cage C` for the OBJs the scene
# was made from (to the 6 decimals ASCII FBX stores), and fails cleanly on a rejected file.
set -euo pipefail
exe=$1
assets=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$exe" export-scene --mesh "$assets/character.obj" --cage "$assets/cage.obj" -o "$tmp/scene.fbx"
# A posed cage: the rest cage stretched 10% upwards and shifted sideways.
awk '/^v /{printf "v %.17g %.17g %.17g\n", $2 + 0.05, $3 * 1.1, $4; next} {print}' "$assets/cage.obj" > "$tmp/pose.obj"

"$exe" deform --mesh "$assets/character.obj" --cage "$assets/cage.obj" --pose "$tmp/pose.obj" --coords mvc \
  -o "$tmp/ref.obj"
"$exe" deform --fbx "$tmp/scene.fbx" --pose "$tmp/pose.obj" --coords mvc -o "$tmp/fbx.obj"

# Same vertex count and order, positions within 1e-5 of the bounding-box diagonal (~2.5 units).
paste -d' ' <(grep '^v ' "$tmp/ref.obj") <(grep '^v ' "$tmp/fbx.obj") | awk '
  { n++; for (a = 2; a <= 4; a++) { d = $a - $(a + 4); if (d < 0) d = -d; if (d > m) m = d } }
  END { printf "%d vertices, largest difference %g\n", n, m; exit !(n > 0 && m < 2.5e-5) }'
[ "$(grep -c '^v ' "$tmp/ref.obj")" = "$(grep -c '^v ' "$tmp/fbx.obj")" ] || { echo "FAIL: vertex counts"; exit 1; }
cmp <(grep '^f ' "$tmp/ref.obj") <(grep '^f ' "$tmp/fbx.obj") || { echo "FAIL: faces differ"; exit 1; }

# The same through GLB, and a garbage scene file.
"$exe" export-scene --mesh "$assets/character.obj" --cage "$assets/cage.obj" -o "$tmp/scene.glb"
"$exe" deform --fbx "$tmp/scene.glb" --pose "$tmp/pose.obj" --coords mvc -o "$tmp/glb.obj"
cmp <(grep '^f ' "$tmp/ref.obj") <(grep '^f ' "$tmp/glb.obj") || { echo "FAIL: glb faces differ"; exit 1; }
printf 'not a scene: { 3.14 "\n%.0s' $(seq 150) > "$tmp/bad.fbx"
if "$exe" deform --fbx "$tmp/bad.fbx" --pose "$tmp/pose.obj" --coords mvc -o "$tmp/bad.obj" 2> "$tmp/err.txt"; then
  echo "FAIL: garbage accepted"; exit 1
fi
grep -q "bad.fbx" "$tmp/err.txt" || { echo "FAIL: message does not name the file"; cat "$tmp/err.txt"; exit 1; }
[ ! -e "$tmp/bad.obj" ] || { echo "FAIL: output written after a failed load"; exit 1; }
echo "ok"
