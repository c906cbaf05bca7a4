// Chart 6-1 / 6-2: calibration-coefficient errors to component errors, by autodiff of
// the preprocessing; checked against finite differences, closed forms of Chart 6-10
// and Monte Carlo scatter of the exact (nonlinear) alignment.
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "budget/budget.h"
#include "budget/component_estimate.h"
#include "budget/error_measures.h"
#include "models/orientation.h"
#include "models/units.h"

namespace isu {
namespace {

Eigen::Matrix<double, 6, 1> exact_components(const InstrumentSpec& spec, const Mat3& T, const Earth& e,
                                             const Eigen::VectorXd& coef_error, const Eigen::VectorXd& readout_error) {
  const Vec3 a = T.transpose() * e.gravity_earth(), w = T.transpose() * e.earth_rate_earth();
  return component_errors_from_calibration<double>(spec, true_readouts(spec, a, w), a, w, e, coef_error, readout_error);
}

// A spec with every term non-zero, nominal values included, and a skewed mounting.
InstrumentSpec everything_spec() {
  InstrumentSpec s = default_instrument_spec();
  for (int i = 0; i < kCoefficientCount; ++i)
    if (s.one_sigma[i] == 0.0) s.one_sigma[i] = 0.5 * coefficient_info(i).display_unit_si * 1e-3;
  for (int k = 0; k < 3; ++k) {
    s.nominal[gyro_index(k, kGyroBias)] = 0.5 * unit::kDegPerHour;
    s.nominal[gyro_index(k, kGyroUnbalanceS)] = 0.3 * unit::kDegPerHour / 9.80665;
    s.nominal[gyro_index(k, kGyroMisalignmentO)] = 2e-4;
    s.nominal[accel_index(k, kAccelSecondOrder)] = 20e-6 / 9.80665;
    s.nominal[accel_index(k, kAccelMisalignment1)] = -1e-4;
  }
  const Mat3 R = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (auto& g : s.mounting.gyro) g = {R * g.input, R * g.spin, R * g.output};
  for (auto& a : s.mounting.accel) a = {R * a.input, R * a.cross1, R * a.cross2};
  return s;
}

TEST(ComponentSensitivity, AutodiffMatchesCentralDifferences) {
  const Earth e = Earth::source_default();
  for (const InstrumentSpec& spec : {default_instrument_spec(), everything_spec()})
    for (int c = 1; c <= 4; ++c) {
      const Mat3 T = nominal_case(c, e.latitude_rad).T_earth_from_body;
      const ComponentSensitivity s = component_sensitivity(spec, T, e);
      const Eigen::VectorXd zero6 = Eigen::VectorXd::Zero(6);
      for (int i = 0; i < kCoefficientCount; ++i) {
        const double u = coefficient_info(i).display_unit_si;  // compare per display unit
        const double h = 1e-4 * u;
        Eigen::VectorXd dp = Eigen::VectorXd::Zero(kCoefficientCount), dm = dp;
        dp[i] = h;
        dm[i] = -h;
        const Eigen::Matrix<double, 6, 1> fd =
            (exact_components(spec, T, e, dp, zero6) - exact_components(spec, T, e, dm, zero6)) / (2 * h) * u;
        for (int k = 0; k < 6; ++k)
          EXPECT_NEAR(s.J_x_dcoef(k, i) * u, fd[k], 1e-6 * std::max(1.0, std::abs(fd[k])))
              << coefficient_name(i) << " component " << k << " case " << c;
      }
      for (int q = 0; q < 6; ++q) {
        Eigen::VectorXd rp = Eigen::VectorXd::Zero(6), rm = rp;
        rp[q] = 1e-3;
        rm[q] = -1e-3;
        const Eigen::VectorXd z = Eigen::VectorXd::Zero(kCoefficientCount);
        const Eigen::Matrix<double, 6, 1> fd = (exact_components(spec, T, e, z, rp) - exact_components(spec, T, e, z, rm)) / 2e-3;
        for (int k = 0; k < 6; ++k) EXPECT_NEAR(s.J_x_dpulse_rate(k, q), fd[k], 1e-7 * std::max(1.0, std::abs(fd[k])));
      }
    }
}

// component_sensitivity differentiates instrument by instrument and joins the blocks by the
// chain rule through the two 3 x 3 solves. The reference differentiates the whole computation
// at once with one 66-wide Jet: the two must agree to round-off, in every orientation and with
// every term non-zero (dynamic terms, nominal values and a skewed mounting included).
TEST(ComponentSensitivity, BlockChainRuleEqualsTheWholeComputationsAutodiff) {
  constexpr int kN = kCoefficientCount + 6;
  using J = ceres::Jet<double, kN>;
  const Earth e = Earth::source_default();
  InstrumentSpec skewed = everything_spec();
  for (int k = 0; k < 3; ++k) {
    skewed.nominal[gyro_index(k, kGyroDynamicIS)] = 0.02 / unit::kDegPerHour;
    skewed.nominal[gyro_index(k, kGyroDynamicII)] = -0.01 / unit::kDegPerHour;
    skewed.nominal[accel_index(k, kAccelThirdOrder)] = 5e-6 / (9.80665 * 9.80665);
  }
  std::mt19937 rng(7);
  std::vector<Mat3> orientations;
  for (int c = 1; c <= 4; ++c) orientations.push_back(nominal_case(c, e.latitude_rad).T_earth_from_body);
  std::normal_distribution<double> n01;
  for (int i = 0; i < 4; ++i)
    orientations.push_back(Eigen::Quaterniond(n01(rng), n01(rng), n01(rng), n01(rng)).normalized().toRotationMatrix());
  int checked = 0;
  for (const InstrumentSpec& spec : {default_instrument_spec(), everything_spec(), skewed})
    for (const Mat3& T : orientations) {
      const Vec3 a = T.transpose() * e.gravity_earth(), w = T.transpose() * e.earth_rate_earth();
      std::array<J, kCoefficientCount> coef;
      for (int i = 0; i < kCoefficientCount; ++i) coef[std::size_t(i)] = J(0.0, i);
      std::array<J, 6> readout;
      for (int q = 0; q < 6; ++q) readout[std::size_t(q)] = J(0.0, kCoefficientCount + q);
      const Eigen::Matrix<J, 6, 1> x = component_errors_from_calibration<J>(spec, true_readouts(spec, a, w), a, w, e, coef, readout);
      const ComponentSensitivity s = component_sensitivity(spec, T, e);
      for (int k = 0; k < 6; ++k) {
        const double scale = x[k].v.cwiseAbs().maxCoeff();
        ASSERT_GT(scale, 0.0);
        for (int i = 0; i < kCoefficientCount; ++i)
          EXPECT_NEAR(s.J_x_dcoef(k, i), x[k].v[i], 1e-12 * scale) << coefficient_name(i) << " component " << k;
        for (int q = 0; q < 6; ++q)
          EXPECT_NEAR(s.J_x_dpulse_rate(k, q), x[k].v[kCoefficientCount + q], 1e-12 * scale) << "readout " << q << " component " << k;
        ++checked;
      }
    }
  EXPECT_EQ(checked, 3 * 8 * 6);
}

TEST(ComponentSensitivity, ExactCalibrationGivesNoError) {
  const Earth e = Earth::source_default();
  const InstrumentSpec spec = everything_spec();
  const Mat3 T = nominal_case(4, e.latitude_rad).T_earth_from_body;
  const auto x = exact_components(spec, T, e, Eigen::VectorXd::Zero(kCoefficientCount), Eigen::VectorXd::Zero(6));
  EXPECT_LT(x.cwiseAbs().maxCoeff(), 1e-12);
}

// Chart 6-10 closed forms for Case 1 (gyro 1: I = B1, S = B2, O = B3 with B3 up):
// sigma_w1 = sqrt((dR/W)^2 + (dB_O g/W)^2); accelerometer 3 along up:
// sigma_g3 = sqrt(((1 + 0.1) dD1/D1)^2 + (dD0/g)^2 + (dD2 g)^2 + (dD3 g^2)^2).
TEST(ComponentSensitivity, Chart610ClosedFormsForCase1) {
  BudgetRequest req;
  const auto r = run_budget_case(req, nominal_case(1, req.earth.latitude_rad), Method::kGyrocompass);
  // plus the misalignment of G1 toward B2 and B3, each weighted by W.B = sqrt(1/2)
  EXPECT_NEAR(r.one_sigma_components.w[0],
              std::sqrt(std::pow(0.1 / 15.0, 2) + std::pow(0.15 / 15.0, 2) + 2 * std::pow(3e-5 * std::sqrt(0.5), 2)), 1e-12);
  EXPECT_NEAR(r.one_sigma_components.g[2], std::sqrt(std::pow(1.1e-5, 2) + std::pow(6.7e-6, 2) + std::pow(0.9e-6, 2) + std::pow(0.1e-6, 2)), 1e-12);
  // Chart 3-6: one pulse of 12 arcsec over one minute at 15 deg/h is 1.333e-2 of earth rate.
  const ComponentSensitivity& s = r.components;
  EXPECT_NEAR(s.J_x_dpulse_rate(3, 0) * 1.0 / 60.0, 12.0 / (15.0 * 3600.0 / 60.0), 1e-12);
  EXPECT_NEAR(std::abs(s.J_x_dpulse_rate(0, 3)) * 2.0 / 60.0, 2.0 / (254.0 * 60.0), 1e-12);
}

// The linearised one-sigma against Monte Carlo scatter of the exact computation:
// coefficient errors drawn from the spec's covariance, pushed through the nonlinear
// preprocessing and alignment; 4000 draws give the rms to about 1.1 % (1 sigma).
TEST(ComponentSensitivity, OneSigmaMatchesMonteCarloOfTheExactComputation) {
  BudgetRequest req;
  req.spec = default_instrument_spec();
  req.spec.correlations.push_back({gyro_index(0, kGyroBias), gyro_index(0, kGyroUnbalanceO), -0.6});
  std::mt19937_64 rng(20261214);
  std::normal_distribution<double> n01;
  // A square root of the (semi-definite: some one-sigmas are zero) covariance.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(req.spec.coefficient_covariance());
  const Eigen::MatrixXd L = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  for (int c : {1, 4})
    for (Method m : {Method::kLevel, Method::kGyrocompass}) {
      const auto r = run_budget_case(req, nominal_case(c, req.earth.latitude_rad), m);
      const int draws = 4000;
      double sum_total2 = 0, sum_up2 = 0;
      for (int d = 0; d < draws; ++d) {
        Eigen::VectorXd z(kCoefficientCount);
        for (int i = 0; i < kCoefficientCount; ++i) z[i] = n01(rng);
        const Eigen::VectorXd err = L * z;
        const auto x = exact_components(req.spec, r.geometry.T_true, req.earth, err, Eigen::VectorXd::Zero(6));
        Eigen::VectorXd xin = x;
        if (m == Method::kLevel) xin.tail<3>().setZero();
        const Mat3 Tc = computed_alignment(r.geometry, xin);
        const double total = exact_rotation_angle(r.geometry.T_true, Tc);
        const double up = exact_cone_angle(r.geometry.T_true, Tc, 0);
        sum_total2 += total * total;
        sum_up2 += up * up;
      }
      const double rms_total = std::sqrt(sum_total2 / draws), rms_up = std::sqrt(sum_up2 / draws);
      EXPECT_NEAR(rms_total, r.one_sigma.total, 0.05 * r.one_sigma.total) << "case " << c << " " << method_name(m);
      EXPECT_NEAR(rms_up, r.one_sigma.cone.up, 0.05 * r.one_sigma.cone.up) << "case " << c << " " << method_name(m);
    }
}

}  // namespace
}  // namespace isu
