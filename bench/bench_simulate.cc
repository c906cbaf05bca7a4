// The Monte Carlo simulation: trials per second for each table's configuration (every
// scenario and estimator of the preset per trial), on all cores, and one Table 5-1
// configuration (case II, K = 5, dt = 5 min, estimators A-E) for 10 000 trials.
#include <benchmark/benchmark.h>

#include "simulate/simulation.h"

namespace {

isu::SimConfig preset(const char* name) { return isu::load_sim_config(std::string(ISU_SOURCE_DIR) + "/cases/simulate/" + name + ".json"); }

void run_preset(benchmark::State& state, isu::SimConfig c) {
  c.trials = int(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(isu::run_simulation(c, 0, c.trials, 0));
  state.SetItemsProcessed(state.iterations() * c.trials);  // items/s = trials/s
}

void BM_SimulateTable(benchmark::State& state, const char* name) { run_preset(state, preset(name)); }
BENCHMARK_CAPTURE(BM_SimulateTable, table5_1, "table5-1")->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_SimulateTable, table5_2_nongaussian, "table5-2")->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_SimulateTable, table5_3, "table5-3")->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_SimulateTable, table5_4, "table5-4")->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SimulateOneTable51Configuration(benchmark::State& state) {
  isu::SimConfig c = preset("table5-1");
  c.runs[0].orientations = {isu::nominal_case(2, c.earth.latitude_rad)};
  c.runs[0].windows = {{5, 300.0}};
  run_preset(state, c);
}
BENCHMARK(BM_SimulateOneTable51Configuration)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same on 1 and on 2 threads: the time per trial, and how it scales (issue 17's goal >= 1.85x).
void BM_SimulateOneTable51ConfigurationThreads(benchmark::State& state) {
  isu::SimConfig c = preset("table5-1");
  c.runs[0].orientations = {isu::nominal_case(2, c.earth.latitude_rad)};
  c.runs[0].windows = {{5, 300.0}};
  c.trials = 10000;
  const int threads = int(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(isu::run_simulation(c, 0, c.trials, threads));
  state.SetItemsProcessed(state.iterations() * c.trials);
}
BENCHMARK(BM_SimulateOneTable51ConfigurationThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
