#!/usr/bin/env bash
# The main job, from any working directory, on a fresh Debian 12 machine as
# root: installs what is needed, builds, and runs the whole pipeline on the
# embedded default test day. Output in out/ (or $1); prints the report path
# and the Table 4.3-style summary, and (--progress, on stderr, also when
# not on a terminal) one line per unit and the wall time per stage.
# Idempotent: a second run reuses what is up to date.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out}"
bash "$root/scripts/deps.sh"
bash "$root/scripts/build.sh" "$root/build"
exec "$root/build/bin/snowride" pipeline --default "$out" --progress
