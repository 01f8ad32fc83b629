#!/usr/bin/env bash
# `cagelab compare` on a sphere inside a box cage: CSV columns, known values (mean value and Green
# reproduce the rest pose exactly, weight memory is #V × #C doubles, the box is convex so mean value
# weights are positive), pose differences relative to the first type, JSON, table, and errors.
# Args: $1 = cagelab executable, $2 = tests/data.
set -u
exe="$1"
data="$2/compare"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

"$exe" compare --help > /dev/null 2>&1 || { echo "FAILED: cagelab compare --help"; exit 1; }

source "$(dirname "$0")/check_lib.sh"

scene=(--mesh "$data/character.obj" --cage "$data/cage.obj")
header="coords,bind_seconds,weight_bytes,min_weight,negative_share,locality_support_share,locality_falloff_radius,locality_falloff_mean_distance,smoothness_dirichlet,rest_error,pose_max_diff,pose_rms_diff,non_negative,linear_precision,interpolating"

# ---- CSV with a pose ----
if ! "$exe" compare "${scene[@]}" --coords mvc,green,harmonic --grid 24 --threads 2 --pose "$data/pose.obj" --csv \
    > "$tmp/pose.csv" 2> "$tmp/pose.err"; then
  echo "FAILED: compare --csv exited non-zero:"; cat "$tmp/pose.err"; exit 1
fi
cat "$tmp/pose.csv"
check "CSV header names the columns" test "$(head -n 1 "$tmp/pose.csv")" = "$header"
check "one row per listed type, in order" test "$(tail -n +2 "$tmp/pose.csv" | cut -d, -f1 | tr '\n' ' ')" = "mvc green harmonic "
# field FILE COORDS COLUMN -> value
field() { awk -F, -v c="$2" -v col="$3" 'NR == 1 { for (i = 1; i <= NF; ++i) idx[$i] = i; next }
                                          $1 == c { print $(idx[col]) }' "$1"; }
# holds EXPR with x = the value, e.g. holds FILE mvc rest_error 'x < 1e-9'
holds() { awk -v x="$(field "$1" "$2" "$3")" "BEGIN { exit !(x != \"\" && ($4)) }"; }
check "mvc reproduces the rest pose" holds "$tmp/pose.csv" mvc rest_error 'x < 1e-9'
check "green reproduces the rest pose" holds "$tmp/pose.csv" green rest_error 'x < 1e-9'
check "harmonic reproduces the rest pose to the grid's accuracy" holds "$tmp/pose.csv" harmonic rest_error 'x > 0 && x < 0.05'
check "mvc weights: 62 vertices x 8 handles doubles" holds "$tmp/pose.csv" mvc weight_bytes 'x == 62 * 8 * 8'
check "green weights: 62 x (8 + 12) doubles" holds "$tmp/pose.csv" green weight_bytes 'x == 62 * 20 * 8'
check "harmonic weights: 62 x 8 doubles" holds "$tmp/pose.csv" harmonic weight_bytes 'x == 62 * 8 * 8'
check "mvc positive in a convex cage" holds "$tmp/pose.csv" mvc negative_share 'x == 0'
check "mvc minimum weight positive" holds "$tmp/pose.csv" mvc min_weight 'x > 0'
check "harmonic non-negative" holds "$tmp/pose.csv" harmonic min_weight 'x >= 0'
check "harmonic has no negative weights" holds "$tmp/pose.csv" harmonic negative_share 'x == 0'
for c in mvc green harmonic; do
  check "$c support share in (0, 1]" holds "$tmp/pose.csv" $c locality_support_share 'x > 0 && x <= 1'
  check "$c falloff radius positive" holds "$tmp/pose.csv" $c locality_falloff_radius 'x > 0'
  check "$c smoothness positive" holds "$tmp/pose.csv" $c smoothness_dirichlet 'x > 0'
  check "$c bind time measured" holds "$tmp/pose.csv" $c bind_seconds 'x >= 0'
done
check "the first type is the pose reference" holds "$tmp/pose.csv" mvc pose_max_diff 'x == 0'
check "green deforms differently from mvc" holds "$tmp/pose.csv" green pose_max_diff 'x > 1e-4 && x < 0.5'
check "harmonic deforms close to mvc in a box" holds "$tmp/pose.csv" harmonic pose_max_diff 'x > 0 && x < 0.05'
check "rms below max" awk -v a="$(field "$tmp/pose.csv" green pose_rms_diff)" -v b="$(field "$tmp/pose.csv" green pose_max_diff)" \
  'BEGIN { exit !(a > 0 && a <= b) }'

# ---- CSV without a pose: empty pose cells ----
"$exe" compare "${scene[@]}" --coords green,mvc --csv > "$tmp/rest.csv" 2> "$tmp/rest.err"
check "compare without --pose succeeds" test $? -eq 0
check "pose cells empty without --pose" test "$(tail -n +2 "$tmp/rest.csv" | cut -d, -f11,12 | sort -u)" = ","
check "order follows --coords" test "$(tail -n +2 "$tmp/rest.csv" | cut -d, -f1 | tr '\n' ' ')" = "green mvc "

# ---- table and JSON ----
"$exe" compare "${scene[@]}" --coords mvc,harmonic --grid 16 > "$tmp/table.txt" 2> /dev/null
check "table: header and one line per type" test "$(awk 'NF == 0 { exit } { n++ } END { print n }' "$tmp/table.txt")" -eq 3
check "table: the locality ranking follows" grep -q "^locality (share of vertices" "$tmp/table.txt"
check "table: header names the columns" grep -q "^coords *bind_seconds *weight_bytes *min_weight" "$tmp/table.txt"
"$exe" compare "${scene[@]}" --coords mvc,harmonic --grid 16 --pose "$data/pose.obj" --json > "$tmp/out.json" 2> /dev/null
check "JSON written" grep -q '"locality_falloff_profile"' "$tmp/out.json"
if command -v python3 > /dev/null; then
  check "JSON parses, two rows, pose diffs present" python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
rows = j["rows"]
assert [r["coords"] for r in rows] == ["mvc", "harmonic"]
assert rows[0]["pose_max_diff"] == 0 and rows[1]["pose_max_diff"] > 0
assert rows[0]["rest_error"] < 1e-9 and rows[1]["min_weight"] >= 0
assert len(rows[0]["locality_falloff_profile"]) == 10
' "$tmp/out.json"
else
  echo "note: python3 is not on PATH; the JSON was not parsed"
fi
# ---- the optimised grid types: guarantees, notes ----
"$exe" compare "${scene[@]}" --coords mvc,harmonic,bbw,lbc --grid 16 --threads 2 --csv > "$tmp/grid.csv" 2> "$tmp/grid.err"
check "compare with bbw and lbc succeeds" test $? -eq 0
check "bbw is not linearly precise" holds "$tmp/grid.csv" bbw linear_precision 'x == "no"'
check "lbc is linearly precise to the grid" holds "$tmp/grid.csv" lbc linear_precision 'x == "approx"'
check "bbw and lbc are non-negative" bash -c "$(declare -f field holds); holds '$tmp/grid.csv' bbw min_weight 'x >= 0' && holds '$tmp/grid.csv' lbc min_weight 'x >= 0'"
check "lbc reproduces the rest pose to the grid's accuracy" holds "$tmp/grid.csv" lbc rest_error 'x < 0.05'
check "CSV: the notes go to stderr" grep -q "^cagelab: note: bbw is not linearly precise" "$tmp/grid.err"
"$exe" compare "${scene[@]}" --coords mvc,harmonic,bbw,lbc --grid 16 --threads 2 > "$tmp/grid.txt" 2> /dev/null
check "table: bbw's missing linear precision is said" grep -q "^bbw is not linearly precise" "$tmp/grid.txt"
check "table: the locality ranking lists the four types" \
  bash -c "grep '^locality' '$tmp/grid.txt' | grep mvc | grep harmonic | grep bbw | grep -q lbc"

"$exe" compare "${scene[@]}" --coords mvc --csv --json > /dev/null 2>&1
check "--csv and --json exclude each other" test $? -ne 0

# ---- errors: non-zero exit and one line on stderr ----
one_line_error() {  # one_line_error PATTERN ARGS...
  local pattern="$1"
  shift
  "$exe" compare "$@" > /dev/null 2> "$tmp/err.txt" && return 1
  [ "$(wc -l < "$tmp/err.txt")" -eq 1 ] && grep -q -- "$pattern" "$tmp/err.txt"
}
check "unknown coordinates" one_line_error "foo" "${scene[@]}" --coords mvc,foo
check "a type listed twice" one_line_error "twice" "${scene[@]}" --coords mvc,green,mvc
check "missing mesh file" one_line_error "no_such.obj" --mesh "$tmp/no_such.obj" --cage "$data/cage.obj" --coords mvc
check "pose with the wrong vertex count" one_line_error "vertices" "${scene[@]}" --coords mvc --pose "$data/character.obj"

finish "all compare checks passed"
