#!/bin/sh
# cli_bad_input.sh — every bad input of issue 4 gives a clear message and
# exit status 1, and leaves no output: too few samples, NaN in the data,
# non-uniform spacing, zero variance, overlap >= 100 %, unknown window,
# unknown weighting (and unknown detrend/averaging/method for good measure).
set -eu
B=snowride-spectral
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"
n=0
expect() { # expect NAME PATTERN command...
  name=$1; pat=$2; shift 2
  set +e
  "$@" > out.txt 2> err.txt
  rc=$?
  set -e
  if [ $rc -ne 1 ]; then echo "FAIL: $name: exit $rc, want 1"; cat err.txt; exit 1; fi
  if ! grep -q -- "$pat" err.txt; then echo "FAIL: $name: message lacks '$pat':"; cat err.txt; exit 1; fi
  if [ -e o.csv ]; then echo "FAIL: $name: partial output left"; exit 1; fi
  echo "PASS: $name: $(head -1 err.txt)"
  n=$((n + 1))
}
profile() { # profile FILE N ZFUNC: x = 0.05 i
  awk -v n="$2" -v f="$3" 'BEGIN { print "# spacing_m: 0.05"; print "x_m,z_m";
    for (i = 0; i < n; i++) { z = (f == "flat") ? 0.25 : 0.01 * sin(0.3 * i) + 0.001 * (i % 5);
      printf "%.10g,%.10g\n", 0.05 * i, z } }' > "$1"
}
profile good.csv 3000 wave
profile short.csv 100 wave
profile flat.csv 3000 flat
awk 'NR == 200 { sub(/,.*/, ",nan") } { print }' good.csv > nan.csv
awk -F, 'NR == 400 { printf "%.10g,%s\n", $1 + 0.013, $2; next } { print }' good.csv > irregular.csv
$B synth --law mean --time --spacing 0.002 --length 10 --channel Azs --unit m/s^2 -o run > /dev/null

expect "too few samples" "too few samples" $B psd --profile short.csv -N 256 -o o.csv
# Issue 16: a profile too short for the fit's band (3 m, 5 m), a ramp that the
# linear detrend leaves empty, an empty file, and fit on a PSD with too few
# bins below omega1 are refused.
expect "5 m too short for the band" "too short for the roughness band" $B psd --profile short.csv -o o.csv
profile three.csv 61 wave
expect "3 m too short for the band" "too short for the roughness band" $B psd --profile three.csv -o o.csv
awk 'BEGIN { print "x_m,z_m"; for (i = 0; i < 2000; i++) printf "%.2f,%.6f\n", 0.05 * i, 0.0005 * i }' > ramp.csv
expect "ramp, linear detrend" "nothing left after the linear detrend" $B psd --profile ramp.csv --detrend linear -o o.csv
: > empty.csv
expect "empty profile" "at least two points" $B psd --profile empty.csv -o o.csv
$B psd --profile three.csv -N 32 -o three_psd.csv 2> /dev/null
expect "fit of a 3 m PSD" "too few PSD bins for the fit's band" $B fit three_psd.csv -o o.csv
expect "NaN in data" "nan.csv:200" $B psd --profile nan.csv -o o.csv
expect "non-uniform spacing" "irregular.csv:400" $B psd --profile irregular.csv -o o.csv
expect "zero variance" "zero variance" $B psd --profile flat.csv -o o.csv
expect "overlap 100 %" "overlap" $B psd --profile good.csv --overlap 100 -o o.csv
expect "overlap 150 %" "overlap" $B psd --profile good.csv --overlap 150 -o o.csv
expect "unknown window" "unknown window 'kaiser'" $B psd --profile good.csv --window kaiser -o o.csv
expect "unknown detrend" "unknown detrend" $B psd --profile good.csv --detrend cubic -o o.csv
expect "unknown averaging" "unknown averaging" $B psd --profile good.csv --average mode -o o.csv
expect "unknown weighting" "unknown weighting 'Wz'" $B comfort --run run --channel Azs --weighting Wz -o o.csv
expect "unknown channel" "no channel 'Azq'" $B psd --run run --channel Azq -o o.csv
expect "unknown fit method" "unknown method" $B fit good.csv --method spline -o o.csv
expect "missing PSD file" "nope.csv" $B fit nope.csv -o o.csv
# Usage errors are exit 2, not 1.
set +e
$B psd --profile good.csv --overlap abc > /dev/null 2>&1
rc=$?
set -e
[ $rc -eq 2 ] || { echo "FAIL: malformed number: exit $rc, want 2"; exit 1; }
echo "PASS: malformed number is a usage error (exit 2)"
echo "$n bad inputs refused"
