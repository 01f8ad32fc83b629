#!/usr/bin/env bash
# Every command that binds, with every coordinate type of the table (`cagelab coords --tokens`): weights,
# deform (computed and from the saved weights: the same file), export-frames, export-gltf, compare, and
# with a display snapshot and render. A sphere inside a box cage; the harmonic grid is kept small.
# Args: $1 = cagelab executable, $2 = tests/data. Exit 77 = skipped (only when there is no display, after
# every command that needs none has passed).
set -u
exe="$1"
data="$2/compare"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

source "$(dirname "$0")/check_lib.sh"

mapfile -t types < <("$exe" coords --tokens)
[ ${#types[@]} -ge 3 ] || { echo "FAILED: cagelab coords --tokens listed ${#types[@]} types"; exit 1; }
echo "types: ${types[*]}"

scene=(--mesh "$data/character.obj" --cage "$data/cage.obj")
params=(--grid 20 --threads 2)
nv=$(grep -c '^v ' "$data/character.obj")
nc=$(grep -c '^v ' "$data/cage.obj")
nf=$(grep -c '^f ' "$data/cage.obj")
# Two keyframes of the 8-vertex cage: rest, then the top moved up.
{
  printf 'k 0\nk 1\n'
  for v in $(seq 0 $((nc - 1))); do printf 'c 0 0 0 0\n'; done
  for v in $(seq 0 $((nc - 1))); do printf 'c 1 0 %s 0\n' "0.$((v % 3))"; done
} > "$tmp/anim.txt"

columns() { awk 'NR == 1 { print NF }' "$1"; }
# The columns of a type's weights file for this cage, as `cagelab coords --cage` gives them.
width() { "$exe" coords --cage "$data/cage.obj" | awk -F'\t' -v t="$1" '$1 == t { sub("columns=", "", $NF); print $NF }'; }

for t in "${types[@]}"; do
  d="$tmp/$t"
  mkdir -p "$d"
  check "$t: weights" "$exe" weights "${scene[@]}" --coords "$t" "${params[@]}" -o "$d/w.txt"
  want=$(width "$t")
  case "$t" in
    mvc | harmonic | bbw | lbc) check "$t: one column per cage vertex" test "$want" = "$nc" ;;
    green) check "green: one column per cage vertex and one per face" test "$want" = "$((nc + nf))" ;;
  esac
  check "$t: weights file has $nv lines" test "$(wc -l < "$d/w.txt")" -eq "$nv"
  check "$t: weights file has $want columns" test "$(columns "$d/w.txt")" = "$want"
  check "$t: deform" "$exe" deform "${scene[@]}" --coords "$t" "${params[@]}" --pose "$data/pose.obj" -o "$d/a.obj"
  check "$t: deform from the saved weights" "$exe" deform "${scene[@]}" --coords "$t" --weights "$d/w.txt" \
    --pose "$data/pose.obj" -o "$d/b.obj"
  check "$t: both deformations are the same file" cmp -s "$d/a.obj" "$d/b.obj"
  check "$t: deformed character has $nv vertices" test "$(grep -c '^v ' "$d/a.obj")" -eq "$nv"
  check "$t: export-frames" "$exe" export-frames "${scene[@]}" --coords "$t" "${params[@]}" --anim "$tmp/anim.txt" \
    --fps 4 -o "$d/frames"
  check "$t: export-frames wrote 5 meshes" test "$(ls "$d/frames" | wc -l)" -eq 5
  check "$t: export-gltf" "$exe" export-gltf "${scene[@]}" --coords "$t" "${params[@]}" --anim "$tmp/anim.txt" \
    -o "$d/a.glb"
  check "$t: the glb starts with its magic" test "$(head -c 4 "$d/a.glb")" = "glTF"
  check "$t: compare" "$exe" compare "${scene[@]}" --coords "$t" "${params[@]}" --csv
  check "$t: compare printed one row of $t" test "$(tail -n +2 "$tmp/last.out" | cut -d, -f1)" = "$t"
done

# compare with every type at once, in the table's order.
check "compare --coords all" "$exe" compare "${scene[@]}" --coords all "${params[@]}" --csv
check "compare all: one row per type" test "$(tail -n +2 "$tmp/last.out" | cut -d, -f1 | tr '\n' ' ')" = "${types[*]} "

# The grid parameter reaches the solver: two grids, two harmonic weight files.
for t in "${types[@]}"; do
  if "$exe" coords | awk -F'\t' -v t="$t" '$1 == t && $4 == "grid=yes" { found = 1 } END { exit !found }'; then
    check "$t: --grid 12" "$exe" weights "${scene[@]}" --coords "$t" --grid 12 -o "$tmp/$t/w12.txt"
    check "$t: --grid changes the weights" bash -c "! cmp -s '$tmp/$t/w.txt' '$tmp/$t/w12.txt'"
  fi
done

# Local barycentric coordinates' weighting scheme reaches the solver, by name; an unknown name is refused.
check "lbc: --weighting constant" "$exe" weights "${scene[@]}" --coords lbc --grid 12 --weighting constant -o "$tmp/lbc/wc.txt"
check "lbc: --weighting changes the weights" bash -c "! cmp -s '$tmp/lbc/w12.txt' '$tmp/lbc/wc.txt'"
check "lbc: --weighting nosuch is refused" bash -c "! '$exe' weights ${scene[*]} --coords lbc --weighting nosuch -o '$tmp/x.txt'"

# An unknown type is refused by every command, naming the table's types.
for cmd in weights deform export-frames export-gltf compare snapshot render; do
  extra=()
  case $cmd in
    weights | snapshot) extra=(-o "$tmp/x") ;;
    deform) extra=(--pose "$data/pose.obj" -o "$tmp/x.obj") ;;
    export-frames | render) extra=(--anim "$tmp/anim.txt" -o "$tmp/x") ;;
    export-gltf) extra=(--anim "$tmp/anim.txt" -o "$tmp/x.glb") ;;
  esac
  "$exe" $cmd "${scene[@]}" --coords nosuch "${extra[@]}" > "$tmp/bad.out" 2>&1
  rc=$?
  check "$cmd --coords nosuch fails" test $rc -ne 0
  check "$cmd --coords nosuch names the types" grep -q "${types[0]}, ${types[1]}" "$tmp/bad.out"
done

# The commands that render: they need a display.
"$exe" snapshot "${scene[@]}" --coords "${types[0]}" --size 64x48 -o "$tmp/probe.png" > "$tmp/probe.out" 2>&1
rc=$?
if [ $rc -eq 3 ] && [ -z "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  [ $fails -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
  echo "skipped: snapshot and render need a display ($(cat "$tmp/probe.out"))"
  exit 77
fi
for t in "${types[@]}"; do
  check "$t: snapshot" "$exe" snapshot "${scene[@]}" --coords "$t" "${params[@]}" --pose "$data/pose.obj" \
    --size 96x72 -o "$tmp/$t/snap.png"
  check "$t: snapshot from the saved weights" "$exe" snapshot "${scene[@]}" --coords "$t" --weights "$tmp/$t/w.txt" \
    --pose "$data/pose.obj" --size 96x72 -o "$tmp/$t/snap_w.png"
  check "$t: the two snapshots are the same picture" cmp -s "$tmp/$t/snap.png" "$tmp/$t/snap_w.png"
  check "$t: render" "$exe" render "${scene[@]}" --coords "$t" "${params[@]}" --anim "$tmp/anim.txt" --fps 2 \
    --size 64x48 -o "$tmp/$t/render"
  check "$t: render wrote 3 frames" test "$(ls "$tmp/$t/render" | wc -l)" -eq 3
done

finish "all checks passed"
