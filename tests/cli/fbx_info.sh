#!/usr/bin/env bash
# `cagelab info` on scene files made from the default scene: nodes, meshes and their counts; a file
# that assimp rejects fails with its name.
set -euo pipefail
exe=$1
assets=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

nv_char=$(grep -c '^v ' "$assets/character.obj")
nf_char=$(grep -c '^f ' "$assets/character.obj")
nv_cage=$(grep -c '^v ' "$assets/cage.obj")
nf_cage=$(grep -c '^f ' "$assets/cage.obj")

for ext in fbx glb dae; do
  "$exe" export-scene --mesh "$assets/character.obj" --cage "$assets/cage.obj" -o "$tmp/scene.$ext"
  out=$("$exe" info "$tmp/scene.$ext")
  echo "$out"
  grep -q "Character.*: $nv_char vertices, $nf_char faces" <<<"$out" || { echo "FAIL: $ext character counts"; exit 1; }
  grep -q "Cage.*: $nv_cage vertices, $nf_cage faces" <<<"$out" || { echo "FAIL: $ext cage counts"; exit 1; }
  grep -q "character: \[[0-9]*\] Character" <<<"$out" || { echo "FAIL: $ext character pick"; exit 1; }
  grep -q "cage: \[[0-9]*\] Cage" <<<"$out" || { echo "FAIL: $ext cage pick"; exit 1; }
done

# Upper-case extension, same file.
cp "$tmp/scene.fbx" "$tmp/SCENE.FBX"
"$exe" info "$tmp/SCENE.FBX" | grep -q "$nv_cage vertices" || { echo "FAIL: .FBX"; exit 1; }

# Garbage named .fbx: non-zero exit, message naming the file.
printf 'not a scene: { 3.14 "\n%.0s' $(seq 150) > "$tmp/bad.fbx"
if "$exe" info "$tmp/bad.fbx" 2> "$tmp/err.txt"; then echo "FAIL: garbage accepted"; exit 1; fi
grep -q "bad.fbx" "$tmp/err.txt" || { echo "FAIL: message does not name the file"; cat "$tmp/err.txt"; exit 1; }
echo "ok"
