#!/bin/sh
# Job arrays on a real one-node Slurm (issue 19): a three-level plan whose
# level 1 is split into parts (MaxArraySize 3 for the plan), one unit made to
# fail. Checked against what Slurm itself did: every unit of levels 0-1 runs
# once, the unit after the failure is cancelled (not left pending), collect
# names the failure and its log, a second submit.sh runs only the failed unit
# and the one it held back, and then collect reports every unit ok.
# Skips (77) only when the daemons cannot start (slurm_local.sh says why).
set -u
. "$(cd "$(dirname "$0")" && pwd)/cluster_test.sh"

tool="$bin/../tests/jobplan_tool"
runs="$tmp/runs.txt"
printf '%s\n' \
  "0	a1	light	echo a1 >> $runs" \
  "0	a2	light	echo a2 >> $runs" \
  "1	b1	heavy	echo b1 >> $runs; test -f $tmp/fixed" \
  "1	b2	light	echo b2 >> $runs" \
  "1	b3	light	echo b3 >> $runs" \
  "2	c1	light	echo c1 >> $runs" > "$tmp/spec.tsv"
"$tool" slurm "$tmp/jobs" 3 < "$tmp/spec.tsv"; rc=$?
check "plan written (exit $rc)" "[ $rc -eq 0 ]"
check "level 1 split into parts of 2 (MaxArraySize 3)" "[ -f '$tmp/jobs/level-1-part1.ids' ] && [ -f '$tmp/jobs/level-1-part2.ids' ]"
check "no absolute program path in the tasks" "! grep -q '/bin/snowride' '$tmp/jobs'/*.tasks"
check "resources from the kinds" "grep -q -- '--cpus-per-task=2' '$tmp/jobs/level-1-part1.sbatch'"
"$tool" slurm "$tmp/jobs" 3 < "$tmp/spec.tsv" 2>/dev/null; rc=$?
check "an existing job folder is refused (exit $rc)" "[ $rc -eq 1 ]"

sh "$tmp/jobs/submit.sh" > "$tmp/submit1.txt"; rc=$?
check "submit.sh exits 0 (got $rc)" "[ $rc -eq 0 ]"
check "one job per part: 4 jobs" "[ \$(wc -l < '$tmp/submit1.txt') -eq 4 ]"
wait_idle
"$tool" collect "$tmp/jobs" > "$tmp/collect1.txt"; rc=$?
check "collect exits 1 with a failure (got $rc)" "[ $rc -eq 1 ]"
check "collect names the failed unit and its log" "grep -q 'failed (exit 1): b1, log .*/logs/b1.log' '$tmp/collect1.txt'"
check "the unit after the failure was cancelled, not run" "grep -q 'missing: c1' '$tmp/collect1.txt' && ! grep -q c1 '$runs'"
check "nothing left pending after the failure" "[ -z \"\$(squeue -h -n snowride-test-L2)\" ]"
check "every unit of levels 0-1 ran once" "[ \$(sort '$runs' | uniq | wc -l) -eq 5 ] && [ \$(wc -l < '$runs') -eq 5 ]"

touch "$tmp/fixed"
sh "$tmp/jobs/submit.sh" > "$tmp/submit2.txt"; rc=$?
check "second submit.sh exits 0 (got $rc)" "[ $rc -eq 0 ]"
check "second submit sends only the failed part and level 2: 2 jobs" "[ \$(wc -l < '$tmp/submit2.txt') -eq 2 ]"
wait_idle
"$tool" collect "$tmp/jobs" > "$tmp/collect2.txt"; rc=$?
check "collect: all ok (exit $rc)" "[ $rc -eq 0 ] && grep -q 'ok 6 failed 0 missing 0' '$tmp/collect2.txt'"
check "re-submit ran b1 and c1 only" "[ \$(grep -c b1 '$runs') -eq 2 ] && [ \$(grep -c c1 '$runs') -eq 1 ] && [ \$(grep -c a1 '$runs') -eq 1 ]"

"$tool" parallel "$tmp/par" < "$tmp/spec.tsv"; rc=$?
check "GNU parallel files: one per level" "[ $rc -eq 0 ] && [ \$(ls '$tmp/par' | wc -l) -eq 3 ] && [ \$(wc -l < '$tmp/par/level-1.txt') -eq 3 ]"
[ $fail -eq 0 ] && echo "slurm jobarray: all passed" || { echo "slurm jobarray: failures"; cat "$tmp/cluster/slurmctld.log" | tail -20; }
exit $fail
