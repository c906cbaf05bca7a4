// The writers beside the readers (parse once: a domain struct holds parsed data, and what isu
// writes it reads back as exactly that data): isu.plan/1 and isu.spectra/1, every number to the bit.
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibration/calibration_plan.h"
#include "caltime/caltime.h"
#include "caltime/noise_integral.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/orientation.h"
#include "models/units.h"

namespace isu {
namespace {

namespace fs = std::filesystem;

void expect_same_plan(const CalibrationPlan& a, const CalibrationPlan& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.comment, b.comment);
  EXPECT_EQ(a.earth.latitude_rad, b.earth.latitude_rad);
  EXPECT_EQ(a.earth.gravity_m_s2, b.earth.gravity_m_s2);
  EXPECT_EQ(a.earth.earth_rate_rad_s, b.earth.earth_rate_rad_s);
  EXPECT_EQ(a.clock_hz, b.clock_hz);
  EXPECT_EQ(a.estimate_gyro, b.estimate_gyro);
  EXPECT_EQ(a.estimate_accelerometer, b.estimate_accelerometer);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    const PlanPosition &p = a.positions[i], &q = b.positions[i];
    EXPECT_EQ(p.name, q.name);
    EXPECT_EQ(p.T_mount, q.T_mount) << p.name;
    if (p.rate_rad_s != 0.0) {  // a static position never turns about its rotary axis
      EXPECT_EQ(p.rotary_axis_body, q.rotary_axis_body) << p.name;
    }
    EXPECT_EQ(p.rate_rad_s, q.rate_rad_s) << p.name;
    EXPECT_EQ(p.data_time_s, q.data_time_s) << p.name;
    EXPECT_EQ(p.turns, q.turns) << p.name;
    EXPECT_EQ(p.table_deg, q.table_deg) << p.name;
    EXPECT_EQ(p.yaw_pitch_roll_deg, q.yaw_pitch_roll_deg) << p.name;
  }
}

TEST(PlanWriter, EveryShippedPlanReadsBackAsItselfAndAsItsFileGaveIt) {
  int plans = 0;
  for (const auto& e : fs::directory_iterator(std::string(ISU_SOURCE_DIR) + "/cases/plans")) {
    const CalibrationPlan plan = load_calibration_plan(e.path().string());
    const nlohmann::json written = calibration_plan_to_json(plan);
    const CalibrationPlan back = parse_calibration_plan(written, "written");
    expect_same_plan(plan, back);
    EXPECT_EQ(calibration_plan_to_json(back), written) << "writing is a fixed point";
    // Table angles stay table angles: the file a laboratory reads is the one it wrote.
    const nlohmann::json original = read_json_file(e.path().string(), "plan");
    for (std::size_t i = 0; i < original["positions"].size(); ++i)
      for (const char* form : {"table_deg", "T", "yaw_pitch_roll_deg"})
        EXPECT_EQ(original["positions"][i].contains(form), written["positions"][i].contains(form)) << e.path() << " " << i << " " << form;
    ++plans;
  }
  EXPECT_GE(plans, 4);
}

TEST(PlanWriter, APlanBuiltInCodeWithItsOwnRotaryAxisAndOddNumbersReadsBackExactly) {
  CalibrationPlan plan;
  plan.name = "built in code";
  plan.earth.latitude_rad = 0.6479102345678901;  // no whole number of degrees
  plan.earth.gravity_m_s2 = 9.80123456789;
  plan.earth.earth_rate_rad_s = 7.2921151467e-5;
  plan.clock_hz = 1e7 / 3.0;
  plan.estimate_gyro = {"bias", "misalignment"};
  PlanPosition still;
  still.name = "still";
  still.T_mount = matrix_from_yaw_pitch_roll(0.1, -0.2, 0.3);
  still.data_time_s = 1.0 / 7.0 * 600.0;
  PlanPosition turning = still;
  turning.name = "turning";
  turning.rate_rad_s = -0.2094395102393195 * 1.01;
  turning.turns = 3;
  turning.data_time_s = 3 * 2.0 * unit::kPi / std::abs(turning.rate_rad_s);
  turning.rotary_axis_body = Vec3(0.6, 0.0, 0.8);  // not the up the matrix implies
  plan.positions = {still, turning};
  const nlohmann::json written = calibration_plan_to_json(plan);
  EXPECT_TRUE(written["positions"][1].contains("rotary_axis_body"));
  EXPECT_FALSE(written["positions"][0].contains("rotary_axis_body"));
  expect_same_plan(plan, parse_calibration_plan(written, "written"));
}

TEST(PlanWriter, ARotaryAxisThatIsNotAUnitVectorIsRefused) {
  nlohmann::json j = calibration_plan_to_json(load_calibration_plan(std::string(ISU_SOURCE_DIR) + "/cases/plans/standard-24-with-rotations.json"));
  j["positions"][0]["rotary_axis_body"] = {1.0, 1.0, 0.0};
  try {
    parse_calibration_plan(j, "plan");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("positions[0].rotary_axis_body"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unit vector"), std::string::npos) << e.what();
  }
}

void expect_same_spectrum(const Spectrum& a, const Spectrum& b, const std::string& what) {
  ASSERT_EQ(a.segments.size(), b.segments.size()) << what;
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    EXPECT_EQ(a.segments[i].f_lo_hz, b.segments[i].f_lo_hz) << what << i;
    EXPECT_EQ(a.segments[i].f_hi_hz, b.segments[i].f_hi_hz) << what << i;
    EXPECT_EQ(a.segments[i].coeff, b.segments[i].coeff) << what << i;
    EXPECT_EQ(a.segments[i].exponent, b.segments[i].exponent) << what << i;
  }
  ASSERT_EQ(a.first_order.size(), b.first_order.size()) << what;
  for (std::size_t i = 0; i < a.first_order.size(); ++i) {
    EXPECT_EQ(a.first_order[i].level, b.first_order[i].level) << what << i;
    EXPECT_EQ(a.first_order[i].corner_hz, b.first_order[i].corner_hz) << what << i;
  }
  EXPECT_EQ(a.random_walk, b.random_walk) << what;
  // And what the numbers are for: the noise of a 10-minute average, to the bit.
  EXPECT_EQ(average_variance(a, 600.0), average_variance(b, 600.0)) << what;
}

void expect_same_spectra(const CaltimeSpectra& a, const CaltimeSpectra& b) {
  EXPECT_EQ(a.gyro_noise_given, b.gyro_noise_given);
  EXPECT_EQ(a.accelerometer_noise_given, b.accelerometer_noise_given);
  expect_same_spectrum(a.gyro_noise, b.gyro_noise, "gyro_noise");
  expect_same_spectrum(a.accelerometer_noise, b.accelerometer_noise, "accelerometer_noise");
  expect_same_spectrum(a.angular_displacement, b.angular_displacement, "angular_displacement");
  expect_same_spectrum(a.environment_acceleration, b.environment_acceleration, "environment_acceleration");
  EXPECT_EQ(a.sensor_dynamics, b.sensor_dynamics);
  EXPECT_EQ(a.gyro_bandwidth_hz, b.gyro_bandwidth_hz);
  EXPECT_EQ(a.accel_bandwidth_hz, b.accel_bandwidth_hz);
}

TEST(SpectraWriter, TheSourcesAndEveryShippedSpectraFileReadBackExactly) {
  std::vector<CaltimeSpectra> all = {source_spectra()};
  for (const auto& e : fs::directory_iterator(std::string(ISU_SOURCE_DIR) + "/cases/spectra")) all.push_back(load_spectra(e.path().string()));
  for (const auto& s : all) {
    const nlohmann::json j = spectra_to_json(s);
    expect_same_spectra(s, parse_spectra(j, "written"));
    EXPECT_EQ(spectra_to_json(parse_spectra(j, "written")), j);
  }
}

TEST(SpectraWriter, DatasheetTermsWithARateRandomWalkReadBackExactly) {
  const nlohmann::json file = {
      {"schema", "isu.spectra/1"},
      {"gyro_noise", {{"datasheet", {{"random_walk", "0.15 deg/sqrt(h)"}, {"bias_instability", "1 deg/h"}, {"rate_random_walk", "0.3 deg/h/sqrt(h)"}}}}},
      {"accelerometer_noise",
       {{"datasheet", {{"random_walk", "0.05 m/s/sqrt(h)"}, {"bias_instability", "30 ug"}, {"bias_instability_correlation_time", "300 s"},
                       {"acceleration_random_walk", "3 ug/sqrt(h)"}}}}}};
  const CaltimeSpectra s = parse_spectra(file, "datasheet");
  ASSERT_GT(s.gyro_noise.random_walk, 0.0);
  ASSERT_GT(s.accelerometer_noise.random_walk, 0.0);
  expect_same_spectra(s, parse_spectra(spectra_to_json(s), "written"));
}

TEST(SpectraWriter, ALaboratoryWrittenBackIsTheSameLaboratory) {
  const CaltimeSpectra lab = laboratory_spectra(read_json_file(std::string(ISU_SOURCE_DIR) + "/cases/spectra/table-a3-ocr-reading.json", "lab"), "lab");
  const nlohmann::json j = spectra_to_json(lab);
  EXPECT_FALSE(j.contains("gyro_noise")) << "a laboratory carries no instrument noise";
  expect_same_spectra(lab, laboratory_spectra(j, "written"));
}

TEST(RoundTripNumbers, AQuantityInAnyUnitReadsBackToTheBit) {
  for (const double v : {7.292115e-5, 0.2094395102393195, 9.80665, 1.0 / 3.0, 123456.789e-9})
    for (const std::string unit : {"rad/s", "deg/s", "deg/h"}) {
      const std::string t = exact_quantity_text(v, unit);
      EXPECT_EQ(parse_quantity(t, dim::kAngularRate, "t", ""), v) << t;
    }
  EXPECT_EQ(exact_quantity_text(600.0, "s"), "600 s");
  EXPECT_EQ(exact_quantity_text(12.0 * unit::kDeg, "deg/s"), "12 deg/s");
}

}  // namespace
}  // namespace isu
