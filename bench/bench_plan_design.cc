// isu design-plan's engine: a plan for the full model (all 60 coefficients estimated) from about a
// hundred candidates (the 26 axes and diagonals at two headings, turns about each of them, and 20
// random directions: 98), every static at seven dwell times and every turn at eight.
#include <benchmark/benchmark.h>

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

}  // namespace
