#!/bin/sh
# The embedded day's pipeline through a real one-node Slurm (issue 19):
# `snowride pipeline OUT --cluster slurm DIR` writes nothing outside DIR (run
# from an empty folder with an empty HOME and TMPDIR);
# submit.sh runs every unit as an array task; `collect OUT` reports them done;
# the outputs are byte-identical to the in-process run's (logs, stamps and
# the run-time markers aside). Then a failure as it happens on clusters (a
# program missing on the nodes: snowride-spectral left out of the prefix)
# is reported by collect with its log, the units after it are cancelled, and
# a second submit.sh with the full prefix runs only those units.
# Skips (77) only when the daemons cannot start (slurm_local.sh says why).
set -u
. "$(cd "$(dirname "$0")" && pwd)/cluster_test.sh"
# Programs only through the prefix (never the build's bin on PATH).
PATH=$(printf '%s' "$PATH" | tr ':' '\n' | grep -vx "$bin" | paste -sd: -)
export PATH

O="$tmp/out"
"$bin/snowride" pipeline --default "$O" -q -j 2; rc=$?
check "in-process pipeline exits 0 (got $rc)" "[ $rc -eq 0 ]"
mv "$O" "$tmp/ref"

emit_only_into "$tmp/jobs" "$bin/snowride" pipeline --default "$O" --cluster slurm "$tmp/jobs" -q
check "--cluster slurm exits 0 (got $emit_rc)" "[ $emit_rc -eq 0 ]"
check "nothing written outside the job folder (extra: '$emit_extra')" "[ ! -e '$O' ] && [ -z '$emit_extra' ] && [ \"\$(ls '$tmp' | sort | paste -sd, -)\" = 'cluster,jobs,ref' ]"
check "no path of the emitting build in the tasks" "! grep -q '$bin' '$tmp/jobs'/*.tasks"
check "one unit per array task by default (a day's levels are small)" "grep -q ', 1 per task' '$tmp/jobs/level-1.sbatch'"
"$bin/snowride" pipeline --default "$tmp/out3" --cluster slurm "$tmp/jobs3" --units-per-task 3 -q
check "--units-per-task 3: three units per task" "grep -q ', 3 per task' '$tmp/jobs3/level-1.sbatch' && grep -q 'level-1 \"\$SLURM_ARRAY_TASK_ID\" 3$' '$tmp/jobs3/level-1.sbatch'"
rm -rf "$tmp/jobs3"

# A prefix that lacks snowride-spectral, as a node image might.
mkdir -p "$tmp/partial/bin" "$tmp/partial/share"
for p in "$bin"/snowride*; do [ "$(basename "$p")" = snowride-spectral ] || ln -s "$p" "$tmp/partial/bin/"; done
ln -s "$bin/../share/snowride" "$tmp/partial/share/snowride"
SNOWRIDE_PREFIX="$tmp/partial" sh "$tmp/jobs/submit.sh" > "$tmp/submit1.txt"; rc=$?
check "submit.sh exits 0 (got $rc)" "[ $rc -eq 0 ]"
wait_idle
"$bin/snowride" pipeline collect "$O" > "$tmp/collect1.txt" 2>&1; rc=$?
check "collect exits 1 while units failed (got $rc)" "[ $rc -eq 1 ]"
check "collect names a failed spectral unit (psd) and its log" "grep -q 'failed (exit 127): psd_.*logs/psd_' '$tmp/collect1.txt'"
check "the report's unit was cancelled, not run" "grep -q 'missing: validate' '$tmp/collect1.txt'"
check "nothing left pending" "[ -z \"\$(squeue -h)\" ]"
nsetup=$(wc -l < "$tmp/submit1.txt")

SNOWRIDE_PREFIX="$bin/.." sh "$tmp/jobs/submit.sh" > "$tmp/submit2.txt"; rc=$?
check "second submit.sh exits 0 (got $rc)" "[ $rc -eq 0 ]"
check "the second submit leaves out the levels already done" "[ \$(wc -l < '$tmp/submit2.txt') -lt $nsetup ] && ! grep -q '^level-0 ' '$tmp/submit2.txt'"
wait_idle
"$bin/snowride" pipeline collect "$O" > "$tmp/collect2.txt" 2>&1; rc=$?
check "collect: every unit done (exit $rc)" "[ $rc -eq 0 ] && grep -q 'report: .*index.html' '$tmp/collect2.txt'"
[ $rc -eq 0 ] || cat "$tmp/collect2.txt"

# Byte-identical outputs (logs, stamps and markers are the runs' own).
diff -r -q -x logs -x stamps -x .snowride-jobs "$tmp/ref" "$O" > "$tmp/diff.txt" 2>&1; rc=$?
check "outputs byte-identical to the in-process run" "[ $rc -eq 0 ]"
[ $rc -eq 0 ] || head -20 "$tmp/diff.txt"
[ $fail -eq 0 ] && echo "slurm pipeline: all passed" || echo "slurm pipeline: failures"
exit $fail
