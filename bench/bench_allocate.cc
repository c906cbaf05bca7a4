// isu allocate's speed goal (issue 36): the allocation for the four cases and both methods with all 60
// coefficients in at most 50 ms.
#include <benchmark/benchmark.h>

#include "allocate/allocation.h"

namespace {

void BM_AllocateFourCasesBothMethods(benchmark::State& state) {
  isu::AllocateOptions o;
  for (const char* t : {"all.gyrocompass.azimuth=1mrad", "all.gyrocompass.total=2mrad", "all.level.up=60arcsec", "all.level.total=1mrad"})
    for (auto& x : isu::parse_allocation_targets(t, o.budget.earth.latitude_rad, "target")) o.targets.push_back(x);
  if (state.range(0)) o.budget.dt_s = 600.0;
  for (auto _ : state) benchmark::DoNotOptimize(isu::allocate(o));
}
BENCHMARK(BM_AllocateFourCasesBothMethods)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
