#!/usr/bin/env bash
# cagelab render: 1 s of the bundled wave animation at 10 fps gives 11 PNG frames (0 to 1 s
# inclusive) with the character in the middle of the picture, and an MP4 that decodes to 11 frames.
# Bad input exits non-zero with one line. Exit 77 when there is no display, or no ffmpeg for the MP4.
# Args: $1 cagelab executable, $2 tests/data, $3 ../shared/data, $4 assets.
set -u
exe=$1 data=$2 assets=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

[ -f "$assets/character.obj" ] && [ -f "$assets/cage.obj" ] || fail "the bundled assets are missing from $assets"

# The first second of the wave (keyframes at 0, 0.5, 1, 1.5 s): keep the keyframes up to 1 s.
anim="$tmp/wave_1s.txt"
awk '
  $1 == "k" { n++; keep[n] = ($2 + 0 <= 1.0); if (keep[n]) print; next }
  $1 == "c" { if (keep[$2 + 1]) print; next }
' "$data/anim/default_wave.txt" > "$anim"
[ "$(grep -c '^k' "$anim")" -eq 3 ] || fail "could not cut the wave animation to 1 s"

scene=(--mesh "$assets/character.obj" --cage "$assets/cage.obj" --anim "$anim")
"$exe" render "${scene[@]}" --fps 10 --size 160x120 -o "$tmp/frames" > "$tmp/log" 2> "$tmp/err"
rc=$?
if [ $rc -eq 3 ] && [ -z "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  echo "skipped: no display ($(head -1 "$tmp/err")); run under xvfb-run"
  exit 77
fi
[ $rc -eq 0 ] || {
  cat "$tmp/err" >&2
  fail "render -o exited $rc"
}
[ "$(ls "$tmp/frames" | wc -l)" -eq 11 ] || fail "expected 11 frames, got: $(ls "$tmp/frames")"
for k in 00000 00005 00010; do [ -f "$tmp/frames/frame_$k.png" ] || fail "missing frame_$k.png"; done
grep -q "rendered 11 frames" "$tmp/log" || fail "summary line: $(cat "$tmp/log")"
grep -q "rendering frame 11/11" "$tmp/err" || fail "no progress on stderr: $(cat "$tmp/err")"

# The middle of a frame differs from its corner (the background): the character is drawn there.
python3 "$(dirname "$0")/png_info.py" "$tmp/frames/frame_00005.png" --centre-differs ||
  fail "frame 5 has only background pixels in the middle"

# Errors: one line on stderr, non-zero exit.
expect_error() {
  local what=$1 pattern=$2
  shift 2
  if "$exe" "$@" > /dev/null 2> "$tmp/err"; then fail "$what: succeeded"; fi
  [ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "$what: expected one line on stderr, got: $(cat "$tmp/err")"
  grep -q -- "$pattern" "$tmp/err" || fail "$what: '$pattern' not in: $(cat "$tmp/err")"
}
expect_error "no output" "-o" render "${scene[@]}"
expect_error "odd video size" "even" render "${scene[@]}" --size 161x120 --video "$tmp/odd.mp4"
expect_error "animation for another cage" "anim_other_cage.txt" render --mesh "$data/tetra.obj" \
  --cage "$data/tetra.obj" --anim "$data/bad/anim_other_cage.txt" -o "$tmp/bad"

# ---- MP4 through ffmpeg ----
if ! command -v ffmpeg > /dev/null; then
  expect_error "video without ffmpeg" "ffmpeg" render "${scene[@]}" --size 160x120 --video "$tmp/out.mp4"
  echo "skipped: ffmpeg is not on PATH; the PNG frames passed, the MP4 was not rendered"
  exit 77
fi
"$exe" render "${scene[@]}" --fps 10 --size 160x120 --video "$tmp/out.mp4" > /dev/null 2> "$tmp/err" || {
  cat "$tmp/err" >&2
  fail "render --video"
}
[ -s "$tmp/out.mp4" ] || fail "no MP4 written"
ls "$tmp" | grep -q partial && fail "a temporary video was left behind"
if command -v ffprobe > /dev/null; then
  n=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 \
    "$tmp/out.mp4")
  [ "$n" = 11 ] || fail "the MP4 decodes to '$n' frames, expected 11"
  codec=$(ffprobe -v error -select_streams v:0 -show_entries stream=codec_name,pix_fmt -of csv=p=0 "$tmp/out.mp4")
  [ "$codec" = "h264,yuv420p" ] || fail "the MP4 is '$codec', expected h264,yuv420p"
else
  echo "note: ffprobe is not on PATH; the MP4's frame count was not checked" >&2
fi
echo "render: ok"
