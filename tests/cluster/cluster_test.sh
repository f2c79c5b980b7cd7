# cluster_test.sh — sourced by the tests/cluster scripts: a temporary folder
# with a one-node Slurm started in it (skip, exit 77, when it cannot start),
# the check helper, and a wait for the queue to empty. Sets here, bin, tmp,
# fail and SLURM_CONF; stops the daemons and removes tmp at exit.
here=$(cd "$(dirname "$0")" && pwd)
bin=$(cd "${SNOWRIDE_BIN_DIR:?}" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/snowride-cluster-XXXXXX")
fail=0
check() { if eval "$2"; then echo "PASS: $1"; else echo "FAIL: $1"; fail=1; fi; }
cleanup() { sh "$here/slurm_local.sh" stop "$tmp/cluster"; rm -rf "$tmp"; }
trap cleanup EXIT INT TERM
cluster_env=$(sh "$here/slurm_local.sh" start "$tmp/cluster"); rc=$?
[ $rc -eq 77 ] && exit 77
[ $rc -eq 0 ] || { echo "FAIL: cluster start (exit $rc)"; exit 1; }
eval "$cluster_env"
# Until no job of this cluster is queued (at most 300 s).
wait_idle() {
  i=0
  while [ $i -lt 1500 ] && [ -n "$(squeue -h 2>/dev/null)" ]; do sleep 0.2; i=$((i+1)); done
}
