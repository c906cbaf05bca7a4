// The whole default budget (Chart 6-10 spec, four cases, level and gyrocompass) in one
// process, with and without the JSON. Run: build/bench/bench_isu --benchmark_repetitions=10
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "budget/budget.h"
#include "budget/budget_json.h"

namespace {

isu::BudgetRequest default_request() {
  isu::BudgetRequest req;
  for (int c = 1; c <= 4; ++c) req.orientations.push_back(isu::nominal_case(c, req.earth.latitude_rad));
  req.methods = {isu::Method::kLevel, isu::Method::kGyrocompass};
  return req;
}

void BM_DefaultBudget(benchmark::State& state) {
  const isu::BudgetRequest req = default_request();
  for (auto _ : state) benchmark::DoNotOptimize(isu::run_budget(req));
}
BENCHMARK(BM_DefaultBudget)->Unit(benchmark::kMillisecond);

void BM_DefaultBudgetWithJson(benchmark::State& state) {
  const isu::BudgetRequest req = default_request();
  for (auto _ : state) {
    const auto results = isu::run_budget(req);
    benchmark::DoNotOptimize(isu::budget_json_text(req, results));  // what isu budget --out writes
  }
}
BENCHMARK(BM_DefaultBudgetWithJson)->Unit(benchmark::kMillisecond);

// N orientations (the four cases, then turns about a skew axis), level and gyrocompass, with the
// JSON text written: the cost of one more orientation is the slope between two N.
void BM_BudgetJsonOrientations(benchmark::State& state) {
  isu::BudgetRequest req = default_request();
  for (int i = 4; i < state.range(0); ++i) {
    isu::Orientation o = req.orientations[std::size_t(i % 4)];
    o.name = "turned" + std::to_string(i);
    o.T_earth_from_body = o.T_earth_from_body * Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    req.orientations.push_back(o);
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto results = isu::run_budget(req);
    const std::string text = isu::budget_json_text(req, results);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["json_bytes"] = double(bytes);
}
BENCHMARK(BM_BudgetJsonOrientations)->Arg(4)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_OneCaseSensitivities(benchmark::State& state) {
  const isu::BudgetRequest req = default_request();
  for (auto _ : state)
    benchmark::DoNotOptimize(isu::run_budget_case(req, req.orientations[3], isu::Method::kGyrocompass));
}
BENCHMARK(BM_OneCaseSensitivities)->Unit(benchmark::kMicrosecond);

}  // namespace


BENCHMARK_MAIN();
