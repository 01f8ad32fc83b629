#!/usr/bin/env bash
# cagelab export-frames: duration × fps + 1 files named so they sort, frames at keyframe times equal the
# keyframes, a frame between keyframes is the interpolated cage pose, and the character of frame k is
# what `cagelab deform` makes of the cage pose of frame k. Bad input exits non-zero with one line.
# Args: $1 cagelab executable, $2 tests/data, $3 ../shared/data, $4 assets.
set -u
exe=$1 data=$2 shared=$3 assets=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

[ -f "$assets/character.obj" ] && [ -f "$assets/cage.obj" ] || fail "the bundled assets are missing from $assets"

# Largest absolute difference between the vertex coordinates of two OBJ files ("inf" when the vertex
# counts differ).
max_vertex_diff() {
  awk '
    FNR == 1 { file++ }
    $1 == "v" { n[file]++; for (i = 2; i <= 4; i++) c[file, n[file], i] = $i }
    END {
      if (n[1] != n[2] || n[1] == 0) { print "inf"; exit }
      m = 0
      for (v = 1; v <= n[1]; v++)
        for (i = 2; i <= 4; i++) { d = c[1, v, i] - c[2, v, i]; if (d < 0) d = -d; if (d > m) m = d }
      printf "%.3g\n", m
    }' "$1" "$2"
}

# True when $1 <= $2 (floating point).
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a != "inf" && a + 0 <= b + 0) }'; }

# ---- the bundled character and cage with a 1.5 s, 4-keyframe animation, at 4 fps: 7 frames ----
anim="$data/anim/default_wave.txt"
out="$tmp/wave"
"$exe" export-frames --mesh "$assets/character.obj" --cage "$assets/cage.obj" --anim "$anim" --coords mvc \
  --fps 4 --what both -o "$out" --prefix wave > "$tmp/log" 2> "$tmp/err" || {
  cat "$tmp/err" >&2
  fail "export-frames on the bundled scene"
}
expected_char=""
expected_cage=""
for k in 0 1 2 3 4 5 6; do
  t=$(awk -v k=$k 'BEGIN { printf "%.3f", k / 4 }')
  expected_char+="wave_000${k}_${t}.obj "
  expected_cage+="wave_cage_000${k}_${t}.obj "
done
got_char=$(cd "$out" && ls wave_0*.obj | tr '\n' ' ')
got_cage=$(cd "$out" && ls wave_cage_*.obj | tr '\n' ' ')
[ "$got_char" = "$expected_char" ] || fail "character files: got '$got_char', expected '$expected_char'"
[ "$got_cage" = "$expected_cage" ] || fail "cage files: got '$got_cage', expected '$expected_cage'"
[ "$(ls "$out" | wc -l)" -eq 14 ] || fail "expected 14 files in $out"
grep -q "wrote 7 frames (14 files)" "$tmp/log" || fail "summary line: $(cat "$tmp/log")"

# The keyframes exported on their own are the every-frame files at their times (0, 0.5, 1, 1.5 s).
"$exe" export-frames --mesh "$assets/character.obj" --cage "$assets/cage.obj" --anim "$anim" --keyframes-only \
  --what cage -o "$tmp/keys" --prefix wave > /dev/null 2> "$tmp/err" || {
  cat "$tmp/err" >&2
  fail "export-frames --keyframes-only"
}
[ "$(ls "$tmp/keys" | wc -l)" -eq 4 ] || fail "expected 4 keyframe files, got: $(ls "$tmp/keys")"
for k in 0 1 2 3; do
  t=$(awk -v k=$k 'BEGIN { printf "%.3f", k / 2 }')
  key="$tmp/keys/wave_cage_000${k}_${t}.obj"
  frame="$out/wave_cage_000$((2 * k))_${t}.obj"
  [ -f "$key" ] || fail "missing $key"
  cmp -s "$key" "$frame" || fail "keyframe $k differs from frame $((2 * k)) at $t s"
done
# Keyframe 0 is the rest cage.
d=$(max_vertex_diff "$tmp/keys/wave_cage_0000_0.000.obj" "$assets/cage.obj")
le "$d" 0 || fail "keyframe 0 is not the rest cage (max difference $d)"
# Frame 3 (0.75 s) is halfway between keyframes 1 and 2 (linear interpolation).
awk '
  FNR == 1 { file++ }
  $1 == "v" { n[file]++; for (i = 2; i <= 4; i++) c[file, n[file], i] = $i }
  END {
    for (v = 1; v <= n[1]; v++)
      printf "v %.17g %.17g %.17g\n", (c[1,v,2] + c[2,v,2]) / 2, (c[1,v,3] + c[2,v,3]) / 2, (c[1,v,4] + c[2,v,4]) / 2
  }
' "$tmp/keys/wave_cage_0001_0.500.obj" "$tmp/keys/wave_cage_0002_1.000.obj" > "$tmp/half.obj"
d=$(max_vertex_diff "$tmp/half.obj" "$out/wave_cage_0003_0.750.obj")
le "$d" 1e-12 || fail "frame 3 is not halfway between keyframes 1 and 2 (max difference $d)"
# The character of frame 3 is the core's deformation by its cage pose.
for f in wave_0003_0.750; do
  cage_pose="$out/${f/wave_/wave_cage_}.obj"
  "$exe" deform --mesh "$assets/character.obj" --cage "$assets/cage.obj" --pose "$cage_pose" --coords mvc \
    -o "$tmp/deformed.obj" 2> "$tmp/err" || {
    cat "$tmp/err" >&2
    fail "cagelab deform of $cage_pose"
  }
  d=$(max_vertex_diff "$tmp/deformed.obj" "$out/$f.obj")
  le "$d" 1e-9 || fail "$f differs from the deformation of its cage pose (max difference $d)"
done

# ---- PLY output and the smooth interpolation ----
"$exe" export-frames --mesh "$assets/character.obj" --cage "$assets/cage.obj" --anim "$anim" --fps 2 \
  --what cage --format ply --interpolation smooth -o "$tmp/ply" > /dev/null 2> "$tmp/err" || {
  cat "$tmp/err" >&2
  fail "export-frames --format ply"
}
[ "$(ls "$tmp/ply" | wc -l)" -eq 4 ] || fail "expected 4 PLY files, got: $(ls "$tmp/ply")"
head -c 3 "$tmp/ply/default_wave_cage_0001_0.500.ply" | grep -q ply || fail "not a PLY file"

# ---- errors: non-zero exit, one line on stderr naming the problem ----
expect_error() {
  local what=$1 pattern=$2
  shift 2
  if "$exe" "$@" > /dev/null 2> "$tmp/err"; then fail "$what: succeeded"; fi
  [ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "$what: expected one line on stderr, got: $(cat "$tmp/err")"
  grep -q -- "$pattern" "$tmp/err" || fail "$what: '$pattern' not in: $(cat "$tmp/err")"
}
expect_error "animation for another cage" "anim_other_cage.txt" export-frames --mesh "$data/tetra.obj" \
  --cage "$data/tetra.obj" --anim "$data/bad/anim_other_cage.txt" --what cage -o "$tmp/bad"
expect_error "malformed animation" "anim_nan_time.txt:2:" export-frames --mesh "$data/tetra.obj" \
  --cage "$data/tetra.obj" --anim "$data/bad/anim_nan_time.txt" --what cage -o "$tmp/bad"
expect_error "missing animation" "no_such_anim.txt" export-frames --mesh "$data/tetra.obj" --cage "$data/tetra.obj" \
  --anim "$tmp/no_such_anim.txt" --what cage -o "$tmp/bad"
expect_error "bad --what" "--what" export-frames --mesh "$data/tetra.obj" --cage "$data/tetra.obj" --anim "$anim" \
  --what everything -o "$tmp/bad"
if "$exe" export-frames --mesh "$data/tetra.obj" --cage "$data/tetra.obj" --anim "$anim" --fps 0 -o "$tmp/bad" \
  > /dev/null 2>&1; then fail "--fps 0 accepted"; fi
[ ! -e "$tmp/bad" ] || [ -z "$(ls -A "$tmp/bad")" ] || fail "a failed export wrote files"

# ---- the research arm (3 keyframes over 3 s): 31 frames at 10 fps ----
arm="$shared/arm"
if [ ! -d "$shared" ]; then
  echo "skipped: $shared is absent; the bundled scene passed, the arm animation was not exported"
  exit 77
fi
[ -f "$arm/arm_cageAnim.txt" ] || fail "$arm/arm_cageAnim.txt is missing from the shared data"
"$exe" export-frames --mesh "$arm/arm.obj" --cage "$arm/arm_cage.obj" --anim "$arm/arm_cageAnim.txt" --fps 10 \
  --what both -o "$tmp/arm" > /dev/null 2> "$tmp/err" || {
  cat "$tmp/err" >&2
  fail "export-frames on the arm"
}
[ "$(ls "$tmp/arm"/arm_cageAnim_0*.obj | wc -l)" -eq 31 ] || fail "expected 31 arm character frames"
[ "$(ls "$tmp/arm"/arm_cageAnim_cage_*.obj | wc -l)" -eq 31 ] || fail "expected 31 arm cage frames"
[ -f "$tmp/arm/arm_cageAnim_0030_3.000.obj" ] || fail "missing the last arm frame"
"$exe" deform --mesh "$arm/arm.obj" --cage "$arm/arm_cage.obj" --pose "$tmp/arm/arm_cageAnim_cage_0007_0.700.obj" \
  --coords mvc -o "$tmp/arm7.obj" 2> "$tmp/err" || {
  cat "$tmp/err" >&2
  fail "cagelab deform on the arm"
}
d=$(max_vertex_diff "$tmp/arm7.obj" "$tmp/arm/arm_cageAnim_0007_0.700.obj")
le "$d" 1e-9 || fail "arm frame 7 differs from the deformation of its cage pose (max difference $d)"
echo "export-frames: ok"
