#!/usr/bin/env bash
# `cagelab view --mesh M` without a cage opens the character alone (Generate cage… then makes its
# cage); --weights or --pose without --cage fail with one line before any window opens.
# Args: $1 cagelab, $2 tests/data, $3 shared data, $4 assets. Exit 77 = skipped (no display).
set -u
exe=$1
assets=$4
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export XDG_CONFIG_HOME=$tmp/config XDG_STATE_HOME=$tmp/state

for opt in --weights --pose; do
  "$exe" view --mesh "$assets/character.obj" $opt "$tmp/x.txt" --no-config >"$tmp/out" 2>&1
  rc=$?
  [ $rc -ne 0 ] || { echo "FAIL: $opt without --cage exited 0"; exit 1; }
  grep -q -- "--weights and --pose need --cage" "$tmp/out" || { echo "FAIL: $opt message"; cat "$tmp/out"; exit 1; }
done

"$exe" view --mesh "$assets/character.obj" --no-config --quit-after-frames 3 --screenshot "$tmp/window.png" \
  --window-size 1280x800 >"$tmp/out" 2>&1
rc=$?
if [ $rc -eq 3 ] && [ -z "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then echo "skipped: no display ($(cat "$tmp/out"))"; exit 77; fi
cat "$tmp/out"
[ $rc -eq 0 ] || { echo "FAIL: cagelab view --mesh alone exited with $rc"; exit 1; }
grep -q "character character.obj: [0-9]* vertices" "$tmp/out" || { echo "FAIL: the character was not loaded"; exit 1; }
python3 "$here/png_info.py" "$tmp/window.png" --centre-differs || { echo "FAIL: nothing drawn in the window's middle"; exit 1; }
echo "cagelab view with a character alone OK"
