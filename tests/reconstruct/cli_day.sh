#!/bin/sh
# End to end through the programs (docs/reconstruct.md "Example"): the
# profiling half of the test day, ingest, both drift modes, ERD; then the
# generator's determinism and its refusal to overwrite.
set -eu
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"
snowride-profiling-day DAY --seed 7 >/dev/null
snowride-profiling-day DAY2 --seed 7 >/dev/null
cmp DAY/raw/PS2.sie DAY2/raw/PS2.sie
cmp DAY/manifest.json DAY2/manifest.json
if snowride-profiling-day DAY --seed 7 2>/dev/null; then echo "overwrote DAY"; exit 1; fi
snowride-ingest convert DAY/raw/PS2.sie --manifest DAY/manifest.json -o runs/PS2 >/dev/null
snowride-reconstruct profile runs/PS2 --geometry DAY/geometry/ski.json \
    --survey DAY/survey/S2.csv --erd -o S2.csv
snowride-reconstruct profile runs/PS2 --geometry DAY/geometry/ski.json \
    --survey DAY/survey/S2.csv --drift endpoints -o S2e.csv
test -s S2.csv && test -s S2.drift.json && test -s S2.erd && test -s S2e.drift.json
head -1 S2.erd | grep -q ERDFILEV2.00
grep -q '"mode":.*"survey"' S2.drift.json
grep -q '"mode":.*"endpoints"' S2e.drift.json
grep -q '^# drift_correction: survey linear' S2.csv
# the same run rebuilt twice gives the same bytes
snowride-reconstruct profile runs/PS2 --geometry DAY/geometry/ski.json \
    --survey DAY/survey/S2.csv -o S2b.csv >/dev/null
cmp S2.csv S2b.csv
# -q: nothing on stdout or stderr (issue 12), the same profile
snowride-reconstruct profile runs/PS2 --geometry DAY/geometry/ski.json \
    --survey DAY/survey/S2.csv -q -o S2q.csv >out.txt 2>err.txt
test ! -s out.txt && test ! -s err.txt
cmp S2.csv S2q.csv
# a missing input: exit 1 naming it, nothing written
if snowride-reconstruct profile runs/NOPE --geometry DAY/geometry/ski.json \
    --survey DAY/survey/S2.csv -o S2n.csv 2>err.txt; then echo "accepted a missing run"; exit 1; fi
grep -q 'runs/NOPE' err.txt && test ! -e S2n.csv
echo "cli_day: ok"
