#!/usr/bin/env bash
# `cagelab fit-pose`: pins taken from a deformation of the character under a translated cage give back
# that cage; locked cage vertices stay at rest; bad pins files fail with one line naming the file and
# line, and write nothing.
# Args: $1 = cagelab executable, $2 = tests/data.
set -u
exe="$1"
data="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "$0")/check_lib.sh"

scene=(--mesh "$data/compare/character.obj" --cage "$data/compare/cage.obj" --threads 2)
# The truth: the cage moved by (0.25, -0.1, 0.4), and the character deformed by it.
awk '/^v / { printf "v %.17g %.17g %.17g\n", $2 + 0.25, $3 - 0.1, $4 + 0.4; next } { print }' \
  "$data/compare/cage.obj" > "$tmp/moved.obj"
"$exe" deform "${scene[@]}" --pose "$tmp/moved.obj" -o "$tmp/truth.obj" 2> "$tmp/err" || { cat "$tmp/err"; exit 1; }
# Pins: every seventh character vertex at its true position, with a comment and a blank line.
awk 'BEGIN { print "# vertex x y z" } /^v / { if (n % 7 == 0) print n + 0, $2, $3, $4; n++ } END { print "" }' \
  "$tmp/truth.obj" > "$tmp/pins.txt"

"$exe" fit-pose "${scene[@]}" --targets "$tmp/pins.txt" -o "$tmp/fitted.obj" 2> "$tmp/err" ||
  { fail "fit-pose"; cat "$tmp/err"; }
# Same vertex count as the cage, each within 1e-7 of the moved cage.
paste <(grep '^v ' "$tmp/fitted.obj") <(grep '^v ' "$tmp/moved.obj") |
  awk 'function abs(x) { return x < 0 ? -x : x }
       { n++; for (i = 2; i <= 4; i++) if (abs($i - $(i + 4)) > 1e-7) bad++ }
       END { exit !(n == 8 && bad == 0) }' && echo "ok: fitted pose = moved cage" || fail "fitted pose differs"
grep -q '^f ' "$tmp/fitted.obj" || fail "the fitted pose has no faces"

# Locked cage vertices 0 and 3 stay at rest.
"$exe" fit-pose "${scene[@]}" --targets "$tmp/pins.txt" --lock 0,3 -o "$tmp/locked.obj" 2> "$tmp/err" ||
  { fail "fit-pose --lock"; cat "$tmp/err"; }
for i in 1 4; do
  [ "$(grep '^v ' "$tmp/locked.obj" | sed -n ${i}p | awk '{ printf "%.12g %.12g %.12g", $2, $3, $4 }')" = \
    "$(grep '^v ' "$data/compare/cage.obj" | sed -n ${i}p | awk '{ printf "%.12g %.12g %.12g", $2, $3, $4 }')" ] ||
    fail "locked cage vertex $((i - 1)) moved"
done

# Bad pins: one line naming the file and line, non-zero exit, nothing written.
bad() {  # name, expected message part, file contents
  printf '%b' "$3" > "$tmp/$1.txt"
  mkdir -p "$tmp/out"
  if "$exe" fit-pose "${scene[@]}" --targets "$tmp/$1.txt" -o "$tmp/out/pose.obj" 2> "$tmp/err"; then
    fail "$1: accepted"
  fi
  grep -qF "$tmp/$1.txt$2" "$tmp/err" && [ "$(wc -l < "$tmp/err")" -eq 1 ] || { fail "$1: message"; cat "$tmp/err"; }
  [ -z "$(ls -A "$tmp/out")" ] || fail "$1: left $(ls -A "$tmp/out")"
}
bad range ":2: vertex index 62 out of range (62 vertices)" "0 0 0 0\n62 0 0 0\n"
bad nan ":1: coordinate 'nan' is not finite" "0 0 nan 0\n"
bad inf ":3: coordinate '-inf' is not finite" "0 0 0 0\n\n1 -inf 0 0\n"
bad duplicate ":3: vertex 4 pinned twice (first on line 1)" "4 0 0 0\n5 0 0 0\n4 1 1 1\n"
bad malformed ":1: expected x y z after vertex index 2" "2 0.5 0.5\n"
bad empty ": no pins" "# nothing here\n\n"
mkdir -p "$tmp/out"
"$exe" fit-pose "${scene[@]}" --targets "$tmp/pins.txt" --lock 8 -o "$tmp/out/pose.obj" 2> "$tmp/err" &&
  fail "--lock 8 accepted (8 cage vertices)"
grep -q "out of range" "$tmp/err" || { fail "--lock 8: message"; cat "$tmp/err"; }
[ -z "$(ls -A "$tmp/out")" ] || fail "--lock 8: left $(ls -A "$tmp/out")"

finish "all ok"
