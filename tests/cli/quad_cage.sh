#!/usr/bin/env bash
# A cage of quads through the command line: `info` reports the quads, `coords --cage` each type's width,
# every type binds, saves and reloads to the same deformation, the quad types honour the quads (a twisted
# pose deforms differently from their triangle counterparts), and a cage with a pentagon is refused by
# the quad types only.
# Args: $1 = cagelab executable, $2 = tests/data.
set -u
exe="$1"
cage="$2/cube_quads.obj"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

source "$(dirname "$0")/check_lib.sh"

# A small octahedron inside the unit cube, and the cube with its top twisted (non-planar side quads).
cat > "$tmp/character.obj" << 'OBJ'
v 0.5 0.5 0.2
v 0.5 0.5 0.8
v 0.2 0.5 0.5
v 0.8 0.5 0.5
v 0.5 0.2 0.5
v 0.5 0.8 0.5
f 1 3 5
f 1 5 4
f 1 4 6
f 1 6 3
f 2 5 3
f 2 4 5
f 2 6 4
f 2 3 6
OBJ
awk '/^v /{n++; if ($4 == 1) { x = $2 - 0.5; y = $3 - 0.5; printf "v %.6f %.6f 1.3\n", 0.5 + 0.8 * x - 0.6 * y, 0.5 + 0.6 * x + 0.8 * y; next } } { print }' \
  "$cage" > "$tmp/pose.obj"

"$exe" info "$cage" > "$tmp/info.txt" 2>&1
check "info reports 6 quads" grep -q "6 faces (6 quads, 0 triangles)" "$tmp/info.txt"
check "info says the quads are kept" grep -q "6 of them quads, kept as quads" "$tmp/info.txt"

width() { "$exe" coords --cage "$cage" | awk -F'\t' -v t="$1" '$1 == t { sub("columns=", "", $NF); print $NF }'; }
check "qgc: 8 vertex columns and 4 per quad" test "$(width qgc)" = 32
check "green: 8 vertex columns and one per triangle" test "$(width green)" = 20
check "somigliana: 9 per vertex and 4 per triangle" test "$(width somigliana)" = 120

scene=(--mesh "$tmp/character.obj" --cage "$cage")
mapfile -t types < <("$exe" coords --tokens)
for t in "${types[@]}"; do
  check "$t: weights on the quad cage" "$exe" weights "${scene[@]}" --coords "$t" --grid 16 --threads 2 -o "$tmp/$t.txt"
  check "$t: deform" "$exe" deform "${scene[@]}" --coords "$t" --grid 16 --threads 2 --pose "$tmp/pose.obj" -o "$tmp/$t.obj"
  check "$t: deform from the saved weights" "$exe" deform "${scene[@]}" --coords "$t" --weights "$tmp/$t.txt" \
    --pose "$tmp/pose.obj" -o "$tmp/$t.reload.obj"
  check "$t: the same file" cmp -s "$tmp/$t.obj" "$tmp/$t.reload.obj"
done
if [ -f "$tmp/qmvc.obj" ] && [ -f "$tmp/qgc.obj" ]; then
  check "qmvc honours the quads (differs from mvc on the split cage)" bash -c "! cmp -s '$tmp/qmvc.obj' '$tmp/mvc.obj'"
  check "qgc honours the quads (differs from green on the split cage)" bash -c "! cmp -s '$tmp/qgc.obj' '$tmp/green.obj'"
fi

# A pose is its vertex positions: the same quads listed in another order, each starting at another
# corner, deform exactly as the cage's own order does, without a warning; other polygons (one quad turned
# over) deform on the cage's polygons with a warning; another vertex count is refused.
awk '/^f /{ f[++n] = $3 " " $4 " " $5 " " $2; next } { print } END { for (i = n; i >= 1; --i) print "f", f[i] }' \
  "$tmp/pose.obj" > "$tmp/pose_reordered.obj"
check "a reordered pose deforms" "$exe" deform "${scene[@]}" --coords mvc --pose "$tmp/pose_reordered.obj" -o "$tmp/reordered.obj"
cp "$tmp/last.err" "$tmp/reordered.err"
check "a reordered pose: no warning" test ! -s "$tmp/reordered.err"
check "a reordered pose: the same deformation" cmp -s "$tmp/reordered.obj" "$tmp/mvc.obj"
awk '/^f /{ if (!done) { print "f", $5, $4, $3, $2; done = 1; next } } { print }' "$tmp/pose.obj" > "$tmp/pose_flipped.obj"
check "a pose with other polygons deforms" "$exe" deform "${scene[@]}" --coords mvc --pose "$tmp/pose_flipped.obj" -o "$tmp/flipped.obj"
cp "$tmp/last.err" "$tmp/flipped.err"
check "a pose with other polygons: a warning naming the file" grep -q "pose_flipped.obj: the pose's polygons differ" "$tmp/flipped.err"
check "a pose with other polygons: the positions are used" cmp -s "$tmp/flipped.obj" "$tmp/mvc.obj"
head -n -1 "$tmp/pose.obj" | grep -v '^f' > "$tmp/pose_short.obj"
echo "f 1 2 3" >> "$tmp/pose_short.obj"
sed -i '0,/^v /{/^v /d}' "$tmp/pose_short.obj"
if "$exe" deform "${scene[@]}" --coords mvc --pose "$tmp/pose_short.obj" -o "$tmp/short.obj" 2> "$tmp/short.err"; then
  echo "FAILED: a pose with 7 vertices deformed an 8-vertex cage"; fails=$((fails + 1))
else
  check "a pose of another vertex count is refused, naming the counts" grep -q "pose_short.obj: the pose has 7 vertices but the cage has 8" "$tmp/short.err"
  check "no output was written" test ! -e "$tmp/short.obj"
fi

# Two pentagons (tests/data/bad/cage_pentagon.obj): split into fans when read; the quad types refuse the
# cage, naming the reason; the others bind its triangles.
if "$exe" weights --mesh "$tmp/character.obj" --cage "$2/bad/cage_pentagon.obj" --coords qmvc -o "$tmp/p.txt" 2> "$tmp/p.err"; then
  echo "FAILED: qmvc accepted a cage with a pentagon"; fails=$((fails + 1))
else
  check "qmvc names the polygons of more than four corners" grep -q "more than four corners" "$tmp/p.err"
  check "no weights file was written" test ! -e "$tmp/p.txt"
fi
check "mvc binds the same cage (its triangles)" "$exe" weights --mesh "$tmp/character.obj" --cage "$2/bad/cage_pentagon.obj" \
  --coords mvc -o "$tmp/p.txt"

finish "all quad cage checks passed"
