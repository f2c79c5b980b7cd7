#!/bin/sh
# Bad inputs of `snowride-sim doe` (issue 9): each gives a clear message and
# exit 1 (usage errors exit 2), and no output is left behind.
# Usage: doe_cli_bad.sh [vehicle]   (the "vehicle" cases need the default vehicle)
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
expect() { # expect CODE PATTERN -- command...
    code=$1; pat=$2; shift 3
    "$@" >"$T/out" 2>"$T/err"; rc=$?
    if [ "$rc" -ne "$code" ] || ! grep -q -- "$pat" "$T/err"; then
        echo "FAIL: $* -> exit $rc (want $code), stderr: $(cat "$T/err")"; fails=$((fails+1))
    else
        echo "PASS: $* -> exit $rc: $(head -c 200 "$T/err")"
    fi
}
S=snowride-sim
if [ "${1:-}" = vehicle ]; then
    if ! $S doe design -o "$T/probe.csv" 2>"$T/err"; then
        echo "skip: the default vehicle does not load: $(cat "$T/err")"; exit 77
    fi
    expect 1 "is not a parameter" -- $S doe design --factor Kx=rear.sprung.scale:0.8:1.2 -o "$T/a.csv"
    expect 1 "more than --max-runs 100" -- $S doe design --design full --max-runs 100 -o "$T/b.csv"
    expect 1 "more than --max-runs 10" -- $S doe run --max-runs 10 -j 1 -o "$T/c"
    expect 1 "letter 'X'" -- $S doe design --factor Kf=front.spring.scale:0.8:1.2 --factor Kr=rear.spring.scale:0.8:1.2 --factor Dr=rear.damper.scale:0.8:1.2 --design frac --fraction 1 --generators C=ABX -o "$T/e.csv"
    expect 1 "not admissible" -- $S doe design --factor Kf=front.spring.scale:-1:1.2 -o "$T/d.csv"
    expect 1 "expected two different factor names" -- $S doe run --contour Kr,Xx -o "$T/f"
    for f in a.csv b.csv c d.csv f; do
        [ -e "$T/$f" ] && { echo "FAIL: $f left behind"; fails=$((fails+1)); }
    done
else
    expect 1 "low 1.2 must be below high 0.8" -- $S doe design --factor Kr=rear.spring.scale:1.2:0.8 -o "$T/a.csv"
    expect 1 "low 1 must be below high 1" -- $S doe run --factor Kr=rear.spring.scale:1:1 -o "$T/b"
    expect 1 "expected \[NAME=\]PATH:LOW:HIGH" -- $S doe design --factor rear.spring.scale:0.8 -o "$T/c.csv"
    expect 1 "unknown metric" -- $S doe run --response Azb:median -o "$T/d"
    expect 2 "-o DIR is required" -- $S doe run
    expect 2 "unknown action" -- $S doe frobnicate
    expect 1 "design.csv" -- $S doe collect "$T/nothing"
fi
[ "$fails" -eq 0 ]
