#!/usr/bin/env bash
# Installs every Debian 12 package snowride needs to build, test and draw.
# Idempotent: installs only what is missing. Run as root (or with sudo).
#   bash scripts/deps.sh          build + run dependencies
#   bash scripts/deps.sh --test   plus what the test suite uses
set -euo pipefail

build_pkgs=(build-essential cmake pkg-config
            libfftw3-dev libsndfile1-dev libgsl-dev libcjson-dev libexpat1-dev
            libplplot-dev plplot-driver-cairo libmatio-dev)
# Second readers of the run store (python3-soundfile, sox), the scipy
# reference for Welch (tests keep stored values when it is absent), headless
# Chromium for the report test, clang for the libFuzzer targets.
test_pkgs=(python3 python3-numpy python3-scipy python3-soundfile sox chromium clang
           slurmctld slurmd slurm-client munge)

want=("${build_pkgs[@]}")
if [ "${1:-}" = "--test" ]; then
  want+=("${test_pkgs[@]}")
fi

missing=()
for p in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#want[@]} packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
