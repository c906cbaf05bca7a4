// The whole default budget (Chart 6-10 spec, four cases, level and gyrocompass) in one
// process, with and without the JSON. Run: build/bench/bench_isu --benchmark_repetitions=10
#include <benchmark/benchmark.h>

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

void BM_OneCaseSensitivities(benchmark::State& state) {
  const isu::BudgetRequest req = default_request();
  for (auto _ : state)
    benchmark::DoNotOptimize(isu::run_budget_case(req, req.orientations[3], isu::Method::kGyrocompass));
}
BENCHMARK(BM_OneCaseSensitivities)->Unit(benchmark::kMicrosecond);

}  // namespace


BENCHMARK_MAIN();
