#!/bin/sh
# snowride pipeline DAY OUT --calibrate (issue 14 item 4) on a one-pass day
# written by snowride-testday (the embedded truth: centre spring x2), kept
# short: one run, two parameters, a 3 s window. Verified against the plan's
# own dependency levels (calibrate after the motion and profile units, each
# Sim_cal after calibrate, validate after every Sim_cal), the files the
# stages leave, and the truth the day's manifest records (the calibrated
# centre spring must move from the default 1 most of the way to the truth).
set -u
B="$SNOWRIDE_BIN_DIR"
T=$(mktemp -d "${TMPDIR:-/tmp}/snowride-pipe-cal-XXXXXX")
trap 'rm -rf "$T"' EXIT
nfail=0
check() { # NAME CONDITION: the condition (a shell line) must hold
  if eval "$2"; then
    echo "PASS: $1"
  else
    echo "FAIL: $1"
    nfail=$((nfail + 1))
  fi
}
"$B/snowride-testday" -o "$T/day" --passes 1 -q || { echo "FAIL: testday"; exit 1; }
ARGS='--runs C2P1 --param centre.spring.scale --param front.spring.scale --window 3 --max-iter 12'
# the plan: levels of the units (jobs.txt groups them by "# level k")
"$B/snowride" pipeline "$T/day" "$T/out0" --calibrate-args "$ARGS" --emit-jobs "$T/jobs" -q
check "emit with --calibrate exits 0" "[ $? -eq 0 ]"
awk '/^# level/{l=$3} /^#/{next} / (motion|profile) /{print "pre", l}
     /snowride-calibrate /{print "cal", l} /sim_cal/{print "simcal", l}
     /snowride-validate --day/{print "val", l}' "$T/jobs/jobs.txt" > "$T/levels"
check "one calibrate unit" "[ \$(grep -c '^cal ' '$T/levels') -eq 1 ]"
check "calibrate after every motion and profile unit" \
  "awk '/^pre/{if(\$2>m)m=\$2} /^cal/{c=\$2} END{exit !(c>m)}' '$T/levels'"
check "four Sim_cal units (one per vehicle run), after calibrate, before validate" \
  "awk '/^cal/{c=\$2} /^simcal/{n++; if(\$2<=c)bad=1; if(\$2>s)s=\$2} /^val/{v=\$2}
        END{exit !(n==4 && !bad && v>s)}' '$T/levels'"
# the run
"$B/snowride" pipeline "$T/day" "$T/out" --calibrate-args "$ARGS" -q > "$T/stdout" 2> "$T/stderr"
rc=$?
check "pipeline --calibrate exits 0 (got $rc; $(tail -3 "$T/stderr"))" "[ $rc -eq 0 ]"
for f in calibrate/vehicle.json calibrate/index.html calibrate/calibrate.json report/index.html; do
  check "OUT/$f written" "[ -s '$T/out/$f' ]"
done
for r in C1P1 C2P1 C3P1 C4P1; do
  check "Sim_cal of $r" "[ -s '$T/out/sim_cal/$r/run.json' ]"
done
check "the Sim_cal runs used the calibrated vehicle" \
  "grep -q '$T/out/calibrate/vehicle.json' '$T/out/sim_cal/C2P1/run.json'"
check "pipeline.json lists Sim_cal for every run" \
  "python3 -c \"import json,sys; d=json.load(open('$T/out/pipeline.json')); \
sys.exit(0 if all('Sim_cal' in [s['label'] for s in r['sims']] for r in d['runs']) else 1)\""
check "the day report links the calibration page" \
  "grep -q 'href=\"../calibrate/index.html\"' '$T/out/report/index.html'"
check "a run page shows Sim_cal beside Sim_track" \
  "grep -q 'Sim_cal' '$T/out/report/runs/C2P1.html' && grep -q 'Sim_track' '$T/out/report/runs/C2P1.html'"
# against the day's truth (manifest): centre spring x2, front springs x0.75
python3 - "$T/out/calibrate/calibrate.json" "$T/day/manifest.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); m = json.load(open(sys.argv[2]))
truth = {c["path"]: c["value"] for c in m["truth_vehicle"]["changes"]}
ok = True
for path in ("centre.spring.scale", "front.spring.scale"):
    p = [q for q in d["parameters"] if q["path"] == path][0]
    print(f"{path}: calibrated {p['value']:.4g}, truth {truth[path]}")
    ok = ok and abs(p["value"] - truth[path]) <= 0.1 * truth[path]
sys.exit(0 if ok else 1)
PY
check "calibrated centre and front springs within 10 % of the truth" "[ $? -eq 0 ]"
[ $nfail -eq 0 ] && echo "pipeline --calibrate: all passed"
[ $nfail -eq 0 ]
