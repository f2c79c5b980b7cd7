#!/bin/sh
# Relocatable and installable (issue 12 item 4): `cmake --install` into a
# temporary prefix, the prefix moved elsewhere (so nothing can point back at
# where it was installed), then the main job run from the moved copy: the
# embedded test day through every stage, the report written. The built-in
# vehicle read is the moved prefix's own (not the build tree's), and a
# program copied without its data says where it looked (exit 1).
set -u
build="${SNOWRIDE_BUILD_DIR:?}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/snowride-install-XXXXXX")
fail=0
check() { if eval "$2"; then echo "PASS: $1"; else echo "FAIL: $1"; fail=1; fi; }
cleanup() { rm -rf "$tmp"; }
trap cleanup EXIT INT TERM

cmake --install "$build" --prefix "$tmp/p" >"$tmp/install.log" 2>&1; rc=$?
check "cmake --install exits 0 (got $rc)" "[ $rc -eq 0 ]"
for p in snowride snowride-ingest snowride-reconstruct snowride-spectral snowride-sim \
         snowride-validate snowride-pipeline snowride-testday; do
  check "installs bin/$p" "[ -x '$tmp/p/bin/$p' ]"
done
check "installs the default vehicle" "[ -f '$tmp/p/share/snowride/vehicles/mxz800-2004.json' ]"

mv "$tmp/p" "$tmp/moved"
B="$tmp/moved/bin"
env -u SNOWRIDE_PREFIX "$B/snowride-sim" static >"$tmp/static.txt" 2>&1; rc=$?
check "moved snowride-sim static exits 0 (got $rc)" "[ $rc -eq 0 ]"
check "it reads the moved prefix's vehicle" "grep -q '$tmp/moved/share/snowride/vehicles/mxz800-2004.json' '$tmp/static.txt'"

(cd "$tmp" && env -u SNOWRIDE_PREFIX "$B/snowride" pipeline --default "$tmp/out" >"$tmp/main.log" 2>&1); rc=$?
check "main job from the moved prefix exits 0 (got $rc)" "[ $rc -eq 0 ]"
check "the report is written" "[ -s '$tmp/out/report/index.html' ]"
[ $rc -eq 0 ] || tail -20 "$tmp/main.log"

# A program whose data is gone reports where it looked (exit 1), not a crash.
mkdir -p "$tmp/bare/bin" && cp "$B/snowride-sim" "$tmp/bare/bin/"
env -u SNOWRIDE_PREFIX "$tmp/bare/bin/snowride-sim" static >"$tmp/bare.txt" 2>&1; rc=$?
check "without its data: exit 1 (got $rc)" "[ $rc -eq 1 ]"
check "without its data: names the path it looked for" "grep -q '$tmp/bare/share/snowride/vehicles' '$tmp/bare.txt'"

[ $fail -eq 0 ] && echo "install: all passed" || echo "install: failures"
exit $fail
