#!/bin/sh
# The Table 5.1 screening (2^(9-3) = 64 points, seed §5.3) through a real
# one-node Slurm (issue 19): `snowride-sim doe run --cluster slurm DIR` writes
# the study folder with one array task per point and `doe collect` as the
# next level; submit.sh runs them; the collected results equal the in-process
# study's byte for byte (the wall-time column aside), and so does the fitted
# model. The points go two to an array task (the default sizing), and the
# emit writes nothing outside the study folder (run from an empty folder
# with an empty HOME and TMPDIR). Skips (77) only when the daemons cannot start.
set -u
. "$(cd "$(dirname "$0")" && pwd)/cluster_test.sh"

"$bin/snowride-sim" doe run -j 2 -q -o "$tmp/inproc"; rc=$?
check "in-process screening exits 0 (got $rc)" "[ $rc -eq 0 ]"
emit_only_into "$tmp/study" "$bin/snowride-sim" doe run --cluster slurm -q -o "$tmp/study"
check "--cluster slurm exits 0 (got $emit_rc)" "[ $emit_rc -eq 0 ]"
check "nothing written outside the study folder (extra: '$emit_extra')" "[ -z '$emit_extra' ]"
check "64 points and a collect unit" "[ \$(wc -l < '$tmp/study/level-0.ids') -eq 64 ] && grep -qx collect '$tmp/study/level-1.ids'"
check "two points per array task by default (32 tasks: jobarray.h sizing)" "grep -q '64 units of level 0 .*, 2 per task' '$tmp/study/level-0.sbatch'"
check "no path of the emitting build in the tasks" "! grep -q '$bin' '$tmp/study'/level-*.tasks"
SNOWRIDE_PREFIX="$bin/.." sh "$tmp/study/submit.sh" > "$tmp/submit.txt"; rc=$?
check "submit.sh exits 0 (got $rc)" "[ $rc -eq 0 ]"
wait_idle
"$bin/snowride" pipeline collect "$tmp/study" > "$tmp/collect.txt" 2>&1 || true
check "every task done" "grep -q 'units: 65 done, 0 failed, 0 not run' '$tmp/collect.txt'"
# results.csv without its wall-time column
strip() { python3 -c '
import csv, sys
rows = [r for r in csv.reader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
keep = [i for i, h in enumerate(rows[0]) if "wall" not in h and "second" not in h]
for r in rows: print(",".join(r[i] for i in keep))' "$1"; }
strip "$tmp/inproc/results.csv" > "$tmp/a.csv"
strip "$tmp/study/analysis/results.csv" > "$tmp/b.csv"
check "collected results byte-identical to the in-process study (64 rows)" "cmp -s '$tmp/a.csv' '$tmp/b.csv' && [ \$(wc -l < '$tmp/a.csv') -eq 65 ]"
for f in model.json effects.csv; do
  [ -f "$tmp/inproc/$f" ] && check "$f identical" "cmp -s '$tmp/inproc/$f' '$tmp/study/analysis/$f'"
done
[ $fail -eq 0 ] && echo "slurm doe: all passed" || echo "slurm doe: failures"
exit $fail
