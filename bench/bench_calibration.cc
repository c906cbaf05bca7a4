// The calibration solve: the 24-position plan with rotations, and the growth with the number of
// positions (the first N positions of the 96-position plan, unobservable terms held).
#include <benchmark/benchmark.h>

#include "calibration/calibration_simulation.h"
#include "calibration/calibration_solve.h"
#include "models/json_fields.h"

namespace {

isu::CalibrationReadings readings(const char* plan, int positions) {
  nlohmann::json j = isu::read_json_file(std::string(ISU_SOURCE_DIR) + "/cases/plans/" + plan, "plan");
  if (positions > 0) j["positions"].erase(j["positions"].begin() + positions, j["positions"].end());
  isu::SimulationOptions o;
  o.noise = isu::NoiseModel::kSource;
  return isu::simulate_readings(j, plan, isu::default_instrument_spec(), isu::example_truth(), o);
}

void BM_Solve24WithRotations(benchmark::State& state) {
  const auto r = readings("standard-24-with-rotations.json", 0);
  for (auto _ : state) benchmark::DoNotOptimize(isu::calibrate(r, isu::SolveOptions()));
}
BENCHMARK(BM_Solve24WithRotations)->Unit(benchmark::kMillisecond);

void BM_SolvePositions(benchmark::State& state) {
  const auto r = readings("large-96.json", int(state.range(0)));
  isu::SolveOptions o;
  o.hold_unobservable = true;
  for (auto _ : state) benchmark::DoNotOptimize(isu::calibrate(r, o));
}
BENCHMARK(BM_SolvePositions)->Arg(6)->Arg(12)->Arg(24)->Arg(48)->Arg(96)->Unit(benchmark::kMillisecond);

}  // namespace
