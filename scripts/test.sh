#!/usr/bin/env bash
# Sets up and builds isu from scratch where needed, then runs every test (GoogleTest
# through CTest, including `isu verify` against the source's published numbers).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
./build/cli/isu verify --quiet
