// The calibration solve: the 24-position plan with rotations, and the growth with the number of
// positions (the first N positions of the 96-position plan, unobservable terms held).
#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include "calibration/calibration_simulation.h"
#include "calibration/calibration_solve.h"
#include "models/json_fields.h"

namespace {

isu::CalibrationReadings readings(const char* plan, int positions) {
  nlohmann::json j = isu::read_json_file(std::string(ISU_SOURCE_DIR) + "/cases/plans/" + plan, "plan");
  if (positions > 0) j["positions"].erase(j["positions"].begin() + positions, j["positions"].end());
  isu::SimulationOptions o;
  o.noise = isu::NoiseModel::kSource;
  return isu::simulate_readings(isu::parse_calibration_plan(j, plan), isu::default_instrument_spec(), isu::example_truth(), o);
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

// The 96-position plan repeated N times (its positions renamed): 384 positions for N = 4 (issue 17's
// row, <= 60 ms, linear in the positions).
void BM_SolveRepeatedLargePlan(benchmark::State& state) {
  nlohmann::json j = isu::read_json_file(std::string(ISU_SOURCE_DIR) + "/cases/plans/large-96.json", "plan");
  const nlohmann::json once = j["positions"];
  j["positions"] = nlohmann::json::array();
  for (int n = 0; n < int(state.range(0)); ++n)
    for (nlohmann::json p : once) {
      if (p.contains("name")) p["name"] = p["name"].get<std::string>() + " #" + std::to_string(n + 1);
      j["positions"].push_back(p);
    }
  isu::SimulationOptions o;
  o.noise = isu::NoiseModel::kSource;
  const auto r = isu::simulate_readings(isu::parse_calibration_plan(j, "large-96 repeated"), isu::default_instrument_spec(), isu::example_truth(), o);
  for (auto _ : state) benchmark::DoNotOptimize(isu::calibrate(r, isu::SolveOptions()));
  state.counters["positions"] = double(j["positions"].size());
}
BENCHMARK(BM_SolveRepeatedLargePlan)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace
