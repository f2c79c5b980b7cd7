#!/bin/sh
# cli_ingest.sh — snowride-ingest end to end: --help, info, convert (with
# --csv/--mat; several tests: one run store each, --test), qa, --strict exit codes and "nothing written" on failure.
# Inputs: the committed seed corpus (writer-made SIE, text logs).
set -u
C="$SNOWRIDE_SOURCE_DIR/tests/ingest/corpus"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
check() { # what, expected exit, command...
    what=$1; want=$2; shift 2
    "$@" >"$T/out" 2>&1; rc=$?
    if [ "$rc" -ne "$want" ]; then echo "FAIL: $what: exit $rc, want $want"; cat "$T/out"; fail=1
    else echo "PASS: $what"; fi
}
has() { # what, pattern
    if grep -q -- "$2" "$T/out"; then echo "PASS: $1"; else echo "FAIL: $1 (no '$2')"; cat "$T/out"; fail=1; fi
}
check "--help" 0 snowride-ingest --help
check "convert --help lists --salvage" 0 snowride-ingest convert --help
has "--salvage documented" "--salvage"
check "usage error" 2 snowride-ingest convert
check "unknown command" 2 snowride-ingest frobnicate
check "info SIE" 0 snowride-ingest info "$C/sie_block/multi_index.sie"
has "two tests, index used" "2 tests, 6 channels"
has "located through the index" "index"
check "info text" 0 snowride-ingest info "$C/textlog/units_row.csv"
has "text channels" "Azl"
check "convert" 0 snowride-ingest convert "$C/sie_block/multi_index.sie" -o "$T/all" --csv --mat
has "a QA line per channel" "^c0 "
has "both tests converted" "2 run store(s)"
# two tests: one run store each, named by the test (issue 18)
R0="$T/all/multi_index_T0"
[ -f "$R0/run.json" ] && [ -f "$R0/qa.json" ] && [ -f "$R0/csv/100Hz.csv" ] && \
    [ -f "$R0/multi_index_T0.mat" ] && [ -f "$T/all/multi_index_T1/run.json" ] && \
    echo "PASS: a run store per test, each with qa.json, CSV, MAT" || \
    { echo "FAIL: outputs missing"; ls -R "$T/all"; fail=1; }
check "convert --test 0" 0 snowride-ingest convert "$C/sie_block/multi_index.sie" -o "$T/run" --test 0
[ -f "$T/run/run.json" ] && echo "PASS: --test picks one, at RUNDIR" || { echo "FAIL: --test"; fail=1; }
check "a test that does not exist" 1 snowride-ingest convert "$C/sie_block/multi_index.sie" -o "$T/no" --test 7
has "names the test" "no test 7"
[ ! -e "$T/no" ] && echo "PASS: nothing written" || { echo "FAIL: output left"; fail=1; }
check "not twice without --force" 1 snowride-ingest convert "$C/sie_block/multi_index.sie" -o "$T/run" --test 0
check "qa" 0 snowride-ingest qa "$T/run" -o "$T/qa.json"
[ -f "$T/qa.json" ] && echo "PASS: qa -o" || { echo "FAIL: qa -o"; fail=1; }
# the 10 Hz channels hold a sine sampled at 10 Hz: clean; --strict passes only if nothing fails
check "qa --strict on the run" 0 snowride-ingest qa "$T/run" --strict
# column a of flat.csv is constant for 3 s (flatline: >= 2 s)
check "convert --strict: a flat channel fails" 1 snowride-ingest convert "$C/textlog/flat.csv" \
    -o "$T/flat" --strict
[ ! -e "$T/flat" ] && echo "PASS: nothing written" || { echo "FAIL: output left"; fail=1; }
check "truncated SIE without --salvage" 1 snowride-ingest convert "$C/sie_block/tiny_truncated.sie" -o "$T/t"
has "names the offset" "tiny_truncated.sie:"
check "without --strict the flat channel is reported, exit 0" 0 snowride-ingest convert \
    "$C/textlog/flat.csv" -o "$T/flat2"
has "flatline reported" "flatline"
check "truncated SIE with --salvage" 0 snowride-ingest convert "$C/sie_block/tiny_truncated.sie" -o "$T/t" --salvage
exit $fail
