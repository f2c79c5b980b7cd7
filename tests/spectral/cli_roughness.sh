#!/bin/sh
# cli_roughness.sh — issue 16 through the program: a 130 m trail -> psd ->
# fit (Whittle default) gives 95 % intervals in the table, the JSON and the
# CSV, and Table 2.5's mean inside them for this seed; a time-domain PSD gets
# no ISO 8608 class; a blank-separated profile with x rounded to the mm (1 ft
# grid) is read by psd and iri; iri writes its parts and -q silences it.
set -eu
B=snowride-spectral
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"
fail() { echo "FAIL: $*"; exit 1; }
$B synth --law mean --length 130 --seed 1 -o m.csv -q
$B psd --profile m.csv -o p.csv
grep -q '^# nperseg: 2048$' p.csv || fail "profile segment rule (2048 for 130 m at 0.05 m)"
$B fit p.csv -o fit.json --csv fit.csv > table.txt
grep -q 'whittle' table.txt || fail "table names the estimator"
head -2 fit.csv | tail -1 | grep -q '^source,column,method,c0,c0_lo,c0_hi,s1,s1_lo,s1_hi,s2,s2_lo,s2_hi' || fail "CSV columns"
awk -F, 'NR == 3 { if (!($5 <= 0.0011273 && 0.0011273 <= $6 && $8 <= 1.13884 && 1.13884 <= $9 && $11 <= 5.3273 && 5.3273 <= $12)) exit 1 }' fit.csv \
  || fail "Table 2.5 mean inside the 95 % intervals (seed 1)"
grep -q '"ci95"' fit.json || fail "JSON intervals"
echo "PASS: fit intervals in table, JSON, CSV"

$B synth --law mean --time --spacing 0.01 --length 200 --channel Azs --unit m/s^2 -o run -q
$B psd --run run --channel Azs -o tp.csv
$B fit tp.csv -o tfit.json 2> warn.txt > /dev/null
grep -q '"why_none"' tfit.json || fail "time-domain PSD has no ISO class"
grep -q 'no ISO 8608 class' warn.txt || fail "time-domain warning"
echo "PASS: no ISO class for a time-domain PSD"

awk 'BEGIN { print "% road profile, 1 ft grid printed to the mm"; print "Distance Elevation";
  for (i = 0; i < 2000; i++) printf "%.3f   %.6f\n", 0.3048 * i * 0.1, 0.002 * sin(i / 9.0) + 0.001 * sin(i / 2.3) }' > road.txt
$B psd --profile road.txt -o road_psd.csv || fail "rounded blank-separated profile read"
$B iri --profile road.txt --segments 10:40 -o iri.csv > iri_out.txt
grep -q '^segment,10,40,' iri.csv || fail "iri segment row"
grep -q '^interval,0,' iri.csv || fail "iri interval rows"
grep -q 'IRI' iri_out.txt || fail "iri summary"
$B iri --profile road.txt -o iri2.csv -q > q.txt
[ ! -s q.txt ] || fail "-q silences iri"
echo "PASS: rounded text profile through psd and iri"
