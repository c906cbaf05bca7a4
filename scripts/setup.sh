#!/usr/bin/env bash
# Installs what isu needs on Debian 12 (only what is missing), then configures and builds
# it in ./build. Safe to run again: apt-get runs only when a package is missing, and a build
# that is up to date takes seconds. Says what it is doing, one line per stage, on standard
# error; the full output of each stage goes to ISU_SETUP_LOG (default build-setup.log).
set -euo pipefail
cd "$(dirname "$0")/.."
log="${ISU_SETUP_LOG:-build-setup.log}"
: > "$log"
say() { echo "setup: $*" >&2; }

# ISU_EXTRA_PACKAGES (more Debian packages) and ISU_CMAKE_ARGS: what scripts/test.sh adds.
missing=$(./scripts/install-packages.sh --list-missing)
if [ -n "$missing" ]; then
  say "installing Debian packages with apt-get (a few minutes on a fresh machine): $missing"
else
  say "the Debian packages are installed"
fi
./scripts/install-packages.sh >> "$log" 2>&1 || { tail -20 "$log" >&2; say "installing packages failed; the log is $log"; exit 1; }

read -r -a cmake_args <<< "${ISU_CMAKE_ARGS:-}"
say "configuring in build/ (log: $log)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}" >> "$log" 2>&1 \
  || { tail -20 "$log" >&2; say "configuring failed; the log is $log"; exit 1; }

first=""
[ -x build/cli/isu ] || first=" (the first build takes about 5 minutes on 2 cores; later ones only rebuild what changed)"
say "building$first"
# One line per tenth of the build, from CMake's own percentages, counting only the steps that
# compile or link: an up-to-date build says so in one line. Read line by line in bash, which
# passes each on at once (mawk, Debian's awk, reads a pipe in blocks and would hold the lines
# back until the build ends).
progress() {
  local line shown=0 worked=0 p re='^\[ *([0-9]+)%\] (Building|Linking) '
  while IFS= read -r line; do
    printf '%s\n' "$line" >> "$log"
    if [[ $line =~ $re ]]; then
      worked=1
      p=$(( BASH_REMATCH[1] / 10 ))
      if (( p > shown )); then shown=$p; echo "setup: building $(( p * 10 ))%" >&2; fi
    fi
  done
  (( worked )) || echo "setup: everything is already built" >&2
}
set +e
cmake --build build -j "$(nproc)" 2>&1 | progress
status=${PIPESTATUS[0]}
set -e
if [ "$status" -ne 0 ]; then
  grep -E "error|Error" "$log" | tail -20 >&2
  say "building failed; the log is $log"
  exit "$status"
fi
say "built"
