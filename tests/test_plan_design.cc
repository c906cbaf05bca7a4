// Optimal calibration plans (issue 18): the information of a position against finite differences,
// a designed plan's predicted one-sigmas against the Ceres covariance and the scatter of solves on
// its simulated readings, the targets met in less time than the standard plan, invariance to the
// order of candidates, monotonicity in the candidate set, and unreachable or unobservable targets
// refused by name.
#include <algorithm>
#include <cmath>
#include <random>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "budget/budget.h"
#include "calibration/calibration_model.h"
#include "calibration/calibration_simulation.h"
#include "calibration/calibration_solve.h"
#include "calibration/plan_design.h"
#include "calibration/plan_information.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/units.h"

namespace {

using namespace isu;

std::string plan_file(const std::string& name) { return std::string(ISU_SOURCE_DIR) + "/cases/plans/" + name + ".json"; }

DesignOptions bias_targets(double gyro_deg_h, double accel_ug) {
  DesignOptions o;
  for (auto& t : parse_coefficient_targets("gyro.bias=" + std::to_string(gyro_deg_h) + "deg/h", "--target")) o.targets.push_back(t);
  for (auto& t : parse_coefficient_targets("accelerometer.bias=" + std::to_string(accel_ug) + "ug", "--target")) o.targets.push_back(t);
  return o;
}

// The instrument the design is for, linearised at the truth the readings are simulated from
// (the readout model's products of terms, such as dynamic coupling times the turning rate times a
// misalignment, make the information depend on the coefficients themselves).
InstrumentSpec truth_spec() {
  InstrumentSpec s = default_instrument_spec();
  s.nominal = display_to_si(example_truth());
  return s;
}

// One design shared by the tests of a process (about 0.4 s).
const DesignResult& designed() {
  static const DesignResult r = [] {
    DesignOptions o = bias_targets(0.005, 20.0);
    o.spec = truth_spec();
    return design_plan(o);
  }();
  return r;
}

// The position model sums the environment's moments instead of the samples; the reference is
// the sample-by-sample sum of gyro_pulse_rate and accel_pulse_rate, compared in value and in the
// derivative (a Jet over every term) for every position of the standard plan, with every term
// non-zero, dynamic coupling and misalignments included, on a skewed mounting.
TEST(PlanInformation, ThePositionModelIsTheSampleBySampleSum) {
  using JG = ceres::Jet<double, kGyroTermCount>;
  using JA = ceres::Jet<double, kAccelTermCount>;
  const CalibrationPlan plan = load_calibration_plan(plan_file("standard-24-with-rotations"));
  InstrumentSpec spec = truth_spec();
  const Mat3 R = Eigen::AngleAxisd(0.2, Vec3(1, -2, 3).normalized()).toRotationMatrix();
  for (auto& g : spec.mounting.gyro) g = {R * g.input, R * g.spin, R * g.output};
  for (auto& a : spec.mounting.accel) a = {R * a.input, R * a.cross1, R * a.cross2};
  std::mt19937 rng(5);
  std::normal_distribution<double> n01;
  int turning = 0;
  for (const auto& p : plan.positions) {
    const PositionEnvironment env = position_environment(plan, p);
    turning += env.a_body.size() > 1;
    for (int k = 0; k < 3; ++k) {
      GyroCoefficients<JG> cg;
      for (int t = 0; t < kGyroTermCount; ++t)
        cg[t] = JG(spec.nominal[gyro_index(k, t)] + 0.3 * n01(rng) * gyro_terms()[std::size_t(t)].display_unit_si, t);
      JG by_sample(0.0);
      for (std::size_t j = 0; j < env.a_body.size(); ++j)
        by_sample += gyro_pulse_rate<JG>(spec.mounting.gyro[std::size_t(k)], cg, spec.gyro_pulse_weight_rad,
                                         env.a_body[j].cast<JG>(), env.w_body[j].cast<JG>());
      by_sample = by_sample / JG(double(env.a_body.size())) * JG(p.data_time_s);
      const JG moments = predicted_gyro_pulses(env, spec, k, cg, p.data_time_s);
      EXPECT_NEAR(moments.a, by_sample.a, 1e-12 * std::abs(by_sample.a) + 1e-9) << p.name << " gyro" << k + 1;
      for (int t = 0; t < kGyroTermCount; ++t)
        EXPECT_NEAR(moments.v[t], by_sample.v[t], 1e-11 * by_sample.v.cwiseAbs().maxCoeff()) << p.name << " gyro" << k + 1 << " term " << t;

      AccelCoefficients<JA> ca;
      for (int t = 0; t < kAccelTermCount; ++t)
        ca[t] = JA(spec.nominal[accel_index(k, t)] + 0.3 * n01(rng) * accel_terms()[std::size_t(t)].display_unit_si, t);
      ca[kAccelSecondOrder] += JA(50e-6 / 9.80665);  // a large enough square and cube law to matter
      ca[kAccelThirdOrder] += JA(20e-6 / (9.80665 * 9.80665));
      JA a_sample(0.0);
      for (const Vec3& a : env.a_body)
        a_sample += accel_pulse_rate<JA>(spec.mounting.accel[std::size_t(k)], ca, spec.accel_pulses_per_s_per_mps2, a.cast<JA>());
      a_sample = a_sample / JA(double(env.a_body.size())) * JA(p.data_time_s);
      const JA a_moments = predicted_accel_difference(env, spec, k, ca, p.data_time_s);
      EXPECT_NEAR(a_moments.a, a_sample.a, 1e-12 * std::abs(a_sample.a) + 1e-9) << p.name << " accelerometer" << k + 1;
      for (int t = 0; t < kAccelTermCount; ++t)
        EXPECT_NEAR(a_moments.v[t], a_sample.v[t], 1e-11 * a_sample.v.cwiseAbs().maxCoeff()) << p.name << " accelerometer" << k + 1;
    }
  }
  EXPECT_GT(turning, 0);
}

TEST(PlanInformation, TheJacobianIsTheFiniteDifferenceOfTheReadoutModel) {
  const CalibrationPlan plan = load_calibration_plan(plan_file("standard-24-with-rotations"));
  const InstrumentSpec spec = default_instrument_spec();
  int checked = 0;
  for (const auto& p : plan.positions) {
    const ReadingJacobian J = position_jacobian(plan, p, spec, nullptr, true);
    const double dt = std::round(p.data_time_s * plan.clock_hz) / plan.clock_hz;
    const ReadingSigmas s = reading_sigmas(plan, p, spec, nullptr, true, dt);
    const PositionEnvironment env = position_environment(plan, p);
    for (int k = 0; k < 3; ++k) {
      for (int t = 0; t < kGyroTermCount; ++t) {
        GyroCoefficients<double> c = spec.nominal.segment<kGyroTermCount>(gyro_index(k, 0));
        const double h = 1e-3 * gyro_terms()[std::size_t(t)].display_unit_si;
        c[t] += h;
        const double up = predicted_gyro_pulses(env, spec, k, c, dt);
        c[t] -= 2 * h;
        const double down = predicted_gyro_pulses(env, spec, k, c, dt);
        const double fd = (up - down) / 2e-3 / s.gyro[std::size_t(k)];
        EXPECT_NEAR(J(k, gyro_index(k, t)), fd, 1e-6 * std::abs(fd) + 1e-6) << p.name << " gyro" << k + 1 << " " << gyro_terms()[std::size_t(t)].name;
        ++checked;
      }
      for (int t = 0; t < kAccelTermCount; ++t) {
        AccelCoefficients<double> c = spec.nominal.segment<kAccelTermCount>(accel_index(k, 0));
        const double h = 1e-3 * accel_terms()[std::size_t(t)].display_unit_si;
        c[t] += h;
        const double up = predicted_accel_difference(env, spec, k, c, dt);
        c[t] -= 2 * h;
        const double down = predicted_accel_difference(env, spec, k, c, dt);
        const double fd = (up - down) / 2e-3 / s.accel[std::size_t(k)];
        EXPECT_NEAR(J(3 + k, accel_index(k, t)), fd, 1e-6 * std::abs(fd) + 1e-6) << p.name << " accelerometer" << k + 1;
        ++checked;
      }
      // A reading depends on its own instrument only.
      for (int i = 0; i < kCoefficientCount; ++i) {
        if (i < gyro_index(k, 0) || i >= gyro_index(k + 1, 0)) {
          EXPECT_EQ(J(k, i), 0.0);
        }
      }
    }
  }
  EXPECT_EQ(checked, 24 * 3 * (int(kGyroTermCount) + int(kAccelTermCount)));
}

TEST(PlanDesign, TheDesignedPlanMeetsItsTargetsAndIsReadByTheSolve) {
  const DesignResult& r = designed();
  ASSERT_EQ(r.targets.size(), 6u);
  for (const auto& t : r.targets) EXPECT_LE(t.predicted, t.target * (1 + 1e-9)) << t.name;
  // The plan JSON is an isu.plan/1 that parses back to the same positions.
  const CalibrationPlan back = parse_calibration_plan(calibration_plan_to_json(r.plan), "designed");
  ASSERT_EQ(back.positions.size(), r.plan.positions.size());
  EXPECT_NEAR(plan_table_time_s(back, TableLimits{}), r.total_time_s, 1e-6);
  // Relaxation bound <= relaxed design <= rounded plan.
  EXPECT_GT(r.lower_bound_s, 0.0);
  EXPECT_LE(r.lower_bound_s, r.relaxed_time_s * (1 + 1e-12));
  EXPECT_LE(r.relaxed_time_s, r.total_time_s);
  // The bound is informative: the relaxation, stopped after its iterations, is within 5 % of it.
  EXPECT_GT(r.lower_bound_s, 0.95 * r.relaxed_time_s);
}

TEST(PlanDesign, PredictedOneSigmasEqualTheCeresCovarianceAndTheScatterOfSolves) {
  const DesignResult& r = designed();
  const int seeds = 24;
  std::vector<double> pooled_z2(6, 0.0);
  for (int s = 1; s <= seeds; ++s) {
    SimulationOptions so;
    so.seed = std::uint64_t(s);
    so.noise = NoiseModel::kSource;  // Gaussian noise beside the quantization
    const CalibrationReadings rd = simulate_readings(r.plan, truth_spec(), example_truth(), so);
    // The noise model changes the whitening: the prediction for these readings.
    static const Eigen::MatrixXd C = predicted_covariance(r.plan, truth_spec(), &*rd.spectra, true);
    const CalibrationResult cal = calibrate(rd, SolveOptions{});
    int k = 0;
    for (const char* name : {"gyro1.bias", "gyro2.bias", "gyro3.bias", "accelerometer1.bias", "accelerometer2.bias", "accelerometer3.bias"}) {
      const int i = coefficient_index(name);
      const double predicted = std::sqrt(C(i, i));
      // Ceres' covariance at the solve's estimate against the design's, linearised at the nominal.
      EXPECT_NEAR(cal.one_sigma[i], predicted, 0.02 * predicted) << name << " seed " << s;
      pooled_z2[std::size_t(k++)] += std::pow((cal.estimate[i] - (*rd.truth)[i]) / predicted, 2);
    }
  }
  // The estimates scatter as predicted: the mean of z^2 over 6 x 24 solves is chi^2(144)/144, whose
  // 99.9 % range is [0.67, 1.39].
  double mean = 0.0;
  for (const double z : pooled_z2) mean += z / (6.0 * seeds);
  EXPECT_GT(mean, 0.67);
  EXPECT_LT(mean, 1.39);
}

TEST(PlanDesign, OnTheTargetsTheStandardPlanAchievesTheDesignNeedsLessTime) {
  const CalibrationPlan standard = load_calibration_plan(plan_file("standard-24-with-rotations"));
  const Eigen::MatrixXd C = predicted_covariance(standard, default_instrument_spec(), nullptr, true);
  DesignOptions o;
  // Every bias and scale factor at the standard plan's own one-sigma.
  for (int k = 0; k < 3; ++k)
    for (const int i : {gyro_index(k, kGyroBias), gyro_index(k, kGyroScaleFactor), accel_index(k, kAccelBias), accel_index(k, kAccelScaleFactor)}) {
      o.targets.push_back(coefficient_target(i, std::sqrt(C(i, i))));
    }
  const DesignResult r = design_plan(o);
  for (const auto& t : r.targets) EXPECT_LE(t.predicted, t.target * (1 + 1e-9)) << t.name;
  const double standard_s = plan_table_time_s(standard, o.table);
  EXPECT_NEAR(standard_s, 24 * 60 + 14 * 120 + 10 * 300, 1e-6);  // moves and settling, then data
  EXPECT_LT(r.total_time_s, 0.9 * standard_s) << r.total_time_s << " s against " << standard_s << " s";
}

TEST(PlanDesign, TheDesignDoesNotDependOnTheOrderOfTheCandidates) {
  DesignOptions o = bias_targets(0.01, 50.0);
  o.candidates.axes = o.candidates.diagonals = false;
  o.candidates.rotations = false;
  DesignOptions all = bias_targets(0.01, 50.0);
  o.candidates.given = candidate_positions(all);
  const DesignResult a = design_plan(o);
  std::mt19937 rng(7);
  std::shuffle(o.candidates.given.begin(), o.candidates.given.end(), rng);
  const DesignResult b = design_plan(o);
  EXPECT_NEAR(a.relaxed_time_s, b.relaxed_time_s, 1e-6 * a.relaxed_time_s);
  EXPECT_NEAR(a.lower_bound_s, b.lower_bound_s, 1e-3 * a.lower_bound_s);
  EXPECT_NEAR(a.total_time_s, b.total_time_s, 1e-6 * a.total_time_s);
}

TEST(PlanDesign, RemovingACandidateNeverLowersTheOptimum) {
  DesignOptions full = bias_targets(0.01, 50.0);
  full.candidates.random = 20;
  const DesignResult f = design_plan(full);
  // Without the 20 random directions (a subset of the candidates): the best time can only rise.
  DesignOptions fewer = full;
  fewer.candidates.random = 0;
  const DesignResult s = design_plan(fewer);
  EXPECT_EQ(f.candidates, s.candidates + 20);
  EXPECT_LE(f.lower_bound_s, s.relaxed_time_s * (1 + 1e-9));
  EXPECT_LE(f.relaxed_time_s, s.relaxed_time_s * (1 + 1e-3));
}

TEST(PlanDesign, ATargetBeyondTheTimeAllowedIsRefusedWithItsFloor) {
  DesignOptions o = bias_targets(1e-5, 50.0);
  o.max_total_time_s = 86400.0;
  try {
    design_plan(o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("gyro"), std::string::npos) << m;
    EXPECT_NE(m.find("bias"), std::string::npos) << m;
    EXPECT_NE(m.find("floor"), std::string::npos) << m;
    EXPECT_NE(m.find("deg/h"), std::string::npos) << m;
    EXPECT_NE(m.find("allowed:"), std::string::npos) << m;
  }
}

TEST(PlanDesign, ACoefficientTheCandidatesCannotObserveIsNamed) {
  DesignOptions o = bias_targets(0.01, 50.0);
  o.candidates.diagonals = false;  // the axes alone do not separate the cross compliances
  try {
    design_plan(o);
    FAIL() << "no error";
  } catch (const GeometryError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("does not observe"), std::string::npos) << m;
    EXPECT_NE(m.find("gyro1.compliance_IS"), std::string::npos) << m;
    EXPECT_NE(m.find("allowed:"), std::string::npos) << m;
  }
}

TEST(PlanDesign, ABudgetTargetIsTheBudgetsOneSigmaOfTheCalibratedInstrument) {
  // With the spec's own covariance, tr(W^T C W) is the budget's one-sigma of that measure.
  const InstrumentSpec spec = default_instrument_spec();
  Eigen::MatrixXd C = spec.coefficient_covariance();
  for (int i = 0; i < kCoefficientCount; ++i)
    for (int j = 0; j < kCoefficientCount; ++j)
      C(i, j) /= coefficient_info(i).display_unit_si * coefficient_info(j).display_unit_si;
  BudgetRequest req;
  for (const std::string c : {"case1", "case2", "case3", "case4"})
    for (const Method m : {Method::kLevel, Method::kGyrocompass}) {
      const auto o = parse_orientation_arguments({c}, req.earth.latitude_rad, "test");
      const BudgetResult b = run_budget_case(req, o.front(), m);
      for (const char* measure : {"azimuth", "up", "east", "north", "total"}) {
        const DesignTarget t = parse_budget_design_target(c + "." + method_name(m) + "." + measure + "=1arcsec", spec, req.earth, "test");
        const double ours = std::sqrt((t.W.transpose() * C * t.W).trace());
        const double budget = measure_value(b.one_sigma, parse_measure(measure, "test"));
        EXPECT_NEAR(ours, budget, 1e-9 * budget + 1e-15) << c << " " << method_name(m) << " " << measure;
      }
    }
}

TEST(PlanDesign, AFixedTimeIsSpentWithinIt) {
  DesignOptions o;
  o.total_time_s = 2 * 3600.0;
  const DesignResult r = design_plan(o);
  EXPECT_LE(r.total_time_s, 2 * 3600.0 + 1e-6);
  EXPECT_GT(r.total_time_s, 0.8 * 2 * 3600.0);
  for (int i = 0; i < kCoefficientCount; ++i) EXPECT_GT(r.predicted_sigma[i], 0.0) << coefficient_name(i);
}

TEST(PlanDesign, OptionsValidateThemselvesNamingTheField) {
  std::string why;
  DesignOptions o;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("DesignOptions.targets"), std::string::npos) << why;
  o = bias_targets(0.01, 50);
  o.table.max_rate_rad_s = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("table.max_rate"), std::string::npos) << why;
  o = bias_targets(0.01, 50);
  o.candidates.dwell_s = {5000.0};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("dwell_s"), std::string::npos) << why;
  EXPECT_THROW(parse_coefficient_targets("gyro.nonsense=1deg/h", "--target"), InputError);
  EXPECT_THROW(parse_coefficient_targets("gyro.bias=1m/s", "--target"), InputError);
  EXPECT_THROW(parse_coefficient_targets("gyro.bias=-1deg/h", "--target"), InputError);
  EXPECT_EQ(parse_coefficient_targets("gyro.bias=0.01deg/h", "--target").size(), 3u);
  EXPECT_EQ(parse_coefficient_targets("gyro2.unbalance_I=0.01deg/h/g", "--target").size(), 1u);
  EXPECT_THROW(parse_table_limits(nlohmann::json::parse(R"({"table": {"axes": 3}})"), "t.json"), InputError);
  EXPECT_THROW(parse_table_limits(nlohmann::json::parse(R"({"table": {"speed": "1 deg/s"}})"), "t.json"), InputError);
}

}  // namespace

// The command line as a user drives it: design, then simulate and calibrate the designed plan.
#include "tests/cli_run.h"

namespace {

using isu_test::read;
using isu_test::run;
using isu_test::temp;

TEST(CliDesignPlan, DesignsAPlanThatSimulateCalibrationAndCalibrateRead) {
  const std::string plan = temp("designed-plan-" + std::to_string(::getpid()) + ".json");
  const std::string report = temp("designed-report-" + std::to_string(::getpid()) + ".json");
  const auto r = run("design-plan --target gyro.bias=0.01deg/h --target accelerometer.bias=50ug --out " + plan + " --report " + report);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("standard-24-with-rotations"), std::string::npos) << r.out;  // the comparison
  EXPECT_NE(r.out.find("table time (h)"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read(report));
  EXPECT_EQ(j["schema"], "isu.plan-design/1");
  for (const auto& t : j["targets"]) EXPECT_TRUE(t["met"].get<bool>()) << t.dump();
  EXPECT_EQ(j["coefficients"].size(), 60u);
  EXPECT_EQ(j["comparison"].size(), 4u);
  EXPECT_LE(j["lower_bound_s"].get<double>(), j["total_time_s"].get<double>());
  EXPECT_GE(j["conditioning"].get<double>(), j["min_conditioning"].get<double>());
  const std::string readings = temp("designed-readings-" + std::to_string(::getpid()) + ".json");
  const std::string cal = temp("designed-cal-" + std::to_string(::getpid()) + ".json");
  ASSERT_EQ(run("simulate-calibration --plan " + plan + " --seed 3 --out " + readings + " --quiet").status, 0);
  const auto c = run("calibrate --readings " + readings + " --out " + cal + " --quiet");
  ASSERT_EQ(c.status, 0) << c.out;
  // The solve's one-sigma of each target is what the design predicted (to 2 %).
  const auto calj = nlohmann::json::parse(read(cal));
  int matched = 0;
  for (const auto& p : calj["parameters"])
    for (const auto& t : j["targets"])
      if (p["name"] == t["name"]) {
        EXPECT_NEAR(p["one_sigma"].get<double>(), t["predicted"].get<double>(), 0.02 * t["predicted"].get<double>()) << t["name"];
        ++matched;
      }
  EXPECT_EQ(matched, 6);
}

TEST(CliDesignPlan, BadInputGetsOneMessageNamingTheFieldAndWhatIsAllowed) {
  const std::string table = temp("bad-table-" + std::to_string(::getpid()) + ".json");
  isu_test::write(table, R"({"table": {"axes": 3}})");
  for (const auto& [args, field] : std::vector<std::pair<std::string, std::string>>{
           {"design-plan", "--target"},
           {"design-plan --target gyro.nonsense=1deg/h", "--target"},
           {"design-plan --target gyro.bias=1m/s", "--target"},
           {"design-plan --target gyro.bias=0.01deg/h --table " + table, "axes"},
           {"design-plan --target gyro.bias=0.01deg/h --candidates axes,sideways", "--candidates"},
           {"design-plan --target gyro.bias=0.01deg/h --dwell-times 10h", "dwell"},
           {"design-plan --budget-target case9.level.up=1arcsec", "--budget-target"},
           {"design-plan --budget-target case2.mirror.up=1arcsec", "--budget-target"},
           {"design-plan --target gyro.bias=1e-6deg/h --max-total-time 1h", "floor"},
           // What the report needs is read before the design: with a target the design would refuse
           // (its floor), the message is still the report's bad input.
           {"design-plan --target gyro.bias=1e-6deg/h --max-total-time 1h --alignment-time -5", "--alignment-time"},
           {"design-plan --target gyro.bias=1e-6deg/h --max-total-time 1h --alignment-time 0s", "--alignment-time"},
           {"design-plan --target gyro.bias=1e-6deg/h --max-total-time 1h --compare " + temp("no-such-plan.json"), "--compare"}}) {
    const auto r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(field), std::string::npos) << args << "\n" << r.out;
    // What is allowed: "allowed: ...", or for a unit "expected an angular rate such as deg/h".
    EXPECT_TRUE(r.out.find("allowed") != std::string::npos || r.out.find("expected") != std::string::npos) << args << "\n" << r.out;
  }
  // Unobservable from the candidates: exit 3 (geometry), naming the coefficients.
  const auto u = run("design-plan --target gyro.bias=0.01deg/h --candidates axes,rotations");
  EXPECT_EQ(u.status, 3) << u.out;
  EXPECT_NE(u.out.find("compliance"), std::string::npos) << u.out;
}

}  // namespace
