#!/bin/sh
# snowride pipeline --vehicle FILE (issue 14 item 4): every simulation unit
# takes the given vehicle file (by its absolute path) and lists it as an
# input, so a changed vehicle re-runs the simulations; a missing file is an
# error (exit 1) before anything is written.
set -u
T=$(mktemp -d "${TMPDIR:-/tmp}/snowride-pipe-vehicle-XXXXXX")
trap 'rm -rf "$T"' EXIT
fail=0
check() { if eval "$2"; then echo "PASS: $1"; else echo "FAIL: $1"; fail=1; fi; }
B="$SNOWRIDE_BIN_DIR"
cp "$B/../share/snowride/vehicles/mxz800-2004.json" "$T/my vehicle.json"
(cd "$T" && "$B/snowride" pipeline --default out --vehicle "my vehicle.json" --emit-jobs jobs -q); rc=$?
check "emit with --vehicle exits 0 (got $rc)" "[ $rc -eq 0 ]"
nsim=$(grep -c 'snowride-sim run ' "$T/jobs/jobs.txt")
nveh=$(grep -c -- "--vehicle '$T/my vehicle.json'" "$T/jobs/jobs.txt")
check "every simulation ($nsim) takes the vehicle ($nveh)" "[ $nsim -gt 0 ] && [ $nsim -eq $nveh ]"
(cd "$T" && "$B/snowride" pipeline --default out2 --vehicle nonexistent.json --emit-jobs jobs2 -q 2>"$T/err"); rc=$?
check "a missing vehicle file: exit 1 (got $rc)" "[ $rc -eq 1 ] && grep -q 'nonexistent.json' '$T/err'"
check "... and nothing written" "[ ! -e '$T/out2' ] && [ ! -e '$T/jobs2' ]"
[ $fail -eq 0 ] && echo "pipeline --vehicle: all passed"
exit $fail
