#!/usr/bin/env bash
# The installed package as another project uses it: `cmake --install` into a temporary prefix,
# examples/ configured and built as a separate CMake project against it (find_package(isu)),
# its output checked; then the installed isu and a copied build tree run without the source tree's
# data (they find share/isu beside themselves).
#   test_installed_package.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in bin/isu lib/libisu.so lib/isu/isu_solver.so lib/cmake/isu/isuConfig.cmake lib/cmake/isu/isuConfigVersion.cmake include/isu/isu.h \
         include/isu/budget.h include/isu/internal/budget/budget.h \
         share/isu/cases/published share/doc/isu/LICENSE share/doc/isu/CITATION.cff; do
  [ -e "$work/prefix/$f" ] || fail "not installed: $f"
done

# The API line: the public headers and what they include, nothing else (the solver module's loader,
# the command line's); every include inside resolves under PREFIX/include alone.
for f in include/isu/internal/calibration/solver_module_file.h include/isu/internal/simulate/worker_pool.h include/isu/cli; do
  [ ! -e "$work/prefix/$f" ] || fail "installed, although internal: $f"
done
[ -z "$(find "$work/prefix/include" -name '*.h' ! -path "$work/prefix/include/isu/*")" ] || fail "a header outside include/isu"
! grep -rhoE '#include "[a-z_]+/[a-z_0-9]+\.h"' "$work/prefix/include/isu" | grep -v '"isu/' || fail "an installed include that is not isu/..."
grep -q 'INTERFACE_INCLUDE_DIRECTORIES "${_IMPORT_PREFIX}/include"' "$work/prefix/lib/cmake/isu/isuTargets.cmake" \
  || fail "isu::isu's include path is not PREFIX/include alone"
cmake -S "$source/examples" -B "$work/examples" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/examples-configure.log" \
  || { cat "$work/examples-configure.log"; fail "examples do not configure against the installed package"; }
cmake --build "$work/examples" -j 2 > "$work/examples-build.log" || { cat "$work/examples-build.log"; fail "examples do not build"; }
out=$("$work/examples/what_if_budget")
echo "$out"
# The source's Chart 6-10 instrument (gyro bias 0.1 deg/h): case 1 gyrocompass east cone 3505.84" (README).
grep -Eq '^gyro bias 0\.1 deg/h .* east +3505\.84 ' <<< "$out" || fail "what_if_budget: the 0.1 deg/h line does not show 3505.84 arcsec east"
# The bias term alone is bias / (Omega cos 45 deg): 0.1 / (15 x 0.70711) rad = 9.4281e-3 rad = 1944.68 arcsec.
grep -Eq '^gyro bias 0\.1 deg/h .* bias alone +1944\.68 ' <<< "$out" || fail "what_if_budget: the closed form is not 1944.68 arcsec"
[ "$(wc -l <<< "$out")" -eq 3 ] || fail "what_if_budget: expected three lines"
# The calibration example reads the package's plan and solves with its solver module.
check_calibrate_plan() {
  grep -q '^plan standard-24-with-rotations: 144 readings$' <<< "$1" || fail "calibrate_plan: not the 24-position plan's 144 readings: $1"
  grep -Eq '^gyro1 bias: estimate .* one-sigma [0-9.]+e-0[0-9] deg/h \([+-][0-4]\.[0-9]{2} sigma\)$' <<< "$1" \
    || fail "calibrate_plan: the gyro-1 bias is not within 5 sigma: $1"
}
check_calibrate_plan "$("$work/examples/calibrate_plan")"
cmake --install "$work/examples" --prefix "$work/prefix" > "$work/examples-install.log"

# The installed program, run far from the source tree, finds its data beside itself.
cd "$work"
"$work/prefix/bin/isu" --version | grep -Eq '^isu [0-9]+\.[0-9]+\.[0-9]+$' || fail "isu --version"
"$work/prefix/bin/isu" verify | tee "$work/verify.txt" | tail -1
grep -q "from $work/prefix/share/isu/cases/published: .* 0 failed" "$work/verify.txt" || fail "installed isu verify did not use its own data"
ISU_DATA_DIR="$work/prefix/share/isu" "$work/prefix/bin/isu" simulate --quiet --trials 20 --out "$work/sim.json"
grep -q '"isu_version"' "$work/sim.json" || fail "simulate output has no isu_version"
# The installed program solves with the installed solver module (not the build tree's).
"$work/prefix/bin/isu" simulate-calibration --plan "$work/prefix/share/isu/cases/plans/small-bias-scale-misalignment.json" \
  --out "$work/readings.json" --quiet
LD_DEBUG=files "$work/prefix/bin/isu" calibrate --readings "$work/readings.json" --out "$work/calibration.json" --quiet 2> "$work/loaded.txt"
grep -q "file=$work/prefix/lib/isu/isu_solver.so" "$work/loaded.txt" || fail "the installed isu did not load the installed solver module"
ISU_SOLVER_MODULE="$work/nowhere.so" "$work/prefix/bin/isu" calibrate --readings "$work/readings.json" --out "$work/c2.json" \
  > "$work/no-module.txt" 2>&1 && fail "a missing solver module was not refused"
grep -q "ISU_SOLVER_MODULE: the solver module isu_solver.so (Ceres) was not found" "$work/no-module.txt" \
  || fail "a missing solver module: unclear message"
[ ! -e "$work/c2.json" ] || fail "a missing solver module left an output"
# A shared library that is not isu's solver module (the C math library the program uses) is refused.
libm=$(ldd "$work/prefix/bin/isu" | awk '$1 ~ /^libm\.so/ {print $3}')
[ -n "$libm" ] || fail "ldd did not list libm for the installed isu"
ISU_SOLVER_MODULE="$libm" "$work/prefix/bin/isu" calibrate --readings "$work/readings.json" --out "$work/c3.json" \
  > "$work/foreign-module.txt" 2>&1 && fail "a foreign solver module was accepted"
grep -q "not this build's solver module" "$work/foreign-module.txt" || fail "a foreign solver module: unclear message"

# A build tree copied elsewhere: its program and its share/isu.
mkdir -p "$work/copied/cli"
cp "$build/cli/isu" "$work/copied/cli/isu"
cp -r "$build/share" "$work/copied/share"
"$work/copied/cli/isu" verify > "$work/copied-verify.txt"
grep -q "from $work/copied/share/isu/cases/published" "$work/copied-verify.txt" || fail "a copied build tree did not use its own data"
"$work/copied/cli/isu" report --no-simulation --gnuplot none --quiet --dir "$work/copied-report"
[ -s "$work/copied-report/index.html" ] || fail "a copied build tree did not write its report"
ISU_DATA_DIR="$work/nowhere" "$work/copied/cli/isu" verify > "$work/bad-env.txt" 2>&1 && fail "ISU_DATA_DIR without cases/ was accepted"
grep -q 'ISU_DATA_DIR.*has no cases/ folder' "$work/bad-env.txt" || fail "ISU_DATA_DIR without cases/: unclear message"
# The package is relocatable: nothing of this build's or the source's paths is in what is installed,
# and the prefix moved elsewhere, with the build and source trees out of reach (a private mount
# namespace with an empty tmpfs over each, where the system allows one), still runs its installed
# examples, verify and calibrate from itself.
for f in $(find "$work/prefix/bin" "$work/prefix/lib" -type f); do
  ! grep -qF -e "$build" -e "$source/" "$f" || fail "$f holds a path of the build or source tree"
done
moved=$(mktemp -d /tmp/isu-moved-prefix.XXXXXX)
[ -n "${ISU_KEEP_MOVED:-}" ] || trap 'rm -rf "$moved"' EXIT
mv "$work/prefix" "$moved/prefix"
p="$moved/prefix"
cat > "$moved/run.sh" <<EOS
set -euo pipefail
cd "$moved"
if [ -e "$source/CMakeLists.txt" ] || [ -e "$build/CMakeCache.txt" ]; then echo "trees: in reach"; else echo "trees: out of reach"; fi
"$p/bin/what_if_budget" > what_if.txt
"$p/bin/calibrate_plan" > calibrate_plan.txt
LD_DEBUG=files "$p/bin/calibrate_plan" 2> calibrate_plan_loaded.txt > calibrate_plan_again.txt
"$p/bin/isu" verify > verify.txt
"$p/bin/isu" simulate-calibration --plan "$p/share/isu/cases/plans/small-bias-scale-misalignment.json" --out readings.json --quiet
"$p/bin/isu" calibrate --readings readings.json --out calibration.json --quiet
EOS
# The probe mounts a tmpfs in a namespace of its own: a container may allow the namespace but not the mount.
mkdir -p "$moved/probe"
if unshare --mount sh -c "mount -t tmpfs isu-probe '$moved/probe'" 2> /dev/null; then
  unshare --mount bash -c "mount -t tmpfs isu-hidden '$build' && mount -t tmpfs isu-hidden '$source' && bash '$moved/run.sh'" > "$moved/moved.txt" \
    || fail "the moved prefix: $(cat "$moved/moved.txt")"
  grep -q "trees: out of reach" "$moved/moved.txt" || fail "the build and source trees were not hidden"
else
  echo "the build and source trees stay in reach (no private mount namespace here); paths checked above" >&2
  bash "$moved/run.sh" > "$moved/moved.txt" || fail "the moved prefix: $(cat "$moved/moved.txt")"
fi
grep -Eq '^gyro bias 0\.1 deg/h .* east +3505\.84 ' "$moved/what_if.txt" || fail "moved: what_if_budget"
check_calibrate_plan "$(cat "$moved/calibrate_plan.txt")"
grep -q "file=$p/lib/isu/isu_solver.so" "$moved/calibrate_plan_loaded.txt" || fail "moved: calibrate_plan did not load the moved solver module"
grep -qF "$p/bin/../lib/libisu.so" "$moved/calibrate_plan_loaded.txt" || fail "moved: calibrate_plan did not load the moved libisu.so"
grep -q "from $p/share/isu/cases/published: .* 0 failed" "$moved/verify.txt" || fail "moved: isu verify did not use the moved data"
grep -q '"estimate"' "$moved/calibration.json" || fail "moved: isu calibrate wrote no estimate"
echo "installed package: 1 passed, 0 failed"
