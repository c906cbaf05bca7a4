// A full set of Figures 2-1..2-6 curves (both sensors, both axes, three bubble models, both
// kernels) on a 200-point data-time grid from 2 to 50 minutes, with each curve's Allan deviation.
#include <benchmark/benchmark.h>

#include <cmath>

#include "caltime/caltime.h"

namespace {

void BM_CaltimeFigures200(benchmark::State& state) {
  const isu::CaltimeConditions c;
  const isu::CaltimeSpectra s = isu::source_spectra();
  std::vector<double> dt;
  for (int i = 0; i < 200; ++i) dt.push_back(120.0 * std::pow(25.0, i / 199.0));
  for (auto _ : state)
    for (auto sensor : {isu::Sensor::kGyro, isu::Sensor::kAccelerometer})
      for (auto axis : {isu::SensorAxis::kVertical, isu::SensorAxis::kHorizontal})
        for (auto bubble : {isu::BubbleModel::kNone, isu::BubbleModel::kModel1, isu::BubbleModel::kModel2}) {
          benchmark::DoNotOptimize(isu::allan_deviation_curve(c, s, sensor, axis, bubble, dt));
          for (auto kernel : {isu::KernelChoice::kExact, isu::KernelChoice::kReport})
            benchmark::DoNotOptimize(isu::caltime_curve(c, s, sensor, axis, bubble, kernel, dt));
        }
}
BENCHMARK(BM_CaltimeFigures200)->Unit(benchmark::kMillisecond);

}  // namespace
