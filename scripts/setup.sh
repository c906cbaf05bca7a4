#!/usr/bin/env bash
# Installs what isu needs on Debian 12 (only what is missing), then configures and builds
# it in ./build. Safe to run again: apt-get runs only when a package is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

# ISU_EXTRA_PACKAGES and ISU_CMAKE_ARGS: what scripts/test.sh adds (Chromium for the browser test).
packages=(g++ cmake make libeigen3-dev libceres-dev libboost-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev zlib1g-dev gnuplot-nox)
read -r -a extra <<< "${ISU_EXTRA_PACKAGES:-}"
packages+=("${extra[@]}")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

read -r -a cmake_args <<< "${ISU_CMAKE_ARGS:-}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}"
cmake --build build -j "$(nproc)"
