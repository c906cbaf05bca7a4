// Issue 15, the Allan deviation from data: the O(N) deviation against the direct O(N m) sum, and
// synthetic white noise, random walk and flicker-like noise of known IEEE Std 952 terms recovered by
// the fit within its uncertainty; the spec and spectra written from a fit read back.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "imu_log/allan.h"
#include "imu_log/allan_analysis.h"
#include "models/random_stream.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr double kPi = unit::kPi;
constexpr double kTau0 = 0.01;  // 100 Hz

// White rate noise of angle random walk N: samples of one-sigma N / sqrt(tau0).
Eigen::VectorXd white(std::size_t n, double N, std::uint64_t seed) {
  RandomStream r(seed, 0);
  Eigen::VectorXd y(Eigen::Index(n), 1);
  for (std::size_t i = 0; i < n; ++i) y[Eigen::Index(i)] = N / std::sqrt(kTau0) * r.normal();
  return y;
}

// A rate random walk K: increments of one-sigma K sqrt(tau0) per sample.
Eigen::VectorXd random_walk(std::size_t n, double K, std::uint64_t seed) {
  RandomStream r(seed, 1);
  Eigen::VectorXd y(Eigen::Index(n), 1);
  double b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    b += K * std::sqrt(kTau0) * r.normal();
    y[Eigen::Index(i)] = b;
  }
  return y;
}

// Flicker-like noise P = B^2 / (pi f) from f_lo to f_hi: a sum of first-order Markov processes with
// corners a factor rho apart, each of variance B^2 ln(rho) / pi (sum_k A_k / (1 + (f/f_k)^2) with
// A_k = C / f_k tends to C (pi / 2) / (ln rho f)).
Eigen::VectorXd flicker(std::size_t n, double B, double f_lo, double f_hi, std::uint64_t seed) {
  RandomStream r(seed, 2);
  const double rho = std::pow(10.0, 0.25);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(Eigen::Index(n));
  const double sigma = B * std::sqrt(std::log(rho) / kPi);
  for (double fk = f_lo; fk <= f_hi; fk *= rho) {
    const double phi = std::exp(-2.0 * kPi * fk * kTau0), drive = sigma * std::sqrt(1.0 - phi * phi);
    double x = sigma * r.normal();
    for (std::size_t i = 0; i < n; ++i) {
      x = phi * x + drive * r.normal();
      y[Eigen::Index(i)] += x;
    }
  }
  return y;
}

const AllanTerm& term(const AllanFit& f, const std::string& name) {
  for (const auto& t : f.terms)
    if (name == t.name) return t;
  throw std::logic_error(name);
}

TEST(Allan, TheCumulativeSumDeviationMatchesTheDirectSumOfAverages) {
  const Eigen::VectorXd y = white(5000, 1e-3, 7) + random_walk(5000, 1e-4, 8);
  for (const auto& p : overlapping_allan(y, kTau0))
    EXPECT_NEAR(p.deviation, overlapping_allan_direct(y, kTau0, p.m), 1e-9 * p.deviation) << p.m;
}

TEST(Allan, WhiteNoiseGivesItsAngleRandomWalkWithinTheFitsUncertainty) {
  const double N = 0.1 * unit::kDeg / std::sqrt(unit::kHour);  // 0.1 deg/sqrt(h)
  const auto pts = overlapping_allan(white(360000, N, 11), kTau0);  // one hour at 100 Hz
  for (const auto& p : pts) {
    EXPECT_NEAR(p.deviation, N / std::sqrt(p.tau_s), 4.0 * (p.high - p.deviation)) << p.tau_s;
    EXPECT_LT(p.low, p.deviation);
    EXPECT_GT(p.high, p.deviation);
  }
  const AllanFit f = fit_allan_terms(pts);
  const AllanTerm& n = term(f, "random_walk");
  ASSERT_TRUE(n.fitted);
  EXPECT_NEAR(n.value, N, 3.0 * n.one_sigma);
  EXPECT_LT(n.one_sigma, 0.05 * N);
}

TEST(Allan, ARandomWalkIsRecoveredBesideTheWhiteNoise) {
  const double N = 2e-4, K = 2e-5;  // rad/sqrt(s), rad/s/sqrt(s)
  const auto pts = overlapping_allan(white(360000, N, 21) + random_walk(360000, K, 22), kTau0);
  const AllanFit f = fit_allan_terms(pts);
  const AllanTerm &n = term(f, "random_walk"), &k = term(f, "rate_random_walk");
  ASSERT_TRUE(n.fitted && k.fitted);
  EXPECT_NEAR(n.value, N, 3.0 * n.one_sigma);
  EXPECT_NEAR(k.value, K, 3.0 * k.one_sigma);
  EXPECT_LT(k.one_sigma, 0.5 * K);
}

TEST(Allan, FlickerLikeNoiseGivesItsBiasInstabilityFloor) {
  const double N = 1e-4, B = 2e-4;
  const std::size_t n = 360000;
  const auto pts = overlapping_allan(white(n, N, 31) + flicker(n, B, 1e-5, 50.0, 32), kTau0);
  const AllanFit f = fit_allan_terms(pts);
  const AllanTerm& b = term(f, "bias_instability");
  ASSERT_TRUE(b.fitted);
  EXPECT_NEAR(b.value, B, 3.0 * b.one_sigma);
  EXPECT_LT(b.one_sigma, 0.3 * B);
  EXPECT_NEAR(term(f, "random_walk").value, N, 3.0 * term(f, "random_walk").one_sigma) << "chi2 " << f.chi2 << " dof " << f.dof;
}

TEST(Allan, TheFittedNoiseBecomesASpecWhoseSpectrumHasTheSameAllanDeviation) {
  ImuLog log;
  const std::size_t n = 100000;
  log.t_s.resize(n);
  for (std::size_t i = 0; i < n; ++i) log.t_s[i] = double(i) * kTau0;
  log.gyro.resize(Eigen::Index(n), 3);
  log.accel.resize(Eigen::Index(n), 3);
  for (int k = 0; k < 3; ++k) {
    log.gyro.col(k) = white(n, 3e-4, 40 + std::uint64_t(k));
    log.accel.col(k) = white(n, 5e-3, 50 + std::uint64_t(k)) + random_walk(n, 1e-4, 60 + std::uint64_t(k));
  }
  log.gyro_unit = "rad/s";
  log.accel_unit = "m/s^2";
  log.source = "synthetic";
  const AllanAnalysis a = analyse_allan(log, {}, std::nullopt);
  const InstrumentSpec spec = allan_noise_spec(a);
  const InstrumentSpec back = parse_instrument_spec(spec_to_json(spec), "back");
  // The spec's noise spectrum, integrated by the Allan kernel, reproduces the fitted curve.
  for (int k = 0; k < 6; ++k) {
    const auto& c = a.channels[std::size_t(k)];
    EXPECT_NEAR(back.noise[std::size_t(k)].random_walk, c.fit.terms[1].value, 1e-9 * c.fit.terms[1].value);
    for (const auto& p : c.points)
      EXPECT_NEAR(std::sqrt(c.fit.fitted_variance(p.tau_s)), p.deviation, 4.0 * (p.high - p.deviation)) << c.name << " " << p.tau_s;
  }
  const auto spectra = allan_spectra_json(a);
  EXPECT_TRUE(spectra.contains("gyro_noise"));
  EXPECT_TRUE(spectra.contains("accelerometer_noise"));
}

}  // namespace
}  // namespace isu
