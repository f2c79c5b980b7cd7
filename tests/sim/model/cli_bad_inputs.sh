#!/bin/sh
# Bad inputs to snowride-sim static/run: each must print a clear message
# naming the file or parameter and exit 1, writing no output (issue 6).
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
# expect CODE PATTERN command...
expect() {
    code=$1; pat=$2; shift 2
    "$@" >"$T/out" 2>&1
    rc=$?
    if [ "$rc" -ne "$code" ] || ! grep -q -- "$pat" "$T/out"; then
        echo "FAIL: '$*' -> exit $rc (want $code), output:"; cat "$T/out"; fail=1
    else
        echo "PASS: '$*' -> exit $rc: $(grep -m1 -- "$pat" "$T/out")"
    fi
}
# a level 12 m profile (too short for 33 m) and a 60 m one
awk 'BEGIN { print "x_m,z_m"; for (i = 0; i <= 240; i++) printf "%.2f,0\n", i * 0.05 }' >"$T/short.csv"
awk 'BEGIN { print "x_m,z_m"; for (i = 0; i <= 1200; i++) printf "%.2f,0\n", i * 0.05 }' >"$T/flat.csv"
V="$SNOWRIDE_SOURCE_DIR/sim/model/vehicles/mxz800-2004.json"
sed 's/"sinkage"/"sinkag"/' "$V" >"$T/typo.json"
sed '0,/"value": 30.0,/s//"value": -30.0,/' "$V" >"$T/negmass.json"
expect 1 "unknown parameter 'front.sprig.scale'" snowride-sim static --set front.sprig.scale=1
expect 1 "rail.mass" snowride-sim static --set rail.mass=-3
expect 1 "centre.spring.rate" snowride-sim static --set centre.spring.rate=-5
expect 1 "unknown parameter 'contact.ski.sinkag'" snowride-sim static --vehicle "$T/typo.json"
expect 1 "rail.mass' = -30" snowride-sim static --vehicle "$T/negmass.json"
expect 1 "profile covers" snowride-sim run "$T/short.csv" --speed 15 --distance 33 -o "$T/r1"
expect 1 "must be > 0" snowride-sim run "$T/flat.csv" --speed 0 --distance 20 -o "$T/r2"
expect 1 "must be > 0" snowride-sim run "$T/flat.csv" --speed -4 --distance 20 -o "$T/r3"
# a run store without tau_b: a coasting run, its tau_b renamed in run.json
snowride-sim run "$T/flat.csv" --coast --v0 5 --duration 0.2 --rate 50 -o "$T/coast" >/dev/null 2>&1 || { echo "FAIL: coast run"; fail=1; }
sed 's/"name":[[:space:]]*"tau_b"/"name": "torque_x"/' "$T/coast/run.json" >"$T/coast/run.json.new" && mv "$T/coast/run.json.new" "$T/coast/run.json"
expect 1 "no channel 'tau_b'" snowride-sim run "$T/flat.csv" --torque-from "$T/coast" --v0 5 -o "$T/r4"
# and the good paths work: P and PD control, a torque table, braking, a replay
expect 0 "rms Azb" snowride-sim run "$T/flat.csv" --speed 10 --distance 20 --rate 100 -o "$T/ok"
expect 0 "rms Azb" snowride-sim run "$T/flat.csv" --pd 4 --distance 10 --rate 100 -o "$T/pd"
printf '# t_s,tau_Nm\nt,tau\n0,0\n0.3,0\n0.35,400\n' >"$T/step.csv"
expect 0 "rms Azb" snowride-sim run "$T/flat.csv" --torque-table "$T/step.csv" --v0 5 --duration 1 --rate 100 -o "$T/tt"
expect 0 "rms Azb" snowride-sim run "$T/flat.csv" --coast --v0 15 --brake 500:0.2:1 --duration 1 --rate 100 -o "$T/br"
expect 0 "rms Azb" snowride-sim run "$T/flat.csv" --torque-from "$T/tt" --v0 5 --rate 100 -o "$T/replay"
# the track driver (issue 13): follows a run's Xg; a run without Xg is refused;
# a run that would leave its profile is an error, never extended flat
expect 0 "rms Azb" snowride-sim run "$T/flat.csv" --drive track --from "$T/ok" --rate 100 -o "$T/trk"
sed 's/"name":[[:space:]]*"Xg"/"name": "X_other"/' "$T/ok/run.json" >"$T/ok/run.json.new"
mkdir -p "$T/noxg" && cp "$T/ok/"* "$T/noxg/" && mv "$T/ok/run.json.new" "$T/noxg/run.json"
expect 1 "no channel 'Xg'" snowride-sim run "$T/flat.csv" --drive track --from "$T/noxg" -o "$T/r6"
expect 2 "needs --from" snowride-sim run "$T/flat.csv" --drive track -o "$T/r7"
expect 1 "profile is too short" snowride-sim run "$T/short.csv" --coast --v0 10 --duration 3 -o "$T/r8"
printf 't,tau\n0,0\n0.5,x\n' >"$T/bad.csv"
expect 1 "bad.csv:3" snowride-sim run "$T/flat.csv" --torque-table "$T/bad.csv" --v0 5 -o "$T/r5"
expect 1 "exists" snowride-sim run "$T/flat.csv" --speed 10 --distance 20 --rate 100 -o "$T/ok"
for d in r1 r2 r3 r4 r5 r6 r7 r8; do
    if [ -e "$T/$d" ]; then echo "FAIL: output $d written after an error"; fail=1; fi
done
exit $fail
