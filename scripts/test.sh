#!/usr/bin/env bash
# Sets up and builds isu from scratch where needed, then runs every test (GoogleTest
# through CTest, including `isu verify` against the source's published numbers and the
# report rendered in headless Chromium).
set -euo pipefail
cd "$(dirname "$0")/.."
# The suite includes rendering the report page and its PDF in headless Chromium (Debian's
# chromium; poppler-utils turns the PDF's first page into an image) and the Python module's
# tests (pybind11, Debian's Python 3, NumPy, pandas for isu.Result.to_frame, and venv, setuptools
# and wheel for the test of pip install .), and Doxygen for the API reference of the public headers.
ISU_EXTRA_PACKAGES="chromium poppler-utils pybind11-dev python3-dev python3-numpy python3-pandas python3-venv python3-setuptools python3-wheel doxygen" \
  ISU_CMAKE_ARGS="-DISU_BROWSER_TESTS=ON -DISU_PYTHON=ON" ./scripts/setup.sh
echo "running: every test (ctest; about a minute)" >&2
ctest --test-dir build --output-on-failure -j "$(nproc)"
echo "running: isu verify (every published number)" >&2
# The table goes to a file and its last line, the counts, to the log; a failed record is printed on failure.
if ! ./build/cli/isu verify > build/verify.txt; then grep FAIL build/verify.txt; tail -n 1 build/verify.txt; exit 1; fi
tail -n 1 build/verify.txt
