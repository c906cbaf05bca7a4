// Every options struct of the engine validates itself (IsValid(&why), naming the field), and the
// engine calls it first: an invalid request is an InputError before any computation.
#include <gtest/gtest.h>

#include "budget/budget.h"
#include "caltime/caltime.h"
#include "calibration/calibration_solve.h"
#include "models/input_error.h"
#include "models/units.h"
#include "simulate/sim_config.h"
#include "simulate/simulation.h"

namespace isu {
namespace {

BudgetRequest one_case() {
  BudgetRequest r;
  r.orientations = {nominal_case(1, r.earth.latitude_rad)};
  r.methods = {Method::kLevel};
  return r;
}

void expect_invalid(const BudgetRequest& r, const std::string& field) {
  std::string why;
  EXPECT_FALSE(r.IsValid(&why)) << field;
  EXPECT_NE(why.find(field), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  try {
    run_budget(r);
    ADD_FAILURE() << "run_budget accepted an invalid request: " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(OptionsValidation, BudgetRequestNamesTheField) {
  std::string why;
  EXPECT_TRUE(one_case().IsValid(&why)) << why;
  BudgetRequest r = one_case();
  r.dt_s = -1.0;
  expect_invalid(r, "BudgetRequest.dt_s");
  r = one_case();
  r.orientations[0].T_earth_from_body(0, 0) = 1.5;  // not orthonormal
  expect_invalid(r, "BudgetRequest.orientations[0]");
  r = one_case();
  r.orientations[0].T_earth_from_body.row(0) *= -1.0;  // orthonormal, left-handed
  expect_invalid(r, "BudgetRequest.orientations[0]");
  r = one_case();
  r.spec.one_sigma[3] = -1e-6;
  expect_invalid(r, "BudgetRequest.spec." + coefficient_name(3));
  r = one_case();
  r.earth.latitude_rad = 95.0 * unit::kDeg;
  expect_invalid(r, "BudgetRequest.earth.latitude_rad");
  r = one_case();
  r.earth.gravity_m_s2 = 0.0;
  expect_invalid(r, "BudgetRequest.earth.gravity_m_s2");
}

TEST(OptionsValidation, CaltimeConditionsNameTheField) {
  std::string why;
  EXPECT_TRUE(CaltimeConditions().IsValid(&why)) << why;
  const std::vector<std::pair<std::string, void (*)(CaltimeConditions&)>> cases = {
      {"CaltimeConditions.table_rate_rad_s", [](CaltimeConditions& c) { c.table_rate_rad_s = -1.0; }},
      {"CaltimeConditions.gyro_readout_pulses", [](CaltimeConditions& c) { c.gyro_readout_pulses = 0.0; }},
      {"CaltimeConditions.accel_readout_pulses", [](CaltimeConditions& c) { c.accel_readout_pulses = std::nan(""); }},
      {"CaltimeConditions.report_level", [](CaltimeConditions& c) { c.report_level = -0.7; }},
      {"CaltimeConditions.earth.earth_rate_rad_s", [](CaltimeConditions& c) { c.earth.earth_rate_rad_s = 1.0; }},
  };
  for (const auto& [field, spoil] : cases) {
    CaltimeConditions c;
    spoil(c);
    EXPECT_FALSE(c.IsValid(&why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << why;
    EXPECT_THROW(caltime_curve(c, source_spectra(), Sensor::kGyro, SensorAxis::kVertical, BubbleModel::kNone, KernelChoice::kExact, {600.0}),
                 InputError)
        << field;
  }
}

TEST(OptionsValidation, SimConfigNamesTheField) {
  std::string why;
  const SimConfig good = load_sim_config(preset_path("table5-1"));
  EXPECT_TRUE(good.IsValid(&why)) << why;
  const std::vector<std::pair<std::string, void (*)(SimConfig&)>> cases = {
      {"SimConfig.trials", [](SimConfig& c) { c.trials = 0; }},
      {"SimConfig.runs", [](SimConfig& c) { c.runs.clear(); }},
      {"SimConfig.runs[0].windows[0].dt_s", [](SimConfig& c) { c.runs[0].windows[0].dt_s = -30.0; }},
      {"SimConfig.runs[0].windows[0].K", [](SimConfig& c) { c.runs[0].windows[0].K = 0; }},
      {"SimConfig.runs[0].estimators", [](SimConfig& c) { c.runs[0].estimators.clear(); }},
      {"SimConfig.runs[0].word_bits[0]", [](SimConfig& c) { c.runs[0].word_bits = {1}; }},
      {"SimConfig.runs[0].orientations[0]", [](SimConfig& c) { c.runs[0].orientations[0].T_earth_from_body *= 2.0; }},
      {"SimConfig.earth.latitude_rad", [](SimConfig& c) { c.earth.latitude_rad = 2.0; }},
  };
  for (const auto& [field, spoil] : cases) {
    SimConfig c = good;
    spoil(c);
    EXPECT_FALSE(c.IsValid(&why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << why;
    EXPECT_THROW(run_simulation(c, 0, std::max(1, std::min(c.trials, 2)), 1), InputError) << field;
  }
}

TEST(OptionsValidation, SolveOptionsNameTheField) {
  std::string why;
  SolveOptions o;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.parameter_tolerance = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("SolveOptions.parameter_tolerance"), std::string::npos) << why;
}

}  // namespace
}  // namespace isu
