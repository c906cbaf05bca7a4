// isu design-plan's engine: a plan for the full model (all 60 coefficients estimated) from about a
// hundred candidates (the 26 axes and diagonals at two headings, turns about each of them, and 20
// random directions: 98), every static at seven dwell times and every turn at eight.
#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include "calibration/calibration_data.h"
#include "calibration/plan_design.h"

namespace {

void BM_DesignPlanFullModelHundredCandidates(benchmark::State& state) {
  isu::DesignOptions o;
  for (auto& t : isu::parse_coefficient_targets("gyro.bias=0.005deg/h", "bench")) o.targets.push_back(t);
  for (auto& t : isu::parse_coefficient_targets("accelerometer.bias=20ug", "bench")) o.targets.push_back(t);
  for (auto& t : isu::parse_coefficient_targets("gyro.scale_factor=1ppm", "bench")) o.targets.push_back(t);
  o.candidates.random = 20;
  int candidates = 0;
  for (auto _ : state) {
    const isu::DesignResult r = isu::design_plan(o);
    candidates = r.candidates;
    benchmark::DoNotOptimize(r.total_time_s);
  }
  state.counters["candidates"] = candidates;
}
BENCHMARK(BM_DesignPlanFullModelHundredCandidates)->Unit(benchmark::kMillisecond);

// Issue 29's datasheet design: the tactical MEMS of cases/instruments with its own noise terms in the
// source's laboratory (isu design-plan --spec tactical-mems.json --target gyro.bias=0.3deg/h), the
// 78 default candidates (572 design points).
void BM_DesignPlanTacticalDatasheetNoise(benchmark::State& state) {
  isu::DesignOptions o;
  o.spec = isu::load_instrument_spec(std::string(ISU_SOURCE_DIR) + "/cases/instruments/tactical-mems.json", "bench");
  o.noise = isu::noise_spectra(isu::NoiseModel::kSpec, "source");
  for (auto& t : isu::parse_coefficient_targets("gyro.bias=0.3deg/h", "bench")) o.targets.push_back(t);
  int positions = 0;
  for (auto _ : state) {
    const isu::DesignResult r = isu::design_plan(o);
    positions = int(r.plan.positions.size());
    benchmark::DoNotOptimize(r.total_time_s);
  }
  state.counters["positions"] = positions;
}
BENCHMARK(BM_DesignPlanTacticalDatasheetNoise)->Unit(benchmark::kMillisecond);

}  // namespace
