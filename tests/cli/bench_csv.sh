#!/usr/bin/env bash
# cagelab-bench on the bundled scene: the CSV of a single-pair run (the columns, one row per bind, the
# scene's counts, positive finite times) for both kinds; --quick runs its scenes and the weights file
# check; bad input fails with one line naming it.
set -euo pipefail
bench=$(dirname "$1")/cagelab-bench
assets=$4
nv_char=$(grep -c '^v ' "$assets/character.obj")
nv_cage=$(grep -c '^v ' "$assets/cage.obj")
nf_cage=$(grep -c '^f ' "$assets/cage.obj")

for coords in mvc green; do
  out=$("$bench" --mesh "$assets/character.obj" --cage "$assets/cage.obj" --coords $coords --threads 2 --repeat 3 --csv)
  echo "$out"
  header=$(head -1 <<<"$out")
  for col in coords vertices cage_vertices cage_faces threads seconds ns_per_pair; do
    tr ',' '\n' <<<"$header" | grep -qx "$col" || { echo "FAIL: no column $col"; exit 1; }
  done
  [ "$(tail -n +2 <<<"$out" | wc -l)" -eq 3 ] || { echo "FAIL: $coords: not one row per bind"; exit 1; }
  tail -n +2 <<<"$out" | awk -F, -v h="$header" -v k=$coords -v nv=$nv_char -v nc=$nv_cage -v nf=$nf_cage '
    BEGIN { n = split(h, names, ","); for (i = 1; i <= n; ++i) col[names[i]] = i }
    { if ($col["coords"] != k || $col["vertices"] != nv || $col["cage_vertices"] != nc || $col["cage_faces"] != nf ||
          $col["threads"] != 2 || !($col["seconds"] > 0 && $col["seconds"] < 1e3) ||
          !($col["ns_per_pair"] > 0 && $col["ns_per_pair"] < 1e6)) { print "FAIL: row " NR ": " $0; bad = 1 } }
    END { exit bad }'
done

quick=$("$bench" --quick)
echo "$quick"
for coords in mvc green; do
  [ "$(grep -cE "^  $coords +bind .*ns/pair/thread" <<<"$quick")" -ge 2 ] || { echo "FAIL: --quick $coords lines"; exit 1; }
done

# Every type of the table is timed at least once.
for coords in $("$1" coords --tokens); do
  # (the types optimised on a grid are timed in the grid section: "  grid  16 bbw      bind ...")
  [ "$(grep -cE "^  (grid +[0-9]+ )?$coords +bind +(first|failed|[0-9])" <<<"$quick")" -ge 1 ] ||
    { echo "FAIL: --quick has no $coords line"; exit 1; }
  ! grep -qE "^  (grid +[0-9]+ )?$coords +bind failed" <<<"$quick" || { echo "FAIL: --quick: $coords failed"; exit 1; }
done

grep -qE "^  weights 10000 x 1000 \([0-9]+ MB of text\): write .* read .* MB per CPU second\) \[read >= 400 MB/s: (PASS|MISS)\]$" <<<"$quick" ||
  { echo "FAIL: --quick weights file line (or the file did not read back the same)"; exit 1; }
grep -q "outside-the-cage check" <<<"$quick" || { echo "FAIL: --quick cage check line"; exit 1; }

set +e
err=$("$bench" --mesh "$assets/nonexistent.obj" --cage "$assets/cage.obj" --coords mvc --csv 2>&1 >/dev/null)
rc=$?
set -e
[ $rc -ne 0 ] && grep -q "nonexistent.obj" <<<"$err" || { echo "FAIL: missing mesh: rc=$rc '$err'"; exit 1; }
[ "$(wc -l <<<"$err")" -eq 1 ] || { echo "FAIL: more than one line: $err"; exit 1; }
echo "bench CSV and --quick OK"
