// isu allocate's speed goal (issue 36): the allocation for the four cases and both methods with all 60
// coefficients in at most 50 ms; a trade over 3 gyros x 3 accelerometers x 2 laboratories with plan
// design (cases/trade/three-by-three-by-two.json) in at most 10 s.
#include <string>

#include <benchmark/benchmark.h>

#include "allocate/allocation.h"
#include "allocate/trade.h"

namespace {

void BM_AllocateFourCasesBothMethods(benchmark::State& state) {
  isu::AllocateOptions o;
  for (const char* t : {"all.gyrocompass.azimuth=1mrad", "all.gyrocompass.total=2mrad", "all.level.up=60arcsec", "all.level.total=1mrad"})
    for (auto& x : isu::parse_allocation_targets(t, o.budget.earth.latitude_rad, "target")) o.targets.push_back(x);
  if (state.range(0)) o.budget.dt_s = 600.0;
  for (auto _ : state) benchmark::DoNotOptimize(isu::allocate(o));
}
BENCHMARK(BM_AllocateFourCasesBothMethods)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_TradeThreeByThreeByTwo(benchmark::State& state) {
  isu::TradeOptions o;
  for (const char* t : {"all.gyrocompass.azimuth=3mrad", "all.level.up=60arcsec"})
    for (auto& x : isu::parse_allocation_targets(t, o.budget.earth.latitude_rad, "target")) o.targets.push_back(x);
  o.catalogue = isu::load_catalogue(std::string(ISU_SOURCE_DIR) + "/cases/trade/three-by-three-by-two.json");
  for (auto _ : state) benchmark::DoNotOptimize(isu::run_trade(o));
}
BENCHMARK(BM_TradeThreeByThreeByTwo)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true);

}  // namespace
