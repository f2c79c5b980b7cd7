#!/bin/sh
# Stop warnings (issue 17 item 2): modes warns when a stop is engaged at its
# equilibrium, static --check fails on it, and the nominal vehicle is quiet.
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
snowride-sim modes --set rear.spring.scale=1.5 >"$T/out" 2>"$T/err"
if grep -q "stop engaged at the static equilibrium (pivot arm rear stop)" "$T/err"; then
    echo "PASS: modes warns: $(cat "$T/err")"
else
    echo "FAIL: modes --set rear.spring.scale=1.5 gave no stop warning:"; cat "$T/err"; fail=1
fi
snowride-sim modes >"$T/out" 2>"$T/err"
if grep -q "stop engaged" "$T/err"; then
    echo "FAIL: nominal modes warns:"; cat "$T/err"; fail=1
else
    echo "PASS: nominal modes: no stop warning"
fi
snowride-sim static --check --set rear.spring.scale=1.5 >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -eq 1 ] && grep -q "ENGAGED" "$T/out" && grep -q "stop is engaged" "$T/err"; then
    echo "PASS: static --check with an engaged stop exits 1"
else
    echo "FAIL: static --check with an engaged stop: exit $rc"; cat "$T/out" "$T/err"; fail=1
fi
snowride-sim static --check -q >"$T/out" 2>"$T/err"
rc=$?
if [ "$rc" -eq 0 ] && [ ! -s "$T/out" ]; then
    echo "PASS: static --check -q: exit 0, nothing on stdout"
else
    echo "FAIL: static --check -q: exit $rc, stdout:"; cat "$T/out"; fail=1
fi
exit $fail
