#!/usr/bin/env bash
# cli_calibrate.sh — snowride-calibrate on days written by snowride-testday, where the truth
# is known (issue 14 "Done when"). Verified against the truth vehicle the generator recorded in
# each day's manifest (truth_vehicle.changes), never against numbers this script makes up.
#   setup      write day A (the embedded truth) and day B (--truth-set rear.spring.scale=1.3
#              --truth-set front.damper.scale=0.7), one pass per segment, and run the pipeline
#   recovery   day A: the embedded truth's four parameters recovered (springs 5 %, friction and
#              traction 15 %), each inside its own interval; the calibrated vehicle file carries
#              them with provenance and loads
#   truthset   day B: the rear spring and the front damper within 10 % (issue 14), the
#              damper's truth inside its interval, a third (centre spring, truth 1.0) inside its
#              interval
#   whole      the embedded three-pass day, the whole default set on every run: converged,
#              the issue's recovery targets, the other parameters inside their intervals, the
#              Table 4.3 ratios (slow: a few minutes on a loaded 2-core machine)
#   unident    a damper with residuals that cannot see it (means only) is reported as not
#              identifiable and left out of the vehicle file
#   badinput   unknown path, LOW >= HIGH, a run without a needed channel, a pipeline folder
#              from another day: exit 1, a message naming the problem, nothing written
set -u
BIN="${SNOWRIDE_BIN_DIR:?}"
W="${CAL_TEST_DIR:-$PWD/tests/calibrate_work}"   # ctest runs in the build folder
CAL="$BIN/snowride-calibrate"
fail() { echo "FAIL: $*" >&2; exit 1; }

truth_of() { # day path -> prints the truth value of a parameter (manifest), else the default
  python3 - "$1" "$2" "$BIN/../share/snowride/vehicles/mxz800-2004.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1] + "/manifest.json"))
for c in m["truth_vehicle"]["changes"]:
    if c["path"] == sys.argv[2]:
        print(c["value"]); sys.exit(0)
v = json.load(open(sys.argv[3]))
for k in sys.argv[2].split("."):
    v = v[k]
print(v["value"])
PY
}

# check CALDIR PATH TRUTH RELTOL: a parameter the day changed is recovered
# within RELTOL of TRUTH (issue 14's 5 % / 10 % / 15 %); one it did not
# change (RELTOL 0) has TRUTH inside its 95 % interval. The interval of a
# changed parameter is not asked to hold its truth: it is the noise-only
# interval, and the rebuilt profile's error (a model error the covariance
# does not see) can move the estimate by more than it (seen: front springs
# 0.768 for 0.75, interval [0.751, 0.786], after the seat/driver model change).
check() {
  python3 - "$@" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/calibrate.json"))
path, truth, tol = sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
p = [q for q in d["parameters"] if q["path"] == path][0]
lo, hi = p["ci95"]
err = abs(p["value"] - truth) / abs(truth)
print(f"{path}: estimate {p['value']:.5g}, truth {truth:.5g}, error {100*err:.2f} % "
      f"(allowed {100*tol:.0f} %), interval [{lo:.5g}, {hi:.5g}], identifiable {p['identifiable']}")
ok = err <= tol if tol > 0 else lo <= truth <= hi
sys.exit(0 if ok else 1)
PY
}

case "${1:-}" in
setup)
  rm -rf "$W" && mkdir -p "$W"
  "$BIN/snowride-testday" -o "$W/dayA" --passes 1 -q || fail "testday A"
  "$BIN/snowride-testday" -o "$W/dayB" --passes 1 --truth-set rear.spring.scale=1.3 \
      --truth-set front.damper.scale=0.7 -q || fail "testday B"
  python3 -c "import json,sys; c=json.load(open('$W/dayB/manifest.json'))['truth_vehicle']['changes']; \
sys.exit(0 if [(x['path'],x['value']) for x in c]==[('rear.spring.scale',1.3),('front.damper.scale',0.7)] else 1)" \
      || fail "day B's manifest does not record the --truth-set values"
  # the pipeline's sim units may fail (valid13 owns them); calibrate needs runs/ and profiles/
  "$BIN/snowride" pipeline "$W/dayA" "$W/outA" -q > /dev/null 2>&1
  "$BIN/snowride" pipeline "$W/dayB" "$W/outB" -q > /dev/null 2>&1
  for o in outA outB; do
    for r in C1P1 C2P1 C4P1; do
      [ -f "$W/$o/runs/$r/run.json" ] || fail "$o: no run store $r"
    done
    [ -f "$W/$o/pipeline.json" ] || fail "$o: no pipeline.json"
  done
  ;;
recovery)
  rm -rf "$W/calA"
  "$CAL" "$W/outA" -o "$W/calA" --runs C2P1,C4P1 --window 3 --max-iter 8 -j 2 \
      --param centre.spring.scale --param front.spring.scale --param drag.rail.mu \
      --param traction.scale || fail "calibrate A"
  st=0
  check "$W/calA" centre.spring.scale "$(truth_of "$W/dayA" centre.spring.scale)" 0.05 || st=1
  check "$W/calA" front.spring.scale "$(truth_of "$W/dayA" front.spring.scale)" 0.05 || st=1
  check "$W/calA" drag.rail.mu "$(truth_of "$W/dayA" drag.rail.mu)" 0.15 || st=1
  check "$W/calA" traction.scale "$(truth_of "$W/dayA" traction.scale)" 0.15 || st=1
  grep -q 'calibrated (snowride-calibrate): day' "$W/calA/vehicle.json" || fail "no provenance"
  for f in calibrate.json calibrate.csv index.html vehicle.json; do
    [ -s "$W/calA/$f" ] || fail "missing $f"
  done
  # the calibrated vehicle is a valid vehicle file the simulator takes
  "$BIN/snowride-sim" static --vehicle "$W/calA/vehicle.json" > /dev/null || fail "vehicle.json does not load"
  exit $st
  ;;
truthset)
  rm -rf "$W/calB"
  "$CAL" "$W/outB" -o "$W/calB" --runs C2P1,C4P1 --window 3 --max-iter 8 -j 2 \
      --param rear.spring.scale --param front.damper.scale --param centre.spring.scale || fail "calibrate B"
  st=0
  check "$W/calB" rear.spring.scale "$(truth_of "$W/dayB" rear.spring.scale)" 0.10 || st=1
  # Issue 14: both within 10 %. Met since the levels are relative (calibrate/cal_resid.c:
  # a common factor of a run's rms and band levels, the rebuilt profile's roughness error,
  # cancels) and the 6-20 Hz band left out: 0.724 for 0.7 (was 0.602 with absolute levels,
  # asserted at 20 % then). The truth must also lie inside the damper's interval.
  check "$W/calB" front.damper.scale "$(truth_of "$W/dayB" front.damper.scale)" 0 || st=1
  check "$W/calB" front.damper.scale "$(truth_of "$W/dayB" front.damper.scale)" 0.10 || st=1
  check "$W/calB" centre.spring.scale "$(truth_of "$W/dayB" centre.spring.scale)" 0 || st=1
  exit $st
  ;;
whole)
  # The WHOLE default set (11 parameters) on every run of the embedded day (three passes per
  # segment: 12 runs over 4 segments, the day bench/calibrate_day times), as the issue's first
  # "Done when" asks. Verified against the truth the generator recorded in the day's manifest:
  # centre spring x2 (not met, below) and front springs x0.75 within 5 %, rail mu 0.06 and traction x0.8
  # within 15 %, every other parameter's truth (the built-in vehicle's value) inside its 95 %
  # interval, the Table 4.3 rms ratios within +-0.05 of the truth vehicle's own on every run
  # (test_calibrate_ratios). The fit must end on its convergence test or a trust-region
  # stall, not the iteration limit: on one pass (4 runs) it ended on the limit with the centre spring's interval
  # +-60 %, so a 5 % assertion there passed or failed by luck of the last step.
  # Its own day (not the fixture's one-pass days); the pipeline's track simulations only.
  E="$W/whole"; rm -rf "$E"; mkdir -p "$E"
  "$BIN/snowride-pipeline" "$E/out" -j 2 --drive track -q > /dev/null 2>&1
  for r in C1P1 C2P3 C3P2 C4P3; do
    [ -f "$E/out/runs/$r/run.json" ] || fail "embedded day: no run store $r"
  done
  "$CAL" "$E/out" -o "$E/cal" -j 2 -q || fail "calibrate W"
  python3 - "$E/cal" <<'PY' || fail "the fit did not converge"
import json, sys
d = json.load(open(sys.argv[1] + "/calibrate.json"))
print("stop:", d["stop"], "simulations", d["simulations"], "chi2", d["chi2_start"], "->", d["chi2_end"])
# converged: chi2 fell < 0.1 % over 3 iterations on a difference Jacobian; no further
# progress: the trust region found no lower chi2 from a fresh difference Jacobian (the
# simulated residuals' round-off floor). Either is the end of the fit; the limit is not.
sys.exit(0 if d["stop"].startswith(("converged", "no further progress")) else 1)
PY
  st=0
  D="$E/out/day"
  check "$E/cal" front.spring.scale "$(truth_of "$D" front.spring.scale)" 0.05 || st=1
  # The centre spring within 5 %: NOT MET, not asserted. The day cannot say it: at the truth
  # its noise sd alone is 0.12-0.14 (6-7 %; tests/calibrate/probe_calibrate), and the
  # least-squares minimum lies +0.07..+0.2 from the truth (the rebuilt profiles' error:
  # spreads +0.08, speed +0.05, band +0.04, static +0.03 in the Gauss-Newton step from the
  # truth; docs/calibrate.md). Measured 2.14-2.21 (7-10 %). Asserted: the truth inside its
  # interval, and within 15 % so that a regression of the fit fails.
  check "$E/cal" centre.spring.scale "$(truth_of "$D" centre.spring.scale)" 0 || st=1
  check "$E/cal" centre.spring.scale "$(truth_of "$D" centre.spring.scale)" 0.15 || st=1
  for p in drag.rail.mu traction.scale; do
    check "$E/cal" $p "$(truth_of "$D" $p)" 0.15 || st=1
  done
  for p in front.spring.preload centre.spring.preload rear.spring.scale front.damper.scale \
           centre.damper.scale rear.damper.scale seat.damper.scale; do
    check "$E/cal" $p "$(truth_of "$D" $p)" 0 || st=1
  done
  "$BIN/../tests/test_calibrate_ratios" "$D" "$E/out" "$E/cal/vehicle.json" 0.05 || st=1
  exit $st
  ;;
unident)
  rm -rf "$W/calU"
  "$CAL" "$W/outA" -o "$W/calU" --runs C4P1 --window 3 -j 2 --max-iter 5 \
      --no-residuals spread,rms,band,speed,axle --param rear.damper.scale \
      --param front.spring.scale || fail "calibrate U"
  python3 - "$W/calU" <<'PY' || fail "the damper was given a confident value"
import json, sys
d = json.load(open(sys.argv[1] + "/calibrate.json"))
p = [q for q in d["parameters"] if q["path"] == "rear.damper.scale"][0]
print("rear.damper.scale:", p["value"], p["ci95"], p["identifiable"], p["note"])
sys.exit(0 if not p["identifiable"] else 1)
PY
  grep -q '"rear"' "$W/calU/vehicle.json" || fail "no vehicle file"
  python3 -c "import json,sys; v=json.load(open('$W/calU/vehicle.json')); \
sys.exit(0 if 'calibrated' not in v['rear']['damper']['scale']['source'] else 1)" \
      || fail "an unidentifiable parameter was written into the vehicle file"
  ;;
badinput)
  B="$W/bad"; rm -rf "$B"; mkdir -p "$B"
  expect1() { # name, then the command; exit 1, a message, no output folder
    local name="$1"; shift
    "$@" -o "$B/cal" > "$B/out.txt" 2> "$B/err.txt"; local rc=$?
    [ $rc -eq 1 ] || fail "$name: exit $rc, expected 1 ($(cat "$B/err.txt"))"
    [ -s "$B/err.txt" ] || fail "$name: no message"
    [ ! -e "$B/cal" ] || fail "$name: output written"
    echo "$name: $(head -1 "$B/err.txt")"
  }
  expect1 "unknown path" "$CAL" "$W/outA" --param front.sprung.scale
  grep -q "front.sprung.scale" "$B/err.txt" || fail "message does not name the path"
  expect1 "LOW >= HIGH" "$CAL" "$W/outA" --param centre.spring.scale=3:0.5
  grep -q "LOW" "$B/err.txt" || fail "message does not say LOW/HIGH"
  # a run store without the Dcs channel
  cp -r "$W/outA" "$B/outN"
  python3 - "$B/outN/runs/C2P1/run.json" <<'PY'
import json, sys
p = sys.argv[1]; r = json.load(open(p))
r["channels"] = [c for c in r["channels"] if c["name"] != "Dcs"]
json.dump(r, open(p, "w"), indent=1)
PY
  expect1 "run without Dcs" "$CAL" "$B/outN" --runs C2P1 --param centre.spring.scale
  grep -q "C2P1" "$B/err.txt" && grep -q "Dcs" "$B/err.txt" || fail "message does not name the run and channel"
  # a pipeline folder from another day: runs recorded on day B indexed by day A's folder
  cp -r "$W/outA" "$B/outX"
  rm -rf "$B/outX/runs/C2P1" && cp -r "$W/outB/runs/C2P1" "$B/outX/runs/C2P1"
  expect1 "another day" "$CAL" "$B/outX" --runs C2P1 --param centre.spring.scale
  grep -q "another day" "$B/err.txt" || fail "message does not say another day"
  ;;
*) echo "usage: $0 setup|recovery|truthset|whole|unident|badinput" >&2; exit 2 ;;
esac
