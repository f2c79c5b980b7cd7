#!/bin/sh
# -q silences the human summary on stdout of static, modes, impulse, sine
# and doe (issue 12 item 2/5); without it each prints one. Outputs asked for
# with -o are still written.
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
check() {
    name=$1; shift
    "$@" >"$T/loud" 2>/dev/null; rc1=$?
    "$@" -q >"$T/quiet" 2>/dev/null; rc2=$?
    if [ "$rc1" -eq 0 ] && [ "$rc2" -eq 0 ] && [ -s "$T/loud" ] && [ ! -s "$T/quiet" ]; then
        echo "PASS: $name: $(wc -c <"$T/loud") bytes, none with -q"
    else
        echo "FAIL: $name: exit $rc1/$rc2, $(wc -c <"$T/loud") bytes, $(wc -c <"$T/quiet") with -q"; fail=1
    fi
}
check static snowride-sim static
check modes snowride-sim modes
check "modes --linear" snowride-sim modes --linear
check "impulse --linear" snowride-sim impulse --linear --duration 5
check "sine --linear" snowride-sim sine --linear --set cf=700 --set cr=900 --count 4
rm -rf "$T/d1" "$T/d2"
snowride-sim doe design -o "$T/d1.csv" >"$T/loud" 2>/dev/null
snowride-sim doe design -o "$T/d2.csv" -q >"$T/quiet" 2>/dev/null
if [ -s "$T/loud" ] && [ ! -s "$T/quiet" ] && [ -s "$T/d2.csv" ]; then
    echo "PASS: doe design: summary silenced, the design still written"
else
    echo "FAIL: doe design -q"; fail=1
fi
exit $fail
