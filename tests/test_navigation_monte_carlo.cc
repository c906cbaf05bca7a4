// isu navigate's covariance against a Monte Carlo of a full strapdown mechanisation aligned from its
// own simulated still data (issue 33, navigate/strapdown_monte_carlo.h): at every output time over an
// hour, the covariance's north and east one-sigmas lie inside the Monte Carlo's band. One fixed set of
// 500 runs, so the band is the simultaneous 95 % one over every time and component (Bonferroni), from
// the chi-square law of the mean of N squared zero-mean Gaussian errors.
#include <cmath>

#include <boost/math/distributions/chi_squared.hpp>
#include <gtest/gtest.h>

#include "models/units.h"
#include "navigate/navigation.h"
#include "navigate/strapdown_monte_carlo.h"

namespace isu {
namespace {

// The source's Chart 6-10 calibration one-sigmas with a white noise on every instrument, no readout
// quantization and a still pier: what the Monte Carlo simulates.
NavigateOptions monte_carlo_system(Method method) {
  NavigateOptions o;
  o.method = method;
  for (int k = 0; k < 6; ++k) o.budget.spec.noise[std::size_t(k)].random_walk = k < 3 ? 0.05 * unit::kDeg / 60.0 : 0.02 / 60.0;
  o.budget.spec.gyro_quantization_pulses = o.budget.spec.accel_quantization_pulses = 0.0;
  o.budget.spectra.angular_displacement = Spectrum{};
  o.budget.spectra.environment_acceleration = Spectrum{};
  o.budget.dt_s = 600.0;
  o.duration_s = 3600.0;
  o.output_interval_s = 120.0;
  return o;
}

void expect_inside_the_band(Method method) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "statistics checked in the regular build";
#endif
  const NavigateOptions o = monte_carlo_system(method);
  const NavigationResult cov = run_navigation(o);
  StrapdownMonteCarloOptions mc;
  mc.runs = 500;
  const StrapdownMonteCarloResult sim = run_strapdown_monte_carlo(o, mc);
  ASSERT_EQ(sim.times_s.size(), cov.points.size());
  const int checks = 2 * int(cov.points.size() - 1);
  const double alpha = 0.05 / checks;
  const boost::math::chi_squared chi2(mc.runs);
  const double lo = std::sqrt(mc.runs / boost::math::quantile(chi2, 1.0 - alpha / 2.0));
  const double hi = std::sqrt(mc.runs / boost::math::quantile(chi2, alpha / 2.0));
  for (std::size_t k = 1; k < cov.points.size(); ++k)
    for (int axis = 0; axis < 2; ++axis) {
      const double sigma = cov.points[k].position_m[axis], rms = sim.position_rms_m[k][axis];
      EXPECT_GE(sigma, lo * rms) << method_name(method) << (axis ? " east" : " north") << " at " << cov.points[k].t_s << " s";
      EXPECT_LE(sigma, hi * rms) << method_name(method) << (axis ? " east" : " north") << " at " << cov.points[k].t_s << " s";
    }
  // The band tells a wrong covariance apart: after gyrocompassing, without the alignment's correlation
  // (the same one-sigmas taken independent) the covariance leaves it. (After level alignment the gyros'
  // errors, which the alignment does not read, dominate: there the correlation is worth little.)
  if (method != Method::kGyrocompass) return;
  NavigateOptions wrong = o;
  wrong.initial = InitialAttitude::kIndependent;
  const NavigationResult independent = run_navigation(wrong);
  int outside = 0;
  for (std::size_t k = 1; k < cov.points.size(); ++k)
    for (int axis = 0; axis < 2; ++axis) {
      const double sigma = independent.points[k].position_m[axis], rms = sim.position_rms_m[k][axis];
      outside += sigma < lo * rms || sigma > hi * rms;
    }
  EXPECT_GT(outside, checks / 4) << method_name(method);
}

TEST(NavigationMonteCarlo, GyrocompassCovarianceIsInsideTheMechanisationsBand) { expect_inside_the_band(Method::kGyrocompass); }

TEST(NavigationMonteCarlo, LevelAlignmentCovarianceIsInsideTheMechanisationsBand) { expect_inside_the_band(Method::kLevel); }

TEST(NavigationMonteCarlo, TheResultDoesNotDependOnTheThreads) {
  NavigateOptions o = monte_carlo_system(Method::kGyrocompass);
  o.duration_s = 600.0;
  StrapdownMonteCarloOptions mc;
  mc.runs = 40;
  mc.rate_hz = 10.0;
  mc.threads = 1;
  const auto one = run_strapdown_monte_carlo(o, mc);
  mc.threads = 3;
  const auto three = run_strapdown_monte_carlo(o, mc);
  for (std::size_t k = 0; k < one.times_s.size(); ++k) EXPECT_EQ(one.position_rms_m[k], three.position_rms_m[k]);
}

TEST(NavigationMonteCarlo, OptionsOutsideItsModelAreRefusedNamingTheField) {
  NavigateOptions o = monte_carlo_system(Method::kGyrocompass);
  StrapdownMonteCarloOptions mc;
  mc.runs = 0;
  EXPECT_THROW(run_strapdown_monte_carlo(o, mc), InputError);
  mc.runs = 10;
  o.vertical = VerticalChannel::kFree;
  try {
    run_strapdown_monte_carlo(o, mc);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("NavigateOptions.vertical"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace isu
