// Raw-log work on real and synthetic data: reading (the Xsens log, and a synthetic million-sample
// six-channel log), static detection, the table-less solve, and the Allan deviation of a one-hour
// 100 Hz six-channel log. Run: build/bench/bench_isu --benchmark_filter=Lab --benchmark_repetitions=10
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <benchmark/benchmark.h>

#include "calibration/tableless_calibration.h"
#include "imu_log/allan.h"
#include "imu_log/imu_log.h"
#include "imu_log/static_intervals.h"
#include "models/random_stream.h"

namespace {

const std::string kDir = ISU_XSENS_DIR;
const char* kFormat = "time=s,gyro=rate:counts,accelerometer=acceleration:counts";

isu::ImuLog xsens() {
  return isu::read_imu_log_pair(kDir + "/xsens_gyro.txt", kDir + "/xsens_acc.txt", isu::parse_log_format(kFormat, "f"));
}

void BM_LabReadXsensLog(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(xsens());
}
BENCHMARK(BM_LabReadXsensLog)->Unit(benchmark::kMillisecond);

// A million samples of time and six channels, written once.
const std::string& million_sample_log() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() / "isu-bench-million.txt").string();
    std::FILE* f = std::fopen(p.c_str(), "w");
    isu::RandomStream r(1, 0);
    for (int i = 0; i < 1000000; ++i)
      std::fprintf(f, "%.5f %.6e %.6e %.6e %.6e %.6e %.6e\n", i * 0.001, r.normal() * 1e-3, r.normal() * 1e-3, r.normal() * 1e-3,
                   r.normal() * 1e-2, r.normal() * 1e-2, 9.8 + r.normal() * 1e-2);
    std::fclose(f);
    return p;
  }();
  return path;
}

void BM_LabReadMillionSampleLog(benchmark::State& state) {
  const std::string& p = million_sample_log();
  for (auto _ : state) benchmark::DoNotOptimize(isu::read_imu_log(p, isu::LogFormat{}));
}
BENCHMARK(BM_LabReadMillionSampleLog)->Unit(benchmark::kMillisecond);

void BM_LabStaticDetection(benchmark::State& state) {
  const isu::ImuLog log = xsens();
  for (auto _ : state) benchmark::DoNotOptimize(isu::detect_static_intervals(log, isu::StaticOptions{}, 4.0));
}
BENCHMARK(BM_LabStaticDetection)->Unit(benchmark::kMillisecond);

void BM_LabTablelessSolve(benchmark::State& state) {
  const isu::ImuLog log = xsens();
  isu::TablelessOptions o;
  o.gravity_m_s2 = 9.81744;
  for (auto _ : state) benchmark::DoNotOptimize(isu::calibrate_without_table(log, o));
}
BENCHMARK(BM_LabTablelessSolve)->Unit(benchmark::kMillisecond);

void BM_LabAllanOneHourSixChannels(benchmark::State& state) {
  isu::RandomStream r(2, 0);
  Eigen::MatrixXd y(360000, 6);
  for (Eigen::Index i = 0; i < y.rows(); ++i)
    for (int k = 0; k < 6; ++k) y(i, k) = r.normal();
  for (auto _ : state)
    for (int k = 0; k < 6; ++k) benchmark::DoNotOptimize(isu::overlapping_allan(y.col(k), 0.01));
}
BENCHMARK(BM_LabAllanOneHourSixChannels)->Unit(benchmark::kMillisecond);

}  // namespace
