#!/usr/bin/env bash
# `cagelab snapshot` renders offscreen: the size asked for, the character in the middle, the
# background in the corners, a weight view; bad arguments fail with a message.
# Args: $1 cagelab, $2 tests/data, $3 shared data, $4 assets. Exit 77 = skipped (no display).
set -u
exe=$1
assets=$4
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$exe" snapshot --mesh "$assets/character.obj" --cage "$assets/cage.obj" --size 320x240 -o "$tmp/a.png" >"$tmp/out" 2>&1
rc=$?
if [ $rc -eq 3 ] && [ -z "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then echo "skipped: no display ($(cat "$tmp/out"))"; exit 77; fi
cat "$tmp/out"
[ $rc -eq 0 ] || { echo "snapshot exited with $rc"; exit 1; }
[ "$(python3 "$here/png_info.py" "$tmp/a.png")" = "320 240" ] || { echo "wrong size"; exit 1; }
corner=$(python3 "$here/png_info.py" "$tmp/a.png" --pixel 1 1)
middle=$(python3 "$here/png_info.py" "$tmp/a.png" --pixel 160 130)
echo "corner $corner, middle $middle"
[ "$corner" != "$middle" ] || { echo "the middle looks like the background"; exit 1; }

# Weight view of handle 0, transparent background.
"$exe" snapshot --mesh "$assets/character.obj" --cage "$assets/cage.obj" --size 200x150 --show-weights 0,1 \
  --transparent -o "$tmp/w.png" || exit 1
alpha=$(python3 "$here/png_info.py" "$tmp/w.png" --pixel 0 0 | cut -d' ' -f4)
[ "$alpha" = "0" ] || { echo "transparent corner has alpha $alpha"; exit 1; }

# Errors: a message naming the problem and a non-zero exit.
expect_fail() {
  local what=$1
  shift
  if "$@" >"$tmp/err" 2>&1; then echo "expected failure: $what"; exit 1; fi
  grep -q -- "$what" "$tmp/err" || { echo "message should mention '$what':"; cat "$tmp/err"; exit 1; }
}
expect_fail "missing.obj" "$exe" snapshot --mesh "$tmp/missing.obj" --cage "$assets/cage.obj" -o "$tmp/x.png"
expect_fail "out of range" "$exe" snapshot --mesh "$assets/character.obj" --cage "$assets/cage.obj" --show-weights 5000 -o "$tmp/x.png"
expect_fail "WxH" "$exe" snapshot --mesh "$assets/character.obj" --cage "$assets/cage.obj" --size big -o "$tmp/x.png"
[ ! -e "$tmp/x.png" ] || { echo "a failed snapshot wrote a file"; exit 1; }
exit 0
