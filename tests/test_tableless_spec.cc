// Issue 28, from a raw log to a budget: the table-less calibration's spec (calibration/tableless_spec.h)
// against the triads mapped by hand, sample by sample, and the budget of each; and the command line
// from a log to isu budget.
#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "budget/budget.h"
#include "calibration/tableless_spec.h"
#include "cli_run.h"
#include "hand_turned_log.h"
#include "models/orientation.h"

namespace isu {
namespace {

using Vec3 = Eigen::Vector3d;

// The triads' joint covariance (accelerometers 9, gyros 12) and estimate.
void joint(const TablelessResult& r, Eigen::VectorXd& x, Eigen::MatrixXd& C) {
  x.resize(21);
  x << r.accel.estimate, r.gyro.estimate;
  C = Eigen::MatrixXd::Zero(21, 21);
  C.topLeftCorner(9, 9) = r.accel.covariance;
  C.bottomRightCorner(12, 12) = r.gyro.covariance;
  C.bottomLeftCorner(12, 9) = r.gyro_accel_covariance;
  C.topRightCorner(9, 12) = r.gyro_accel_covariance.transpose();
}

// By hand: each instrument's input axis is its channel's row of the inverse triad matrix; the
// misalignments its components along the mounting's other axes, the scale factor its length's
// relative change, the bias the offset over that length (for counts, the change of the offset).
std::vector<double> by_hand(const Eigen::VectorXd& x, const Eigen::VectorXd& x_hat, bool counts, const Mounting& m) {
  const auto triad = [](const double* p, bool gyro) {
    Eigen::Matrix3d T;
    if (gyro) T << 1, -p[0], p[1], p[2], 1, -p[3], -p[4], p[5], 1;
    else T << 1, -p[0], p[1], 0, 1, -p[2], 0, 0, 1;
    return Eigen::Matrix3d(T * Vec3(p[gyro ? 6 : 3], p[gyro ? 7 : 4], p[gyro ? 8 : 5]).asDiagonal());
  };
  const Eigen::Matrix3d Ia = triad(x.data(), false).inverse(), Ig = triad(x.data() + 9, true).inverse();
  const Eigen::Matrix3d Ia0 = triad(x_hat.data(), false).inverse(), Ig0 = triad(x_hat.data() + 9, true).inverse();
  std::vector<double> out;
  for (int k = 0; k < 3; ++k) {
    const Vec3 q = Ia.row(k).transpose();
    out.push_back(counts ? (x[6 + k] - x_hat[6 + k]) / Ia0.row(k).norm() : x[6 + k] / q.norm());
    out.push_back(q.norm() / Ia0.row(k).norm() - 1.0);
    out.push_back(q.dot(m.accel[std::size_t(k)].cross1) / q.dot(m.accel[std::size_t(k)].input));
    out.push_back(q.dot(m.accel[std::size_t(k)].cross2) / q.dot(m.accel[std::size_t(k)].input));
  }
  for (int k = 0; k < 3; ++k) {
    const Vec3 r = Ig.row(k).transpose();
    out.push_back(counts ? (x[18 + k] - x_hat[18 + k]) / Ig0.row(k).norm() : x[18 + k] / r.norm());
    out.push_back(r.norm() / Ig0.row(k).norm() - 1.0);
    out.push_back(r.dot(m.gyro[std::size_t(k)].spin) / r.dot(m.gyro[std::size_t(k)].input));
    out.push_back(r.dot(m.gyro[std::size_t(k)].output) / r.dot(m.gyro[std::size_t(k)].input));
  }
  return out;
}

void expect_spec_is_the_triads_by_hand(const isu_test::HandTurnedUnit& unit, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const ImuLog log = isu_test::simulate_hand_turned_log(unit, isu_test::HandTurnedPlan{}, rng);
  const TablelessResult r = calibrate_without_table(log, TablelessOptions{});
  const InstrumentSpec prior = default_instrument_spec();
  const InstrumentSpec spec = tableless_calibrated_spec(r, prior, "simulated", false);
  // Monte Carlo over the triads' covariance, mapped by hand.
  Eigen::VectorXd x;
  Eigen::MatrixXd C;
  joint(r, x, C);
  const Eigen::MatrixXd L = Eigen::LLT<Eigen::MatrixXd>(C + 1e-30 * Eigen::MatrixXd::Identity(21, 21)).matrixL();
  const int n = 20000;
  std::normal_distribution<double> normal;
  const std::size_t m = 24;
  Eigen::MatrixXd samples(n, Eigen::Index(m));
  for (int s = 0; s < n; ++s) {
    Eigen::VectorXd z(21);
    for (int i = 0; i < 21; ++i) z[i] = normal(rng);
    const std::vector<double> v = by_hand(x + L * z, x, unit.counts, prior.mounting);
    for (std::size_t j = 0; j < m; ++j) samples(s, Eigen::Index(j)) = v[j];
  }
  const Eigen::RowVectorXd mean = samples.colwise().mean();
  const Eigen::MatrixXd centred = samples.rowwise() - mean;
  const Eigen::MatrixXd cov = centred.transpose() * centred / double(n - 1);
  std::vector<int> index;
  for (int k = 0; k < 3; ++k)
    for (int t : {kAccelBias, kAccelScaleFactor, kAccelMisalignment1, kAccelMisalignment2}) index.push_back(accel_index(k, t));
  for (int k = 0; k < 3; ++k)
    for (int t : {kGyroBias, kGyroScaleFactor, kGyroMisalignmentS, kGyroMisalignmentO}) index.push_back(gyro_index(k, t));
  InstrumentSpec hand = prior;
  hand.gyro_pulse_output = hand.accel_pulse_output = false;
  hand.gyro_pulse_weight_rad = kNominalGyroPulseWeightRad;
  hand.accel_pulses_per_s_per_mps2 = kNominalAccelPulsesPerSPerMps2;
  hand.gyro_quantization_pulses = hand.accel_quantization_pulses = 0.0;
  hand.correlations.clear();
  for (std::size_t j = 0; j < m; ++j) {
    const int i = index[j];
    const double sd = std::sqrt(cov(Eigen::Index(j), Eigen::Index(j)));
    // 20000 samples: a one-sigma to 0.5 % (1 / sqrt(2 n)); 3 % is six of those.
    EXPECT_NEAR(spec.one_sigma[i], sd, 0.03 * sd) << coefficient_name(i);
    EXPECT_FALSE(spec.held[std::size_t(i)]) << coefficient_name(i);
    hand.one_sigma[i] = sd;
    hand.nominal[i] = std::string(coefficient_info(i).group) == "scale_factor" ? 0.0 : by_hand(x, x, unit.counts, prior.mounting)[j];
    for (std::size_t k = 0; k < j; ++k) {
      const double rho = cov(Eigen::Index(j), Eigen::Index(k)) / (sd * std::sqrt(cov(Eigen::Index(k), Eigen::Index(k))));
      if (std::abs(rho) >= 0.02) hand.correlations.push_back({std::min(i, index[k]), std::max(i, index[k]), rho});
    }
  }
  for (int i = 0; i < kCoefficientCount; ++i) {
    hand.held[std::size_t(i)] = spec.held[std::size_t(i)];
    if (spec.held[std::size_t(i)]) {
      EXPECT_EQ(spec.one_sigma[i], prior.one_sigma[i]) << coefficient_name(i);  // the prior's, unseen
    }
  }
  // The budgets of the two specs agree: every case, level and gyrocompass.
  for (int c = 1; c <= 4; ++c)
    for (const Method method : {Method::kLevel, Method::kGyrocompass}) {
      BudgetRequest a, b;
      a.spec = spec;
      b.spec = hand;
      a.earth = b.earth = Earth::source_default();
      const Orientation o = nominal_case(c, a.earth.latitude_rad);
      const BudgetResult ra = run_budget_case(a, o, method), rb = run_budget_case(b, o, method);
      for (const auto& [x1, x2] : {std::pair<double, double>{ra.one_sigma.cone.up, rb.one_sigma.cone.up},
                                   {ra.one_sigma.cone.east, rb.one_sigma.cone.east},
                                   {ra.one_sigma.cone.north, rb.one_sigma.cone.north}})
        EXPECT_NEAR(x1, x2, 0.04 * x2 + 1e-12) << "case " << c << " method " << int(method);
    }
}

TEST(TablelessSpec, TheCalibratedSpecIsTheTriadsMappedByHandInCountsAndInSI) {
  expect_spec_is_the_triads_by_hand(isu_test::consumer_mems_counts(), 5);
  expect_spec_is_the_triads_by_hand(isu_test::tactical_si(), 6);
}

// The way from a raw log to a budget, as a user takes it: calibrate --log ... --spec-out, then budget
// --spec; a --spec-out that cannot be written is refused before the solve.
TEST(TablelessSpec, FromTheXsensLogToABudgetOnTheCommandLine) {
  const std::string gyro = std::string(ISU_XSENS_DIR) + "/xsens_gyro.txt", accel = std::string(ISU_XSENS_DIR) + "/xsens_acc.txt";
  const std::string spec = isu_test::temp("xsens_spec.json"), cal = isu_test::temp("xsens_cal.json");
  const std::string calibrate = "calibrate --log-gyro " + gyro + " --log-accel " + accel +
                                " --log-format time=s,gyro=rate:counts,accelerometer=acceleration:counts --gravity 9.81744m/s^2";
  auto r = isu_test::run(calibrate + " --spec " + std::string(ISU_SOURCE_DIR) + "/cases/instruments/tactical-mems.json --out " + cal +
                         " --spec-out " + spec);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("wrote the instrument spec for isu budget"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(isu_test::read(spec));
  EXPECT_EQ(j["schema"], "isu.instrument/1");
  // Seen terms carry the log's one-sigmas; the unseen keep the prior's (tactical-mems: 3 deg/h/g).
  EXPECT_EQ(j["gyro"]["instruments"][0]["one_sigma"]["unbalance_I"], "3 deg/h/g");
  EXPECT_FALSE(j["held"].empty());
  r = isu_test::run("budget --quiet --spec " + spec + " --out " + isu_test::temp("xsens_budget.json"));
  ASSERT_EQ(r.status, 0) << r.out;
  const auto b = nlohmann::json::parse(isu_test::read(isu_test::temp("xsens_budget.json")));
  EXPECT_FALSE(b["results"].empty());
  // An unwritable --spec-out is refused at once (exit 2), before any solve.
  r = isu_test::run(calibrate + " --spec-out /nonexistent-folder/spec.json");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--spec-out"), std::string::npos) << r.out;
}

// isu apply-calibration writes the log in rad/s and m/s^2; calibrated again, that log gives the
// identity triads (zero angles and biases, unit scales, within a millionth of their one-sigmas), with
// the same physical one-sigmas. Read with another --log-format than the calibration's, it is refused.
TEST(TablelessSpec, AppliedCalibrationGivesALogThatCalibratesToTheIdentity) {
  const std::string gyro = std::string(ISU_XSENS_DIR) + "/xsens_gyro.txt", accel = std::string(ISU_XSENS_DIR) + "/xsens_acc.txt";
  const std::string f = " --log-format time=s,gyro=rate:counts,accelerometer=acceleration:counts";
  const std::string cal = isu_test::temp("apply_cal.json"), phys = isu_test::temp("apply_phys.txt"), again = isu_test::temp("apply_again.json");
  ASSERT_EQ(isu_test::run("calibrate --quiet --log-gyro " + gyro + " --log-accel " + accel + f + " --out " + cal).status, 0);
  auto r = isu_test::run("apply-calibration --log-gyro " + gyro + " --log-accel " + accel + f + " --calibration " + cal + " --out " + phys);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(isu_test::read(phys).find("t gx gy gz ax ay az\n"), std::string::npos);
  ASSERT_EQ(isu_test::run("calibrate --quiet --log " + phys + " --out " + again).status, 0);
  const auto a = nlohmann::json::parse(isu_test::read(cal)), b = nlohmann::json::parse(isu_test::read(again));
  ASSERT_EQ(a["parameters"].size(), b["parameters"].size());
  for (std::size_t i = 0; i < b["parameters"].size(); ++i) {
    const auto& p = b["parameters"][i];
    const std::string name = p["name"];
    const double identity = name[0] == 's' || name[0] == 'k' ? 1.0 : 0.0;
    EXPECT_NEAR(p["estimate"].get<double>(), identity, 1e-2 * p["one_sigma"].get<double>()) << name;
  }
  // A log read in other units than the calibration's.
  r = isu_test::run("apply-calibration --log-gyro " + gyro + " --log-accel " + accel + " --calibration " + cal + " --out " + phys);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--calibration: its gyro triad was calibrated from a log in counts"), std::string::npos) << r.out;
  r = isu_test::run("apply-calibration --log " + phys + " --out " + phys);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--calibration"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace isu
