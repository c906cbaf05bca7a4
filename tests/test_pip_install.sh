#!/usr/bin/env bash
# `pip install .` as a Python user runs it, offline: a virtual environment that sees Debian's NumPy
# and pandas (--system-site-packages), the package built by setup.py through this build tree's CMake
# (ISU_CMAKE_BUILD_DIR: nothing is compiled twice), then the installed package imported from
# elsewhere, finding its data and solver module inside itself.
#   test_pip_install.sh BUILD_DIR SOURCE_DIR PYTHON VENV_DIR
set -euo pipefail
build=$1 source=$2 python=$3 venv=$4
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$venv"
"$python" -m venv --system-site-packages "$venv" || fail "no venv for $python (Debian: python3-venv)"
ISU_CMAKE_BUILD_DIR="$build" "$venv/bin/pip" install --quiet --no-build-isolation --no-index "$source" > "$venv.log" 2>&1 \
  || { cat "$venv.log"; fail "pip install . did not install"; }
cd "$venv"
"$venv/bin/python" - <<EOS || fail "the installed package"
import os, isu
assert isu.__file__.startswith("$venv/"), isu.__file__
here = os.path.dirname(isu.__file__)
for f in ("lib/isu/isu_solver.so", "share/isu/cases/plans/standard-24-with-rotations.json"):
    assert os.path.exists(os.path.join(here, f)), f
c = isu.calibrate(plan=os.path.join(here, "share/isu/cases/plans/standard-24-with-rotations.json"))
assert c["degrees_of_freedom"] == 84 and c["chi2"] < 150, (c["chi2"], c["degrees_of_freedom"])
assert isu.simulate(trials=10)["schema"] == "isu.simulate/1"  # its preset from the package's own data
print("pip install: isu", isu.__version__, "from", here)
EOS
echo "pip install: 1 passed, 0 failed"
