#!/usr/bin/env bash
# Builds (Release, build-release/) and runs every benchmark in bench/; each
# prints its figures and the ratio against its peer in the same run. Not part
# of the test suite: timings belong here. Pass names to run only some:
#   bash scripts/bench.sh bench_sim_protocol bench_doe_screening
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/deps.sh" --test
bash "$root/scripts/build.sh" "$root/build-release" -DCMAKE_BUILD_TYPE=Release
status=0
for b in "$root"/build-release/bench/bench_*; do
  [ -f "$b" ] && [ -x "$b" ] || continue
  name="$(basename "$b")"
  if [ $# -gt 0 ] && ! printf '%s\n' "$@" | grep -qx "$name"; then continue; fi
  echo "== $name =="
  "$b" || status=1
done
# Shell benchmarks (whole-command studies): bench/*.sh BUILD_DIR.
for b in "$root"/bench/*.sh; do
  [ -f "$b" ] || continue
  name="bench_$(basename "$b" .sh)"
  if [ $# -gt 0 ] && ! printf '%s\n' "$@" | grep -qx "$name"; then continue; fi
  echo "== $name =="
  sh "$b" "$root/build-release" || status=1
done
exit $status
