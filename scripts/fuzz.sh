#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (with ASan and UBSan) in ./build-fuzz and runs each
# for FUZZ_SECONDS seconds (default 60), as many at once as there are cores, from a seed corpus out
# of cases/ and fuzz/seeds/.
# A crash fails the run (once every target has ended) with the input in build-fuzz/crashes/READER/; keep it in
# fuzz/regressions/READER/ once fixed (tests/test_fuzz_regressions.cc replays them).
set -euo pipefail
cd "$(dirname "$0")/.."
ISU_EXTRA_PACKAGES="clang-14 libclang-rt-14-dev" ./scripts/install-packages.sh
seconds="${FUZZ_SECONDS:-60}"
# OSS-Fuzz's flags: -O1 with line tables (quicker to build than -O2 -g, and the stacks still read).
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only -DNDEBUG" -DCMAKE_CXX_COMPILER=clang++-14 \
  -DISU_FUZZ=ON -DISU_BUILD_TESTS=OFF -DISU_BUILD_BENCHMARKS=OFF
readers=(spec orientation plan readings spectra caltime_plan sim_config published set merge noise_yaml imu_log catalogue weights)
cmake --build build-fuzz -j "$(nproc)" --target "${readers[@]/#/fuzz_}"

seed_dirs() {  # the seeds of one reader
  case "$1" in
    spec) echo cases/instruments ;;
    orientation) echo cases/orientations ;;
    plan) echo cases/plans ;;
    spectra) echo cases/spectra ;;
    caltime_plan) echo cases/caltime ;;
    sim_config) echo cases/simulate ;;
    published) echo cases/published ;;
    noise_yaml) echo cases/noise ;;
    catalogue) echo cases/trade ;;
  esac
  echo "fuzz/seeds/$1"
}

# The targets run side by side, one per core (each fuzzer is single-threaded, so each still gets
# a core for its FUZZ_SECONDS), and are judged once all have ended.
jobs_max="$(nproc)"
for reader in "${readers[@]}"; do
  corpus="build-fuzz/corpus/$reader"
  crashes="build-fuzz/crashes/$reader"
  mkdir -p "$corpus" "$crashes"
  for d in $(seed_dirs "$reader"); do
    [ -d "$d" ] && find "$d" -maxdepth 1 -type f -exec cp {} "$corpus/" \;
  done
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do sleep 1; done
  echo "fuzz: $reader for ${seconds}s"
  (
    status=0
    "build-fuzz/fuzz/fuzz_$reader" "$corpus" -max_total_time="$seconds" -max_len=65536 -timeout=20 \
      -rss_limit_mb=4096 -print_final_stats=1 -artifact_prefix="$crashes/" > "build-fuzz/fuzz-$reader.log" 2>&1 || status=$?
    echo "$status" > "build-fuzz/fuzz-$reader.status"
  ) &
done
wait

summary=()
for reader in "${readers[@]}"; do
  log="build-fuzz/fuzz-$reader.log"
  if [ "$(cat "build-fuzz/fuzz-$reader.status")" != "0" ]; then
    tail -60 "$log"
    echo "fuzz: $reader FAILED; the input is in build-fuzz/crashes/$reader/"
    exit 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  summary+=("$reader: $runs executions, no crash")
done
printf 'fuzz: %s\n' "${summary[@]}"
