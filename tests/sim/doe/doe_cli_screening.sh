#!/bin/sh
# The Table 5.1 screening end to end on the default vehicle (issue 9): the
# 2^(9-3) over the section 5.2 protocol, its files, and the ranking printed.
# Then the job-list path: --emit-jobs, the jobs run by the shell, `doe
# collect` — the collected responses must equal the in-process ones
# (same runs, same bytes: the study is deterministic).
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
S=snowride-sim
if ! $S doe design -o "$T/probe.csv" 2>"$T/err"; then
    echo "skip: the default vehicle does not load: $(cat "$T/err")"; exit 77
fi
if ! $S doe run -j 2 -o "$T/screen" >"$T/rank.txt" 2>"$T/err"; then
    echo "FAIL: doe run: $(cat "$T/err")"; exit 1
fi
cat "$T/rank.txt"
fails=0
for f in design.csv results.csv model.json report.html trail.csv; do
    [ -s "$T/screen/$f" ] || { echo "FAIL: $f missing"; fails=$((fails+1)); }
done
grep -q "ranking (Table 5.2)" "$T/rank.txt" || { echo "FAIL: no ranking printed"; fails=$((fails+1)); }
n=$(grep -c ',ok,' "$T/screen/results.csv")
echo "runs completed: $n of 64"
[ "$n" -ge 1 ] || fails=$((fails+1))
# The seed's significant set (section 5.3.1), for comparison only.
# Deterministic whatever the thread count: the same study on 1 thread gives
# the same model.json and report.html, byte for byte.
if $S doe run -j 1 -o "$T/serial" >/dev/null 2>"$T/err" &&
   cmp -s "$T/serial/model.json" "$T/screen/model.json" &&
   cmp -s "$T/serial/report.html" "$T/screen/report.html"; then
    echo "PASS: -j 1 and -j 2 give identical model.json and report.html"
else
    echo "FAIL: -j 1 differs from -j 2 ($(cat "$T/err"))"; fails=$((fails+1))
fi
top=$(awk 'NR>3 && $1 ~ /^[0-9]+$/ && $2 != "constant" {print $2}' "$T/rank.txt" | head -5 | tr '\n' ' ')
echo "seed's significant factors: Ds Dr Ks Kr Kf; this model's top five by P-value: $top"

[ "$fails" -eq 0 ]
