#!/bin/sh
# bench/cluster_lhs.sh — a large study as users would run it (issue 19): a
# 4,096-point Latin hypercube over Table 5.1's nine factors, through a local
# one-node Slurm (tests/cluster/slurm_local.sh) and in-process with -j N on
# the same machine; prints points per second of both and their ratio. The
# points go several to an array task (core/jobarray.h units per task: by
# default sized from a point's cost, K = 128 for 4,096 points; a third
# argument sets K).
# Run by scripts/bench.sh (needs root and the slurm packages; says why not).
#   sh bench/cluster_lhs.sh BUILD_DIR [POINTS [UNITS_PER_TASK]]
set -u
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:?build dir}" && pwd)
n="${2:-4096}"
upt="${3:-}"
bin="$build/bin"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/snowride-bench-lhs-XXXXXX")
cleanup() { sh "$here/../tests/cluster/slurm_local.sh" stop "$tmp/cluster"; rm -rf "$tmp"; }
trap cleanup EXIT INT TERM
jobs=$(nproc)
now() { date +%s.%N; }
F="--design lhs --runs $n --model linear --max-runs $n"

t0=$(now)
"$bin/snowride-sim" doe run $F -j "$jobs" -q -o "$tmp/inproc" || { echo "in-process study failed"; exit 1; }
t1=$(now)
out=$(sh "$here/../tests/cluster/slurm_local.sh" start "$tmp/cluster") || { echo "bench_cluster_lhs: Slurm did not start: skipped"; exit 0; }
eval "$out"
t2=$(now)
"$bin/snowride-sim" doe run $F --cluster slurm ${upt:+--units-per-task $upt} -q -o "$tmp/study" || { echo "emit failed"; exit 1; }
k=$(sed -n 's/^# .* units of level 0 .*, \([0-9]*\) per task.*/\1/p' "$tmp/study"/level-0*.sbatch | head -1)
ntasks=$(( (n + k - 1) / k ))
SNOWRIDE_PREFIX="$build" sh "$tmp/study/submit.sh" > "$tmp/submit.txt" || { echo "submit failed"; exit 1; }
while [ -n "$(squeue -h 2>/dev/null)" ]; do sleep 0.5; done
t3=$(now)
"$bin/snowride" pipeline collect "$tmp/study" > "$tmp/collect.txt" 2>&1
done_line=$(grep '^units:' "$tmp/collect.txt")
grep -m 5 '^failed' "$tmp/collect.txt" # the first failures, with their logs, when there are any
python3 - "$n" "$jobs" "$t0" "$t1" "$t2" "$t3" "$done_line" "$(wc -l < "$tmp/submit.txt")" "$k" "$ntasks" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import sys
n, jobs = int(sys.argv[1]), int(sys.argv[2])
t0, t1, t2, t3 = map(float, sys.argv[3:7])
inproc, slurm = t1 - t0, t3 - t2
print(f"LHS over Table 5.1's nine factors, {n} points, §5.2 protocol per point, {jobs} cores")
print(f"  in-process  -j {jobs}:  {inproc:8.1f} s  {n / inproc:8.1f} points/s")
print(f"  local Slurm (1 node, {jobs} CPUs, {sys.argv[8]} job arrays, {sys.argv[10]} array tasks of"
      f" {sys.argv[9]} points, one process per point, + collect):"
      f" {slurm:8.1f} s  {n / slurm:8.1f} points/s")
print(f"  Slurm / in-process wall: {slurm / inproc:.2f} (the scheduler's and one process per point's cost;"
      f" a cluster pays it once per node, in parallel)")
print(f"  collect: {sys.argv[7]}")
print(f"  load average at the end: {sys.argv[11]}")
PY
