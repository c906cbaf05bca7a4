#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (g++), in
# ./build-sanitize. Any sanitizer report fails the test that caused it.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-packages.sh
# -O1 with line tables: quicker to build than -O2 -g, fast enough to run, readable stacks.
# NDEBUG as in the shipped (Release) build: the sanitizers check the code users run.
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1 -DNDEBUG" -DISU_SANITIZE=ON -DISU_BUILD_BENCHMARKS=OFF
cmake --build build-sanitize -j "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-sanitize --output-on-failure -j "$(nproc)"
