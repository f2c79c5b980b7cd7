#!/bin/sh
# snowride-calibrate through a real one-node Slurm (issue 19):
# `snowride-calibrate OUT -o CAL ... --cluster slurm DIR` writes only DIR
# (run from an empty folder with relative CAL and DIR, an empty HOME and
# TMPDIR); submit.sh runs each multi-start as an array task and then the
# pick unit; CAL is byte-identical to the in-process calibration's (checked
# against that second path, the in-process run, not against numbers made
# here), and the pick made no simulation of its own: it found every one in
# the starts' memos (so the starts' work really ran on the cluster). Then a
# re-submission after CAL is removed and pick's state cleared runs only pick.
# A small calibration keeps it short: 2 parameters, 1 run, 2 s window, 3
# starts of 2 iterations, one CPU each (two starts run at once on 2 CPUs). The day: the calibrate tests' fixture when there
# (CAL_DAY_OUT), else the embedded day with one pass run here.
# Skips (77) only when the daemons cannot start (slurm_local.sh says why).
set -u
. "$(cd "$(dirname "$0")" && pwd)/cluster_test.sh"
PATH=$(printf '%s' "$PATH" | tr ':' '\n' | grep -vx "$bin" | paste -sd: -)
export PATH

OUT="${CAL_DAY_OUT:-}"
if [ ! -f "$OUT/pipeline.json" ] || [ ! -f "$OUT/runs/C2P1/run.json" ]; then
  OUT="$tmp/out"
  "$bin/snowride-testday" -o "$tmp/day" --passes 1 -q &&
    "$bin/snowride" pipeline "$tmp/day" "$OUT" -q -j 2 > /dev/null 2>&1
  [ -f "$OUT/runs/C2P1/run.json" ] || { echo "FAIL: no pipeline output to calibrate"; exit 1; }
fi
ARGS="--runs C2P1 --window 2 --max-iter 2 --starts 3 --param centre.spring.scale --param drag.rail.mu -j 1"

"$bin/snowride-calibrate" "$OUT" -o "$tmp/ref" $ARGS -q; rc=$?
check "in-process calibration exits 0 (got $rc)" "[ $rc -eq 0 ]"

emit_only_into "$tmp/jobs" "$bin/snowride-calibrate" "$OUT" -o ../../cal $ARGS --cluster slurm ../../jobs
check "--cluster slurm exits 0 (got $emit_rc)" "[ $emit_rc -eq 0 ]"
check "nothing written outside the job folder (extra: '$emit_extra')" "[ -z '$emit_extra' ] && [ ! -e '$tmp/cal' ]"
check "3 start units and pick" "[ \$(wc -l < '$tmp/jobs/level-0.ids') -eq 3 ] && grep -qx pick '$tmp/jobs/level-1.ids'"
check "no path of the emitting build in the tasks" "! grep -q '$bin' '$tmp/jobs'/level-*.tasks"
check "CAL and DIR in the tasks made absolute" "grep -qF -- '$tmp/cal' '$tmp/jobs/level-1.tasks' && grep -qF -- '$tmp/jobs' '$tmp/jobs/level-1.tasks' && ! grep -q emit-env '$tmp/jobs/level-1.tasks'"

SNOWRIDE_PREFIX="$bin/.." sh "$tmp/jobs/submit.sh" > "$tmp/submit.txt"; rc=$?
check "submit.sh exits 0 (got $rc)" "[ $rc -eq 0 ]"
wait_idle
"$bin/snowride-calibrate" collect "$tmp/jobs" > "$tmp/collect.txt" 2>&1; rc=$?
check "collect: 4 units done (exit $rc)" "[ $rc -eq 0 ] && grep -q 'units: 4 done, 0 failed, 0 not run' '$tmp/collect.txt'"
[ $rc -eq 0 ] || { cat "$tmp/collect.txt"; tail -5 "$tmp/jobs"/logs/*.log; }
check "collect names the calibrated vehicle" "grep -q 'calibrated vehicle: .*cal/vehicle.json' '$tmp/collect.txt'"
check "each start wrote its own result" "[ -f '$tmp/jobs/starts/1.json' ] && [ -f '$tmp/jobs/starts/2.json' ] && [ -f '$tmp/jobs/starts/3.json' ]"
check "the pick made no simulation: all found in the starts' memos" "grep -q ' 0 made here' '$tmp/jobs/logs/pick.log'"
for f in vehicle.json calibrate.json calibrate.csv index.html; do
  check "$f byte-identical to the in-process calibration's" "cmp -s '$tmp/ref/$f' '$tmp/cal/$f'"
done

# A memo is refused for another problem (here another integrator tolerance):
# exit 1, the memo named, nothing written.
"$bin/snowride-calibrate" "$OUT" -o "$tmp/cal2" $ARGS --rtol 3e-4 --cluster slurm "$tmp/jobs" \
    --cluster-unit pick > "$tmp/other.txt" 2>&1; rc=$?
check "a memo of another calibration is refused (exit $rc)" "[ $rc -eq 1 ] && grep -q 'starts/1.memo.*another calibration' '$tmp/other.txt' && [ ! -e '$tmp/cal2' ]"

# Re-submission runs only what is not ok: pick again, from the memos.
rm -rf "$tmp/cal" "$tmp/jobs/state/pick.ok"
SNOWRIDE_PREFIX="$bin/.." sh "$tmp/jobs/submit.sh" > "$tmp/submit2.txt"; rc=$?
check "re-submit sends only pick: 1 job" "[ $rc -eq 0 ] && [ \$(wc -l < '$tmp/submit2.txt') -eq 1 ] && grep -q '^level-1 ' '$tmp/submit2.txt'"
wait_idle
check "re-made CAL identical again" "cmp -s '$tmp/ref/calibrate.json' '$tmp/cal/calibrate.json' && cmp -s '$tmp/ref/vehicle.json' '$tmp/cal/vehicle.json'"
[ $fail -eq 0 ] && echo "slurm calibrate: all passed" || echo "slurm calibrate: failures"
exit $fail
