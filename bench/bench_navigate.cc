// isu navigate's speed goal (issue 33): one hour at 1 s steps with every state (the spec's noise
// terms on all six instruments, the alignment's noise part, the damped vertical channel) in at most
// 20 ms in-process; output every second (3601 points) and every minute.
#include <benchmark/benchmark.h>

#include "models/units.h"
#include "navigate/navigation.h"
#include "navigate/strapdown_monte_carlo.h"

namespace {

isu::NavigateOptions every_state(double output_interval_s) {
  isu::NavigateOptions o;
  for (int k = 0; k < 6; ++k) {
    auto& n = o.budget.spec.noise[std::size_t(k)];
    n.random_walk = k < 3 ? 0.1 * isu::unit::kDeg / 60.0 : 0.05 / 60.0;
    n.bias_instability = k < 3 ? 1.0 * isu::unit::kDegPerHour : 50e-6 * isu::unit::kStandardGravity;
    n.bias_instability_correlation_time_s = 300.0;
    n.rate_random_walk = k < 3 ? 1e-3 * isu::unit::kDegPerHour : 1e-7;
  }
  o.budget.dt_s = 600.0;
  o.vertical = isu::VerticalChannel::kDamped;
  o.duration_s = 3600.0;
  o.output_interval_s = output_interval_s;
  o.step_s = 1.0;
  return o;
}

void BM_NavigateOneHourEveryState(benchmark::State& state) {
  const isu::NavigateOptions o = every_state(double(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(isu::run_navigation(o));
}
BENCHMARK(BM_NavigateOneHourEveryState)->Arg(1)->Arg(60)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

// The Monte Carlo goal: 500 runs of an hour at 100 Hz of the full mechanisation (aligned from
// its own still data) in at most 15 s on 2 cores.
void BM_StrapdownMonteCarlo500RunsOneHour(benchmark::State& state) {
  isu::NavigateOptions o;
  for (int k = 0; k < 6; ++k) o.budget.spec.noise[std::size_t(k)].random_walk = k < 3 ? 0.05 * isu::unit::kDeg / 60.0 : 0.02 / 60.0;
  o.budget.dt_s = 600.0;
  o.output_interval_s = 120.0;
  isu::StrapdownMonteCarloOptions mc;
  mc.runs = 500;
  for (auto _ : state) benchmark::DoNotOptimize(isu::run_strapdown_monte_carlo(o, mc));
}
BENCHMARK(BM_StrapdownMonteCarlo500RunsOneHour)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true);

}  // namespace
