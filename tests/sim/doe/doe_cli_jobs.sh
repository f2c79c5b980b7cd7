#!/bin/sh
# The job-list path of `snowride-sim doe` (issue 9, ARCHITECTURE.md "Scale"):
# --emit-jobs, the jobs run by a shell engine (xargs -P 2, as GNU parallel
# would), `doe collect`. The collected responses must equal those of the same
# study run in-process: one run per point, same protocol, deterministic.
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
S=snowride-sim
if ! $S doe design -o "$T/probe.csv" 2>"$T/err"; then
    echo "skip: the default vehicle does not load: $(cat "$T/err")"; exit 77
fi
if $S run --help 2>&1 | grep -q "not part of this build"; then
    echo "skip: 'snowride-sim run' is not part of this build"; exit 77
fi
fails=0
F="--factor Ds=seat.damper.scale:0.8:1.2 --factor Dr=rear.damper.scale:0.8:1.2 --factor Kr=rear.spring.scale:0.8:1.2 --design full"
$S doe run $F -j 2 -o "$T/inproc" >/dev/null 2>"$T/err" || { echo "FAIL: in-process: $(cat "$T/err")"; exit 1; }
$S doe run $F --emit-jobs -o "$T/jobs" >"$T/emit.txt" 2>"$T/err" || { echo "FAIL: emit: $(cat "$T/err")"; exit 1; }
[ "$(wc -l < "$T/jobs/jobs.txt")" -eq 8 ] || { echo "FAIL: 8 job lines expected"; fails=$((fails+1)); }
xargs -P 2 -I CMD sh -c CMD < "$T/jobs/jobs.txt" >/dev/null 2>"$T/err" || { echo "FAIL: jobs: $(cat "$T/err")"; exit 1; }
$S doe collect "$T/jobs" >/dev/null 2>"$T/err" || { echo "FAIL: collect: $(cat "$T/err")"; exit 1; }
# run,kind, 3 natural, 3 coded, response, status (not the wall seconds)
cut -d, -f1-10 "$T/inproc/results.csv" | grep -v '^#' > "$T/a"
cut -d, -f1-10 "$T/jobs/analysis/results.csv" | grep -v '^#' > "$T/b"
if cmp -s "$T/a" "$T/b"; then echo "PASS: collected responses equal the in-process ones"
else echo "FAIL: collected responses differ:"; diff "$T/a" "$T/b"; fails=$((fails+1)); fi
# A missing run is reported with its number and the analysis goes on.
rm -rf "$T/jobs/runs/0003"
if $S doe collect "$T/jobs" -o "$T/partial" >/dev/null 2>"$T/err" &&
   grep -q "run 3" "$T/err" && grep -q '^3,.*,failed,' "$T/partial/results.csv" &&
   [ "$(grep -c ',ok,' "$T/partial/results.csv")" -eq 7 ]; then
    echo "PASS: a missing run store is reported ($(head -c 160 "$T/err")) and 7 runs analysed"
else
    echo "FAIL: partial collect: $(cat "$T/err")"; fails=$((fails+1))
fi
# --profile: the same trail given as a file gives the same study.
$S doe run $F --profile "$T/inproc/trail.csv" -j 2 -o "$T/prof" >/dev/null 2>"$T/err" || { echo "FAIL: --profile: $(cat "$T/err")"; exit 1; }
cut -d, -f1-10 "$T/prof/results.csv" | grep -v '^#' > "$T/c"
if cmp -s "$T/a" "$T/c"; then echo "PASS: --profile trail.csv reproduces the synthesised-trail study"
else echo "FAIL: --profile differs:"; diff "$T/a" "$T/c"; fails=$((fails+1)); fi
[ "$fails" -eq 0 ]
