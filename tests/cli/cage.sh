#!/usr/bin/env bash
# `cagelab cage`: a cage for the bundled character in each output format, checked with `cagelab info`
# (closed, manifold, outward, no character vertex outside) and its vertex count near the target; bad
# input fails with one line and writes nothing; then every character of the shared data (exit 77, a
# skip, when it is absent).
# Args: $1 = cagelab executable, $2 = tests/data, $3 = shared data, $4 = assets.
set -u
exe="$1"
shared="$3"
assets="$4"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

source "$(dirname "$0")/check_lib.sh"

vertex_count() {  # vertex_count FILE: from `cagelab info`
  "$exe" info "$1" | sed -n 's/^.*: \([0-9]*\) vertices, .*$/\1/p' | head -1
}

# cage_ok CHARACTER CAGE TARGET: generated, valid and near the target.
cage_ok() {
  local info
  info=$("$exe" info "$2") || return 1  # the cage's own checks
  grep -q "closed, manifold, consistently oriented, outward" <<<"$info" || { echo "$info"; return 1; }
  info=$("$exe" info "$1" --cage "$2") || return 1
  grep -q " 0 of [0-9]* vertices outside" <<<"$info" || { echo "$info"; return 1; }
  local n
  n=$(vertex_count "$2")
  [ -n "$n" ] && [ $((4 * n)) -ge $((3 * $3)) ] && [ $((4 * n)) -le $((5 * $3)) ] || { echo "$n vertices"; return 1; }
}

character="$assets/character.obj"
check "cage of the bundled character (.obj)" "$exe" cage --mesh "$character" -o "$tmp/c.obj"
check "it is valid, 150 vertices within 25%" cage_ok "$character" "$tmp/c.obj" 150
check "--vertices 60 --offset 0.01 as .ply" "$exe" cage --mesh "$character" --vertices 60 --offset 0.01 -o "$tmp/c.ply"
check "it is valid, 60 vertices within 25%" cage_ok "$character" "$tmp/c.ply" 60
check "--resolution 80 as .off" "$exe" cage --mesh "$character" --resolution 80 -o "$tmp/c.off"
check "it is valid" cage_ok "$character" "$tmp/c.off" 150
# From a scene file: its character, picked by name, or by number with --fbx-character.
check "a scene with the bundled character (.fbx)" \
  "$exe" export-scene --mesh "$character" --cage "$assets/cage.obj" -o "$tmp/scene.fbx"
check "cage of the scene's character (--fbx)" "$exe" cage --fbx "$tmp/scene.fbx" --vertices 100 -o "$tmp/fbx.obj"
check "it is valid around the character, 100 vertices within 25%" cage_ok "$character" "$tmp/fbx.obj" 100
check "--fbx-character 0 picks the first mesh" "$exe" cage --fbx "$tmp/scene.fbx" --fbx-character 0 --vertices 100 \
  -o "$tmp/fbx0.obj"
check "the same cage" cmp -s "$tmp/fbx.obj" "$tmp/fbx0.obj"

# fails_cleanly WORDS ARGS...: exit non-zero, one line on stderr naming WORDS, no output file.
fails_cleanly() {
  local words="$1"
  shift
  rm -f "$tmp/bad.obj"
  local err rc
  err=$("$exe" cage "$@" -o "$tmp/bad.obj" 2>&1 >/dev/null)
  rc=$?
  [ $rc -ne 0 ] || { echo "exit 0"; return 1; }
  [ ! -e "$tmp/bad.obj" ] || { echo "wrote $tmp/bad.obj"; return 1; }
  [ "$(grep -vc '^generating' <<<"$err")" -eq 1 ] || { echo "not one line: $err"; return 1; }
  grep -qi -- "$words" <<<"$err" || { echo "no '$words' in: $err"; return 1; }
}
: > "$tmp/empty.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n' > "$tmp/nan.obj"
check "an empty mesh fails cleanly" fails_cleanly "empty.obj" --mesh "$tmp/empty.obj"
check "a NaN coordinate fails cleanly" fails_cleanly "nan" --mesh "$tmp/nan.obj"
check "a target below the minimum fails cleanly" fails_cleanly "at least 8" --mesh "$character" --vertices 5
check "a missing file fails cleanly" fails_cleanly "missing.obj" --mesh "$tmp/missing.obj"
check "neither --mesh nor --fbx fails cleanly" fails_cleanly "--mesh or --fbx"
printf 'not a scene: { 3.14 "\n%.0s' $(seq 150) > "$tmp/bad.fbx"
check "a malformed scene fails cleanly" fails_cleanly "bad.fbx" --fbx "$tmp/bad.fbx"
check "a scene mesh number out of range fails cleanly" fails_cleanly "7" --fbx "$tmp/scene.fbx" --fbx-character 7
cp "$tmp/c.obj" "$tmp/keep.obj"
check "a failed run leaves an existing output alone" \
  bash -c "! '$exe' cage --mesh '$character' --vertices 5 -o '$tmp/keep.obj' 2>/dev/null && cmp -s '$tmp/c.obj' '$tmp/keep.obj'"

if [ ! -d "$shared" ]; then
  echo "SKIPPED: the shared data ($shared) is absent"
  [ $fails -eq 0 ] && exit 77
  exit 1
fi
for rel in arm/arm.obj manhead/ManHead.obj ogre/Ogre.obj spikybox/SpikyBox.obj; do
  [ -f "$shared/$rel" ] || { echo "SKIPPED: $shared/$rel is absent"; continue; }
  out="$tmp/$(basename "$rel" .obj)_cage.obj"
  check "cage of $rel" "$exe" cage --mesh "$shared/$rel" -o "$out"
  check "it is valid" cage_ok "$shared/$rel" "$out" 150
done
finish "cagelab cage OK"
