#!/bin/sh
# Job arrays on a real one-node Slurm (issue 19): a three-level plan whose
# level 1 is split into parts (MaxArraySize 3 for the plan), one unit made to
# fail. Checked against what Slurm itself did: every unit of levels 0-1 runs
# once, the unit after the failure is cancelled (not left pending), collect
# names the failure and its log, a second submit.sh runs only the failed unit
# and the one it held back, and then collect reports every unit ok.
# Then the same with two units per array task: a task runs its slice, the unit
# beside a failure still runs (once: in the same process as the failure),
# the level after is cancelled, and re-submission re-runs that task only,
# skipping its unit already ok.
# Skips (77) only when the daemons cannot start (slurm_local.sh says why).
set -u
. "$(cd "$(dirname "$0")" && pwd)/cluster_test.sh"

tool="$bin/../tests/jobplan_tool"
# round N DIR: submit DIR's plan, wait until the queue is empty, collect into
# $tmp/collectN.txt. Sets sub_rc, njobs (job arrays submitted) and col_rc.
round() {
  sh "$2/submit.sh" > "$tmp/submit$1.txt"; sub_rc=$?
  njobs=$(wc -l < "$tmp/submit$1.txt")
  wait_idle
  "$tool" collect "$2" > "$tmp/collect$1.txt"; col_rc=$?
}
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

round 1 "$tmp/jobs"
check "submit.sh exits 0 (got $sub_rc)" "[ $sub_rc -eq 0 ]"
check "one job per part: 4 jobs" "[ $njobs -eq 4 ]"
check "collect exits 1 with a failure (got $col_rc)" "[ $col_rc -eq 1 ]"
check "collect names the failed unit and its log" "grep -q 'failed (exit 1): b1, log .*/logs/b1.log' '$tmp/collect1.txt'"
check "the unit after the failure was cancelled, not run" "grep -q 'missing: c1' '$tmp/collect1.txt' && ! grep -q c1 '$runs'"
check "nothing left pending after the failure" "[ -z \"\$(squeue -h -n snowride-test-L2)\" ]"
check "every unit of levels 0-1 ran once" "[ \$(sort '$runs' | uniq | wc -l) -eq 5 ] && [ \$(wc -l < '$runs') -eq 5 ]"

touch "$tmp/fixed"
round 2 "$tmp/jobs"
check "second submit.sh exits 0 (got $sub_rc)" "[ $sub_rc -eq 0 ]"
check "second submit sends only the failed part and level 2: 2 jobs" "[ $njobs -eq 2 ]"
check "collect: all ok (exit $col_rc)" "[ $col_rc -eq 0 ] && grep -q 'ok 6 failed 0 missing 0' '$tmp/collect2.txt'"
check "re-submit ran b1 and c1 only" "[ \$(grep -c b1 '$runs') -eq 2 ] && [ \$(grep -c c1 '$runs') -eq 1 ] && [ \$(grep -c a1 '$runs') -eq 1 ]"

# Two units per task (K = 2) and MaxArraySize 3: parts of 2 tasks = 4 units.
# Each unit records its array task, so "same task" is what Slurm ran.
runs2="$tmp/runs2.txt"
u() { printf '%s\t%s\tlight\techo %s $SLURM_ARRAY_JOB_ID.$SLURM_ARRAY_TASK_ID >> %s%s\n' "$1" "$2" "$2" "$runs2" "${3:-}"; }
{ u 0 p1; u 1 q1 "; test -f $tmp/fixed2"; u 1 q2; u 1 q3; u 1 q4; u 1 q5; u 2 r1; } > "$tmp/spec2.tsv"
"$tool" slurm "$tmp/jobs2" 3 2 < "$tmp/spec2.tsv"; rc=$?
check "plan with 2 units per task written (exit $rc)" "[ $rc -eq 0 ]"
check "level 1 in parts of 2 tasks x 2 units: 4 + 1 units" "[ \$(wc -l < '$tmp/jobs2/level-1-part1.ids') -eq 4 ] && [ \$(wc -l < '$tmp/jobs2/level-1-part2.ids') -eq 1 ]"
check "the task time asks for both units" "grep -q -- '--time=4\$' '$tmp/jobs2/level-1-part1.sbatch'"
round 3 "$tmp/jobs2"
check "submit.sh (K=2) exits 0 (got $sub_rc)" "[ $sub_rc -eq 0 ] && [ $njobs -eq 4 ]"
check "K=2: collect names the failed unit, the level after cancelled" "[ $col_rc -eq 1 ] && grep -q 'failed (exit 1): q1' '$tmp/collect3.txt' && grep -q 'missing: r1' '$tmp/collect3.txt' && grep -q 'ok 5 failed 1 missing 1' '$tmp/collect3.txt'"
task_of() { awk -v u="$1" '$1 == u { print $2; exit }' "$runs2"; }
check "K=2: q1 and q2 ran in one array task, q3 and q4 in another" "[ -n \"\$(task_of q1)\" ] && [ \"\$(task_of q1)\" = \"\$(task_of q2)\" ] && [ \"\$(task_of q3)\" = \"\$(task_of q4)\" ] && [ \"\$(task_of q1)\" != \"\$(task_of q3)\" ]"
check "K=2: every unit of levels 0-1 ran once" "[ \$(wc -l < '$runs2') -eq 6 ] && [ \$(cut -d' ' -f1 '$runs2' | sort -u | wc -l) -eq 6 ]"
touch "$tmp/fixed2"
round 4 "$tmp/jobs2"
check "K=2: second submit sends the failed task's part and level 2: 2 jobs" "[ $sub_rc -eq 0 ] && [ $njobs -eq 2 ]"
check "K=2: collect all ok" "[ $col_rc -eq 0 ] && grep -q 'ok 7 failed 0 missing 0' '$tmp/collect4.txt'"
check "K=2: re-submit re-ran q1 (not its ok partner q2) and r1" "[ \$(grep -c '^q1 ' '$runs2') -eq 2 ] && [ \$(grep -c '^q2 ' '$runs2') -eq 1 ] && [ \$(grep -c '^r1 ' '$runs2') -eq 1 ] && [ \$(grep -c '^q3 ' '$runs2') -eq 1 ]"

"$tool" parallel "$tmp/par" < "$tmp/spec.tsv"; rc=$?
check "GNU parallel files: one per level" "[ $rc -eq 0 ] && [ \$(ls '$tmp/par' | wc -l) -eq 3 ] && [ \$(wc -l < '$tmp/par/level-1.txt') -eq 3 ]"
[ $fail -eq 0 ] && echo "slurm jobarray: all passed" || { echo "slurm jobarray: failures"; cat "$tmp/cluster/slurmctld.log" | tail -20; }
exit $fail
