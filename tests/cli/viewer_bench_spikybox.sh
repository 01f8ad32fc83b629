#!/usr/bin/env bash
# `cagelab view --bench-frames N` drags a few handles of the 60k-vertex SpikyBox and reports the
# median frame time. Needs ../shared/data (skipped without it).
# Args: $1 cagelab, $2 tests/data, $3 shared data, $4 assets. Exit 77 = skipped.
set -u
exe=$1
data=$3/spikybox
[ -d "$3" ] || { echo "skipped: $3 is absent"; exit 77; }
[ -f "$data/SpikyBox.obj" ] || { echo "$data/SpikyBox.obj is missing from the shared data"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$exe" view --mesh "$data/SpikyBox.obj" --cage "$data/spikybox_cage_tri.obj" --bench-frames 40 --no-config \
  >"$tmp/out" 2>&1
rc=$?
if [ $rc -eq 3 ] && [ -z "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then echo "skipped: no display ($(cat "$tmp/out"))"; exit 77; fi
cat "$tmp/out"
[ $rc -eq 0 ] || exit 1
grep -q "^bench: 40 frames" "$tmp/out" || { echo "no bench line"; exit 1; }
