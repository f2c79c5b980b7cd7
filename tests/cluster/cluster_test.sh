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
# emit_only_into DIR CMD...: run an emitting command from an empty working
# folder with an empty HOME and TMPDIR (issue 19: emitting writes nothing
# outside DIR). Sets emit_rc (CMD's exit code) and emit_extra (what was
# written outside DIR: new entries of $tmp other than DIR, and anything in
# the working folder, HOME or TMPDIR; empty when nothing). DIR must be
# directly in $tmp.
emit_only_into() {
  d="$1"; shift
  e="$tmp/emit-env"; mkdir -p "$e/cwd" "$e/home" "$e/tmp"
  before=$(ls -A "$tmp")
  (cd "$e/cwd" && HOME="$e/home" TMPDIR="$e/tmp" "$@"); emit_rc=$?
  emit_extra=$( { ls -A "$tmp" | grep -vxF "$(basename "$d")" | grep -vxF -e "$before";
                  find "$e" -mindepth 2; } | paste -sd' ' -)
  rm -rf "$e"
}
