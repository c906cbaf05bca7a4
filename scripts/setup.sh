#!/usr/bin/env bash
# Installs what isu needs on Debian 12 (only what is missing), then configures and builds
# it in ./build. Safe to run again: apt-get runs only when a package is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

# ISU_EXTRA_PACKAGES (more Debian packages) and ISU_CMAKE_ARGS: what scripts/test.sh adds.
./scripts/install-packages.sh

read -r -a cmake_args <<< "${ISU_CMAKE_ARGS:-}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}"
cmake --build build -j "$(nproc)"
