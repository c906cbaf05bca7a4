// The instrument's own noise through plan design, simulated readings and the solve (issue 29):
// the closed form of white noise (a gyro bias one-sigma of N/√(total dwell) to first order), the
// relaxation's bound below every rounded plan, the laboratory's limits (positions, table time),
// and the per-coefficient NEES of one fixed instrument under the spec's noise.
#include <algorithm>
#include <cmath>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibration/calibration_simulation.h"
#include "calibration/calibration_solve.h"
#include "calibration/plan_design.h"
#include "calibration/plan_information.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/units.h"
#include "tests/cli_run.h"

namespace {

using namespace isu;
using isu_test::read;
using isu_test::run;
using isu_test::temp;

// A white-noise instrument: the source's instrument with only angle and velocity random walk
// (N = 0.15 deg/√h, 0.05 m/s/√h), no pulse output (no count quantization), on a still pier.
constexpr double kArw_rad_sqrt_s = 0.15 * unit::kDeg / 60.0;  // 0.15 deg/√h
constexpr double kVrw_m_s_sqrt_s = 0.05 / 60.0;                // 0.05 m/s/√h

InstrumentSpec white_noise_spec() {
  InstrumentSpec s = default_instrument_spec();
  s.name = "white noise only";
  s.gyro_pulse_output = s.accel_pulse_output = false;
  for (int k = 0; k < 3; ++k) {
    s.noise[std::size_t(k)].random_walk = kArw_rad_sqrt_s;
    s.noise[std::size_t(k + 3)].random_walk = kVrw_m_s_sqrt_s;
  }
  return s;
}

std::optional<CaltimeSpectra> still_pier() { return noise_spectra(NoiseModel::kSpec, "none"); }

DesignOptions white_noise_design(double gyro_bias_deg_h) {
  DesignOptions o;
  o.spec = white_noise_spec();
  o.noise = still_pier();
  for (auto& t : parse_coefficient_targets("gyro.bias=" + std::to_string(gyro_bias_deg_h) + "deg/h", "--target")) o.targets.push_back(t);
  return o;
}

double total_data_time_s(const CalibrationPlan& plan) {
  double t = 0.0;
  for (const auto& p : plan.positions) t += p.data_time_s;
  return t;
}

TEST(PlanDesignNoise, OnePositionsBiasInformationIsItsDwellOverTheWhiteNoiseSquared) {
  // One reading's whitened bias column is dt / (N √dt) = √dt / N: the caltime integral of white
  // noise over the data time is the closed form N/√dt.
  CalibrationPlan plan = load_calibration_plan(std::string(ISU_SOURCE_DIR) + "/cases/plans/standard-24-with-rotations.json");
  const InstrumentSpec spec = white_noise_spec();
  const auto lab = still_pier();
  for (const auto& p : plan.positions) {
    const ReadingJacobian J = position_jacobian(plan, p, spec, &*lab, true);
    for (int k = 0; k < 3; ++k) {
      const double bias_column = J(k, gyro_index(k, kGyroBias));  // per deg/h
      const double expected = std::sqrt(p.data_time_s) * unit::kDegPerHour / kArw_rad_sqrt_s;
      EXPECT_NEAR(std::abs(bias_column), expected, 1e-3 * expected) << p.name << " gyro " << k + 1;
    }
  }
}

TEST(PlanDesignNoise, ABiasAloneIsKnownToTheWhiteNoiseOverTheRootOfItsTotalDwell) {
  // The closed form: a plan that estimates only the biases knows each to N/√(Σ dt).
  nlohmann::json plan_json = read_json_file(std::string(ISU_SOURCE_DIR) + "/cases/plans/small-bias-scale-misalignment.json", "plan");
  plan_json["estimate"] = {{"gyro", {"bias"}}, {"accelerometer", {"bias"}}};
  const CalibrationPlan plan = parse_calibration_plan(plan_json, "bias only");
  const auto lab = still_pier();
  const Eigen::MatrixXd C = predicted_covariance(plan, white_noise_spec(), &*lab, true);
  const double dwell = total_data_time_s(plan);
  for (int k = 0; k < 3; ++k) {
    const double gyro = kArw_rad_sqrt_s / std::sqrt(dwell) / unit::kDegPerHour;        // deg/h
    const double accel = kVrw_m_s_sqrt_s / std::sqrt(dwell) / unit::kStandardGravity;  // g
    EXPECT_NEAR(std::sqrt(C(gyro_index(k, kGyroBias), gyro_index(k, kGyroBias))), gyro, 1e-3 * gyro) << k;
    EXPECT_NEAR(std::sqrt(C(accel_index(k, kAccelBias), accel_index(k, kAccelBias))), accel, 1e-3 * accel) << k;
  }
}

TEST(PlanDesignNoise, AWhiteNoiseInstrumentsDesignedBiasOneSigmaIsNOverRootItsDwell) {
  for (const double target : {0.12, 0.08}) {
    const DesignResult r = design_plan(white_noise_design(target));
    const double dwell = total_data_time_s(r.plan);
    const double closed_form = kArw_rad_sqrt_s / std::sqrt(dwell) / unit::kDegPerHour;  // deg/h
    for (int k = 0; k < 3; ++k) {
      const double predicted = r.predicted_sigma[gyro_index(k, kGyroBias)];
      // The bias alone would be known to N/√(dwell); estimated with the other 13 terms of its gyro
      // not better. Not much worse either: only the g² compliances share its column in a static
      // position (g_I² + g_S² + g_O² = g²), and a plan that separates them costs about 1.4x
      // (docs/plan-design.md, "The instrument's noise").
      EXPECT_GE(predicted, closed_form * (1 - 1e-6)) << "target " << target << " gyro " << k + 1;
      EXPECT_LE(predicted, 1.6 * closed_form) << "target " << target << " gyro " << k + 1;
      EXPECT_LE(predicted, target * (1 + 1e-9));
    }
    // The time the target needs from the closed form alone: a plan cannot have less data time.
    const double needed_s = std::pow(kArw_rad_sqrt_s / (target * unit::kDegPerHour), 2);
    EXPECT_GE(r.lower_bound_s, needed_s * (1 - 1e-6)) << "target " << target;
    EXPECT_GE(dwell, needed_s * (1 - 1e-6)) << "target " << target;
    EXPECT_GE(r.total_time_s, r.lower_bound_s * (1 - 1e-9));
  }
}

TEST(PlanDesignNoise, TheBoundIsNeverAboveTheRoundedPlanNorItsRelaxation) {
  std::vector<DesignOptions> designs;
  designs.push_back(white_noise_design(0.1));
  {
    DesignOptions o = white_noise_design(0.1);
    o.noise = noise_spectra(NoiseModel::kSpec, "source");  // the laboratory's tilt and vibration added
    designs.push_back(o);
  }
  {
    DesignOptions o;  // the source's instrument, quantization only
    for (auto& t : parse_coefficient_targets("gyro.bias=0.01deg/h", "--target")) o.targets.push_back(t);
    for (auto& t : parse_coefficient_targets("accelerometer.scale_factor=20ppm", "--target")) o.targets.push_back(t);
    designs.push_back(o);
  }
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const DesignResult r = design_plan(designs[i]);
    EXPECT_GT(r.lower_bound_s, 0.0) << i;
    EXPECT_LE(r.lower_bound_s, r.relaxed_time_s * (1 + 1e-9)) << i;
    EXPECT_LE(r.lower_bound_s, r.total_time_s * (1 + 1e-9)) << i;
    for (const auto& t : r.targets) EXPECT_LE(t.predicted, t.target * (1 + 1e-9)) << i << " " << t.name;
  }
}

TEST(PlanDesignNoise, APlanKeepsTheLaboratorysLimits) {
  DesignOptions o = white_noise_design(0.12);
  o.max_positions = 1000;
  const DesignResult unlimited = design_plan(o);
  o.max_positions = 18;
  ASSERT_GT(unlimited.plan.positions.size(), 18u) << "the limit would not bind";
  const DesignResult r = design_plan(o);
  EXPECT_LE(r.plan.positions.size(), 18u);
  // The least a plan can have is one position per gyro term: the engine says so naming its field.
  o.max_positions = kMinDesignPositions - 1;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("DesignOptions.max_positions: 13; allowed: 14"), std::string::npos) << why;
  o.max_positions = kMinDesignPositions;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  EXPECT_LE(r.total_time_s, o.max_total_time_s * (1 + 1e-9));
  for (const auto& t : r.targets) EXPECT_LE(t.predicted, t.target * (1 + 1e-9)) << t.name;
}

TEST(PlanDesignNoise, ATargetTheWhiteNoiseCannotReachInADayIsUnreachableWithTheTimeItNeeds) {
  // 0.0096 deg/h from 0.15 deg/√h needs (0.15/0.0096)² h = 244 h of data alone.
  DesignOptions o = white_noise_design(0.0096);
  try {
    design_plan(o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unreachable within 8 h"), std::string::npos) << m;
    EXPECT_NE(m.find("48 positions"), std::string::npos) << m;
    EXPECT_NE(m.find("gyro"), std::string::npos) << m;
    EXPECT_NE(m.find("needs at least"), std::string::npos) << m;
    // The time it needs is at least the closed form's 244 h of data: the bound is quoted, in hours
    // (about twice that: the bias shares its column with the g² compliances, see above).
    const auto at = m.find("needs at least ");
    const double hours = std::stod(m.substr(at + 15));
    EXPECT_GE(hours, 244.0 * 0.99) << m;
    EXPECT_LE(hours, 244.0 * 2.6) << m;
  }
}

TEST(PlanDesignNoise, TargetsHaveALimitCheckedFirstAndARepeatedOneIsOne) {
  DesignOptions o = white_noise_design(0.12);
  const DesignResult once = design_plan(o);
  const std::vector<DesignTarget> three = o.targets;
  for (int k = 0; k < 2; ++k) o.targets.insert(o.targets.end(), three.begin(), three.end());
  const DesignResult thrice = design_plan(o);
  EXPECT_EQ(thrice.total_time_s, once.total_time_s);
  while (o.targets.size() <= kMaxDesignTargets) o.targets.push_back(three.front());
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("DesignOptions.targets: 1001 targets; allowed: at most 1000"), std::string::npos) << why;
}

#if !defined(__SANITIZE_ADDRESS__)
TEST(PlanDesignNoise, OneFixedInstrumentsBiasErrorsScatterAsTheSolveSays) {
  // One truth instrument, many calibrations: under the spec's white noise each solve's one-sigma
  // is the scatter of its estimates (per coefficient, not only on average over instruments).
  const DesignResult r = design_plan(white_noise_design(0.1));
  SimulationOptions so;
  so.noise = NoiseModel::kSpec;
  so.spectra = still_pier();
  so.laboratory = "none";
  so.quantization = false;
  InstrumentSpec truth_spec = white_noise_spec();
  truth_spec.nominal = display_to_si(example_truth());
  const int seeds = 60;
  std::vector<double> z2(6, 0.0);
  for (int s = 1; s <= seeds; ++s) {
    so.seed = std::uint64_t(s);
    const CalibrationReadings rd = simulate_readings(r.plan, truth_spec, example_truth(), so);
    SolveOptions o;
    o.quantization = false;
    const CalibrationResult cal = calibrate(rd, o);
    for (int k = 0; k < 3; ++k) {
      const int ig = gyro_index(k, kGyroBias), ia = accel_index(k, kAccelBias);
      z2[std::size_t(k)] += std::pow((cal.estimate[ig] - (*rd.truth)[ig]) / cal.one_sigma[ig], 2);
      z2[std::size_t(k + 3)] += std::pow((cal.estimate[ia] - (*rd.truth)[ia]) / cal.one_sigma[ia], 2);
    }
  }
  // Each coefficient's mean z² is χ²(60)/60: its 99.9 % range is [0.55, 1.60].
  for (int c = 0; c < 6; ++c) {
    EXPECT_GT(z2[std::size_t(c)] / seeds, 0.55) << c;
    EXPECT_LT(z2[std::size_t(c)] / seeds, 1.60) << c;
  }
}
#endif

// The command line: the spec's noise is the default, said in the output and the JSON; none is
// said too; --laboratory goes with spec noise; the limits are options; the bound is not printed as
// the relaxation's best.
TEST(CliPlanDesignNoise, TheSpecsNoiseIsTheDefaultAndTheOutputSaysWhichNoise) {
  const std::string spec = std::string(ISU_SOURCE_DIR) + "/cases/instruments/tactical-mems.json";
  const std::string report = temp("noise-design-" + std::to_string(::getpid()) + ".json");
  const auto r = run("design-plan --spec " + spec + " --target gyro.bias=0.3deg/h --compare none --report " + report);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("noise: the spec's own noise terms (gyros and accelerometers), in the source's laboratory"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the relaxation's Lagrangian bound"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("the relaxation's best"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read(report));
  EXPECT_EQ(j["noise"]["model"], "spec");
  EXPECT_EQ(j["noise"]["laboratory"], "source");
  EXPECT_EQ(j["max_positions"], 48);
  EXPECT_EQ(j["max_time_s"], 8 * 3600.0);
  EXPECT_LE(j["positions"].get<int>(), 48);
  EXPECT_LE(j["lower_bound_s"].get<double>(), j["total_time_s"].get<double>());

  const auto none = run("design-plan --spec " + spec + " --target gyro.bias=0.3deg/h --compare none --noise none");
  EXPECT_EQ(none.status, 2) << none.out;  // no pulse output and no noise: readings without error
  EXPECT_NE(none.out.find("--noise: none for the gyros, whose spec has no pulse output"), std::string::npos) << none.out;

  const auto still = run("design-plan --spec " + spec + " --target gyro.bias=0.3deg/h --compare none --laboratory none");
  ASSERT_EQ(still.status, 0) << still.out;
  EXPECT_NE(still.out.find("in a still laboratory"), std::string::npos) << still.out;

  const auto source = run("design-plan --target gyro.bias=0.01deg/h --compare none");
  ASSERT_EQ(source.status, 0) << source.out;
  EXPECT_NE(source.out.find("noise: none: quantization only (the spec has no noise terms)"), std::string::npos) << source.out;
}

TEST(CliPlanDesignNoise, SimulatedReadingsAndTheSolveCarryTheSpecsNoise) {
  const std::string spec = std::string(ISU_SOURCE_DIR) + "/cases/instruments/tactical-mems.json";
  const std::string plan = std::string(ISU_SOURCE_DIR) + "/cases/plans/standard-24-with-rotations.json";
  const std::string readings = temp("noise-readings-" + std::to_string(::getpid()) + ".json");
  const std::string cal = temp("noise-cal-" + std::to_string(::getpid()) + ".json");
  const auto s = run("simulate-calibration --plan " + plan + " --spec " + spec + " --out " + readings);
  ASSERT_EQ(s.status, 0) << s.out;
  EXPECT_NE(s.out.find("noise: the spec's own noise terms"), std::string::npos) << s.out;
  const auto rj = nlohmann::json::parse(read(readings));
  EXPECT_EQ(rj["noise"], "spec");
  EXPECT_EQ(rj["laboratory"], "source");
  const auto c = run("calibrate --readings " + readings + " --out " + cal);
  ASSERT_EQ(c.status, 0) << c.out;
  EXPECT_NE(c.out.find("noise: the spec's own noise terms, in the source's laboratory"), std::string::npos) << c.out;
  const auto cj = nlohmann::json::parse(read(cal));
  EXPECT_EQ(cj["noise"]["model"], "spec");
  EXPECT_NE(cj["noise"]["quantization"].get<std::string>().find("not quantized"), std::string::npos);  // no pulse output
  // Weighed with another model on request, said so.
  const auto w = run("calibrate --readings " + readings + " --noise spec --laboratory none --out " + cal);
  ASSERT_EQ(w.status, 0) << w.out;
  EXPECT_NE(w.out.find("in a still laboratory"), std::string::npos) << w.out;
  for (const auto& [args, field] : std::vector<std::pair<std::string, std::string>>{
           {"simulate-calibration --plan " + plan + " --noise spec --out " + readings, "has no noise terms"},
           {"simulate-calibration --plan " + plan + " --noise source --laboratory none --out " + readings, "--laboratory"},
           {"simulate-calibration --plan " + plan + " --spec " + spec + " --laboratory loud --out " + readings, "--laboratory"},
           {"design-plan --spec " + spec + " --target gyro.bias=0.3deg/h --max-positions 4.5", "--max-positions"},
           // Fewer positions than a gyro has terms: refused up front, naming the least (was a geometry error after the design).
           {"design-plan --spec " + spec + " --target gyro.bias=0.3deg/h --max-positions 13", "from 14 (one reading of each gyro per position"},
           {"design-plan --spec " + spec + " --target gyro.bias=0.3deg/h --max-time 2h --max-total-time 3h", "--max-total-time"},
           {"design-plan --spec " + spec + " --target gyro.bias=0.01deg/h --compare none", "unreachable within 8 h"}}) {
    const auto r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(field), std::string::npos) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("allowed"), std::string::npos) << args << "\n" << r.out;
  }
}

TEST(CliPlanDesignNoise, ABudgetTargetSaysWhatTheAlignmentsOwnNoiseAdds) {
  const std::string spec = std::string(ISU_SOURCE_DIR) + "/cases/instruments/tactical-mems.json";
  const std::string report = temp("alignment-design-" + std::to_string(::getpid()) + ".json");
  const auto r = run("design-plan --spec " + spec + " --budget-target case2.gyrocompass.azimuth=3000arcsec --compare none --report " + report);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("over a 10 min alignment its noise adds"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("above the target, which calibration alone cannot meet"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read(report));
  const auto& a = j["targets"][0]["alignment"];
  EXPECT_FALSE(a["combined_met"].get<bool>());
  // The same noise part as the budget of the same spec over the same data time.
  const auto b = nlohmann::json::parse(run("budget --spec " + spec + " --dt 10 --orientation case2 --method gyrocompass --out -").out);
  EXPECT_NEAR(a["noise"].get<double>(), b["results"][0]["noise"]["azimuth_arcsec"].get<double>(), 1e-6 * a["noise"].get<double>());
  EXPECT_EQ(run("design-plan --spec " + spec + " --budget-target case2.gyrocompass.azimuth=3000arcsec --compare none --alignment-time 5h "
                "--quiet").status, 0);
  EXPECT_EQ(run("design-plan --spec " + spec + " --budget-target case2.gyrocompass.azimuth=3000arcsec --compare none --alignment-time 5m/s").status, 2);
}

}  // namespace
