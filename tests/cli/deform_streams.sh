#!/usr/bin/env bash
# `cagelab deform` and `cagelab weights` stream: on the bundled character (many blocks of rows) the
# streamed deformation equals the one from the saved weights byte for byte, for each type of the table;
# a failed run leaves no file behind.
# Args: $1 = cagelab executable, $4 = assets.
set -u
exe="$1"
assets="$4"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "$0")/check_lib.sh"

scene=(--mesh "$assets/character.obj" --cage "$assets/cage.obj" --threads 2 --grid 16)
pose="$tmp/pose.obj"
# The cage stretched along x: a pose with the cage's faces.
awk '/^v / { printf "v %.17g %s %s\n", $2 * 1.2, $3, $4; next } { print }' "$assets/cage.obj" > "$pose"

for t in $("$exe" coords --tokens); do
  "$exe" weights "${scene[@]}" --coords "$t" -o "$tmp/w_$t.txt" 2> "$tmp/err" || { fail "weights --coords $t"; cat "$tmp/err"; continue; }
  "$exe" deform "${scene[@]}" --coords "$t" --pose "$pose" -o "$tmp/streamed_$t.ply" 2> "$tmp/err" ||
    { fail "deform --coords $t"; cat "$tmp/err"; continue; }
  "$exe" deform "${scene[@]}" --coords "$t" --weights "$tmp/w_$t.txt" --pose "$pose" -o "$tmp/stored_$t.ply" 2> "$tmp/err" ||
    { fail "deform --weights ($t)"; cat "$tmp/err"; continue; }
  cmp -s "$tmp/streamed_$t.ply" "$tmp/stored_$t.ply" && echo "ok: $t streamed = stored" || fail "$t: streamed deform differs"
done

# A cage turned inside out fails before anything is written, and leaves no temporary file.
mkdir "$tmp/out"
awk '/^f / { print "f", $2, $4, $3; next } { print }' "$assets/cage.obj" > "$tmp/inward.obj"
if "$exe" weights --mesh "$assets/character.obj" --cage "$tmp/inward.obj" --coords green -o "$tmp/out/w.txt" 2> "$tmp/err"; then
  fail "weights with an inward cage succeeded"
fi
grep -q "inward" "$tmp/err" || { fail "no message about the inward cage"; cat "$tmp/err"; }
[ -z "$(ls -A "$tmp/out")" ] || fail "a failed weights run left: $(ls -A "$tmp/out")"

finish "all ok"
