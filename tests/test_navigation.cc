// isu navigate's error propagation against closed forms and the classic results (issue 33,
// docs/navigation.md "Checks"): the Schuler response to an accelerometer bias from a perfect start,
// the same after level alignment, a gyro bias's response, the free vertical channel's cosh, and the
// equilibria after gyrocompassing that the correlation of the initial attitude with the sensor errors
// makes.
#include <cmath>
#include <complex>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "models/instrument_terms.h"
#include "models/units.h"
#include "navigate/navigation.h"
#include "navigate/rest_error_model.h"
#include "budget/attitude_errors.h"
#include "models/orientation.h"

namespace isu {
namespace {

constexpr double kMicroG = 1e-6 * unit::kStandardGravity;

// The source's instrument with every calibration one-sigma and the autocollimator at zero: each test
// switches on the errors it studies.
InstrumentSpec quiet_spec() {
  InstrumentSpec s = default_instrument_spec();
  s.one_sigma.setZero();
  s.bound.setZero();
  s.bound_given.assign(s.bound_given.size(), false);
  s.correlations.clear();
  s.autocollimator_azimuth_sigma_rad = s.autocollimator_zenith_sigma_rad = 0.0;
  return s;
}

NavigateOptions at_rest(const InstrumentSpec& spec, Method method, InitialAttitude initial, double duration_s) {
  NavigateOptions o;
  o.budget.spec = spec;
  o.method = method;
  o.initial = initial;
  o.duration_s = duration_s;
  o.output_interval_s = 1.0;
  return o;
}

double horizontal_at(const NavigationResult& r, double t_s) {
  for (const auto& p : r.points)
    if (std::abs(p.t_s - t_s) < 1e-9) return p.horizontal_m;
  ADD_FAILURE() << "no point at " << t_s << " s";
  return 0.0;
}

double omega_s(const Earth& e) { return std::sqrt(e.gravity_m_s2 / wgs84_radii(e.latitude_rad).mean_m()); }

TEST(Navigation, HorizontalAccelerometerBiasFromAPerfectStartFollowsTheSchulerClosedForm) {
  // x = dN + i dE = (b / w_s^2)(1 - exp(-i W_D t) cos w_s t) per axis; with independent one-sigma b on
  // both horizontal axes the horizontal one-sigma is sqrt(2) |x|.
  InstrumentSpec spec = quiet_spec();
  const double b = 100.0 * kMicroG;
  spec.one_sigma[accel_index(0, kAccelBias)] = b;  // case 1: accelerometer 1 east, 2 north
  spec.one_sigma[accel_index(1, kAccelBias)] = b;
  const auto r = run_navigation(at_rest(spec, Method::kGyrocompass, InitialAttitude::kPerfect, 6000.0));
  const Earth& e = r.options.budget.earth;
  const double ws = omega_s(e), wd = e.earth_rate_rad_s * std::sin(e.latitude_rad);
  for (double t : {600.0, 1200.0, 2532.0, 3600.0, 5064.0}) {
    const std::complex<double> x = b / (ws * ws) * (1.0 - std::exp(std::complex<double>(0.0, -wd * t)) * std::cos(ws * t));
    EXPECT_NEAR(horizontal_at(r, t), std::sqrt(2.0) * std::abs(x), 0.10 * std::sqrt(2.0) * std::abs(x)) << "t = " << t << " s";
  }
  // The issue's figure: about 1800 m at half the Schuler period (42.2 min). Its 449 m at the full period
  // is what the phi-angle equations give without the earth-rate error of the position error
  // (dw_ie = -Omega dN / R_N (sin L, 0, cos L)), which makes them disagree with the psi-angle ones and
  // with this closed form; isu keeps the term and gives the closed form's 234 m (docs/navigation.md).
  EXPECT_NEAR(horizontal_at(r, 2532.0), 1800.0, 180.0);
  EXPECT_NEAR(horizontal_at(r, 5064.0), 234.0, 23.4);
}

TEST(Navigation, LevelAlignmentWithTheSameAccelerometersExcitesNoSchulerOscillation) {
  // The tilts the biases cause cancel them: only the earth-rate coupling brings slow errors back
  // (the issue's 2.5 m at 10 min, 118 m at 42.2 min, 238 m at 84.4 min).
  InstrumentSpec spec = quiet_spec();
  spec.one_sigma[accel_index(0, kAccelBias)] = 100.0 * kMicroG;
  spec.one_sigma[accel_index(1, kAccelBias)] = 100.0 * kMicroG;
  const auto r = run_navigation(at_rest(spec, Method::kLevel, InitialAttitude::kAligned, 5064.0));
  EXPECT_NEAR(horizontal_at(r, 600.0), 2.5, 0.25);
  EXPECT_NEAR(horizontal_at(r, 2532.0), 118.0, 11.8);
  EXPECT_NEAR(horizontal_at(r, 5064.0), 238.0, 23.8);
}

TEST(Navigation, HorizontalGyroBiasGrowsAsTheSchulerRamp) {
  // R eps (t - sin(w_s t) / w_s) before the earth-rate coupling matters.
  InstrumentSpec spec = quiet_spec();
  const double eps = 0.01 * unit::kDegPerHour;
  spec.one_sigma[gyro_index(0, kGyroBias)] = eps;  // gyro 1 east
  const auto r = run_navigation(at_rest(spec, Method::kGyrocompass, InitialAttitude::kPerfect, 1200.0));
  const Earth& e = r.options.budget.earth;
  const double ws = omega_s(e), R = wgs84_radii(e.latitude_rad).mean_m();
  for (double t : {300.0, 600.0, 900.0}) {
    const double expected = R * eps * (t - std::sin(ws * t) / ws);
    EXPECT_NEAR(horizontal_at(r, t), expected, 0.10 * expected) << "t = " << t << " s";
  }
}

TEST(Navigation, FreeVerticalChannelGrowsAsCosh) {
  InstrumentSpec spec = quiet_spec();
  const double b = 10.0 * kMicroG;
  spec.one_sigma[accel_index(2, kAccelBias)] = b;  // accelerometer 3 up
  NavigateOptions o = at_rest(spec, Method::kGyrocompass, InitialAttitude::kPerfect, 1800.0);
  o.vertical = VerticalChannel::kFree;
  const auto r = run_navigation(o);
  const Earth& e = r.options.budget.earth;
  const double k = std::sqrt(2.0 * e.gravity_m_s2 / wgs84_radii(e.latitude_rad).mean_m());
  for (const auto& p : r.points) {
    if (p.t_s < 60.0) continue;
    const double expected = b / (k * k) * (std::cosh(k * p.t_s) - 1.0);
    EXPECT_NEAR(p.position_m[2], expected, 0.10 * expected) << "t = " << p.t_s << " s";
  }
  // Left out, the vertical channel has no error; damped, it stays bounded far below the free one.
  o.vertical = VerticalChannel::kNone;
  EXPECT_EQ(run_navigation(o).points.back().position_m[2], 0.0);
  o.vertical = VerticalChannel::kDamped;
  EXPECT_LT(run_navigation(o).points.back().position_m[2], 0.01 * r.points.back().position_m[2]);
}

// After gyrocompassing, the error of a stationary system with these sensor errors does not grow: the
// alignment found the attitude at which the biased measurements are what a perfect system would
// read (Britting). The same errors taken uncorrelated do grow.
void expect_equilibrium(int flat_index, double sigma) {
  InstrumentSpec spec = quiet_spec();
  spec.one_sigma[flat_index] = sigma;
  const auto aligned = run_navigation(at_rest(spec, Method::kGyrocompass, InitialAttitude::kAligned, 3600.0));
  const auto independent = run_navigation(at_rest(spec, Method::kGyrocompass, InitialAttitude::kIndependent, 3600.0));
  double worst = 0.0;
  for (std::size_t i = 0; i < aligned.points.size(); ++i) worst = std::max(worst, independent.points[i].horizontal_m);
  ASSERT_GT(worst, 1.0) << coefficient_name(flat_index) << ": the uncorrelated case should grow";
  for (std::size_t i = 0; i < aligned.points.size(); ++i)
    EXPECT_LE(aligned.points[i].horizontal_m, 0.01 * worst) << coefficient_name(flat_index) << " at " << aligned.points[i].t_s << " s";
}

TEST(Navigation, GyrocompassingPutsTheEastGyroBiasInEquilibrium) { expect_equilibrium(gyro_index(0, kGyroBias), 0.01 * unit::kDegPerHour); }

TEST(Navigation, GyrocompassingPutsTheEastAccelerometerBiasInEquilibrium) {
  expect_equilibrium(accel_index(0, kAccelBias), 100.0 * kMicroG);  // case 1: accelerometer 1 east
}

TEST(Navigation, TheNorthAccelerometerBiasIsNoEquilibrium) {
  // Its tilt about east turns the vertical earth rate into the north tilt rate (psi_N' = -Omega sin L
  // psi_E): the alignment cancels it at the start only, and the error grows, though far below the
  // uncorrelated case's.
  InstrumentSpec spec = quiet_spec();
  spec.one_sigma[accel_index(1, kAccelBias)] = 100.0 * kMicroG;
  const auto aligned = run_navigation(at_rest(spec, Method::kGyrocompass, InitialAttitude::kAligned, 3600.0));
  const auto independent = run_navigation(at_rest(spec, Method::kGyrocompass, InitialAttitude::kIndependent, 3600.0));
  EXPECT_GT(aligned.points.back().horizontal_m, 0.05 * independent.points.back().horizontal_m);
  EXPECT_LT(aligned.points.back().horizontal_m, 0.5 * independent.points.back().horizontal_m);
}

TEST(Navigation, TheContributorsAddUpToTheFinalHorizontalVariance) {
  for (InitialAttitude initial : {InitialAttitude::kAligned, InitialAttitude::kPerfect, InitialAttitude::kIndependent}) {
    NavigateOptions o;  // the source's Chart 6-10 instrument with a tactical noise
    for (int k = 0; k < 6; ++k) {
      o.budget.spec.noise[std::size_t(k)].random_walk = k < 3 ? 0.1 * unit::kDeg / 60.0 : 0.05 / 60.0;
      o.budget.spec.noise[std::size_t(k)].bias_instability = k < 3 ? 1.0 * unit::kDegPerHour : 50.0 * kMicroG;
      o.budget.spec.noise[std::size_t(k)].bias_instability_correlation_time_s = 300.0;
    }
    o.budget.dt_s = 600.0;
    o.initial = initial;
    const auto r = run_navigation(o);
    double sum = 0.0, shares = 0.0;
    for (const auto& c : r.contributors) {
      sum += c.variance_m2;
      shares += c.share;
    }
    const double h = r.points.back().horizontal_m;
    EXPECT_NEAR(sum, h * h, 1e-9 * h * h) << initial_attitude_name(initial);
    EXPECT_NEAR(shares, 1.0, 1e-9);
  }
}

TEST(Navigation, CircularErrorProbableHasItsClosedForms) {
  // Circular: sigma sqrt(2 ln 2); one-dimensional: 0.6745 sigma.
  EXPECT_NEAR(circular_error_probable(Eigen::Matrix2d::Identity() * 4.0), 2.0 * std::sqrt(2.0 * std::log(2.0)), 1e-9);
  Eigen::Matrix2d line = Eigen::Matrix2d::Zero();
  line(0, 0) = 9.0;
  EXPECT_NEAR(circular_error_probable(line), 3.0 * 0.6744897501960817, 1e-9);
  // Elliptical: between the two, and the same after a rotation of the axes.
  Eigen::Matrix2d d = Eigen::Vector2d(9.0, 1.0).asDiagonal();
  const double c = std::cos(0.7), s = std::sin(0.7);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  EXPECT_NEAR(circular_error_probable(d), circular_error_probable(R * d * R.transpose()), 1e-9);
  EXPECT_GT(circular_error_probable(d), 0.6745 * 3.0);
  EXPECT_LT(circular_error_probable(d), 3.0 * std::sqrt(2.0 * std::log(2.0)));
  // Eccentric ellipses (a navigation at rest is one at first: 68:1 east to north after 6 min) tend to
  // the line's value, continuously: P(|x| <= r) by a direct sum over a fine grid agrees.
  for (double ratio : {10.0, 68.0, 1e3, 1e5}) {
    const Eigen::Matrix2d e = Eigen::Vector2d(1.0, 1.0 / (ratio * ratio)).asDiagonal();
    const double cep = circular_error_probable(e);
    EXPECT_TRUE(std::isfinite(cep)) << ratio;
    EXPECT_GE(cep, 0.6744897501960817 * (1.0 - 1e-9)) << ratio;
    EXPECT_LE(cep, 0.6744897501960817 * (1.0 + 1.0 / ratio)) << ratio;
  }
  // The probability at the CEP of a 3:1 ellipse by another route: over x, the y-integral in closed form,
  //   P = integral_{-r}^{r} phi(x; sx) (erf(sqrt(r^2 - x^2) / (sy sqrt 2))) dx,
  // with x = r sin t (smooth in t), by the midpoint rule.
  const double sx = 3.0, sy = 1.0, cep = circular_error_probable(Eigen::Vector2d(sx * sx, sy * sy).asDiagonal());
  double p = 0.0;
  const int m = 4000;
  for (int i = 0; i < m; ++i) {
    const double t = -0.5 * unit::kPi + unit::kPi * (i + 0.5) / m, x = cep * std::sin(t), dx = cep * std::cos(t) * unit::kPi / m;
    p += std::exp(-0.5 * x * x / (sx * sx)) / (sx * std::sqrt(2.0 * unit::kPi)) * std::erf(cep * std::cos(t) / (sy * std::sqrt(2.0))) * dx;
  }
  EXPECT_NEAR(p, 0.5, 1e-9);
}

TEST(Navigation, OptionsNameTheFieldTheyRefuse) {
  NavigateOptions o;
  std::string why;
  o.duration_s = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("NavigateOptions.duration_s"), std::string::npos) << why;
  o = NavigateOptions{};
  o.output_interval_s = 7200.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("NavigateOptions.output_interval_s"), std::string::npos) << why;
  o = NavigateOptions{};
  o.orientation.T_earth_from_body(0, 0) = 2.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("NavigateOptions.orientation"), std::string::npos) << why;
  EXPECT_THROW(run_navigation(o), InputError);
  o = NavigateOptions{};
  o.trajectory = trajectory_from_legs({{60.0, 10.0, 0.0, 0.0}}, o.budget.earth.latitude_rad, 0.0, ned_from_uen() * o.orientation.T_earth_from_body, 1.0);
  o.trajectory->samples[5].t_s = o.trajectory->samples[4].t_s;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("NavigateOptions.trajectory.samples[5].t_s"), std::string::npos) << why;
  o.trajectory->samples[5].t_s = 5.0;
  o.trajectory->samples[7].height_m = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("trajectory.samples[7]"), std::string::npos) << why;
}

}  // namespace
}  // namespace isu

namespace isu {
namespace {

NavigateOptions noisy_chart_6_10() {
  NavigateOptions o;
  for (int k = 0; k < 6; ++k) {
    o.budget.spec.noise[std::size_t(k)].random_walk = k < 3 ? 0.05 * unit::kDeg / 60.0 : 0.02 / 60.0;
    o.budget.spec.noise[std::size_t(k)].bias_instability = k < 3 ? 0.5 * unit::kDegPerHour : 30.0 * kMicroG;
    o.budget.spec.noise[std::size_t(k)].bias_instability_correlation_time_s = 600.0;
  }
  o.budget.dt_s = 600.0;
  o.vertical = VerticalChannel::kDamped;
  o.duration_s = 3600.0;
  return o;
}

TEST(NavigationTrajectory, StandingStillAlongATrajectoryIsTheRestModel) {
  // The trajectory path (per-interval linearisation, the inputs carried by M) against the rest path
  // (constant dynamics, the constant errors as states): the same covariance.
  const NavigateOptions rest = noisy_chart_6_10();
  NavigateOptions still = rest;
  still.trajectory = trajectory_from_legs({{3600.0, 0.0, 0.0, 0.0}}, rest.budget.earth.latitude_rad, 0.0,
                                          ned_from_uen() * rest.orientation.T_earth_from_body, 1.0);
  const NavigationResult a = run_navigation(rest), b = run_navigation(still);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_NEAR(b.points[i].horizontal_m, a.points[i].horizontal_m, 1e-6 * a.points[i].horizontal_m + 1e-9) << a.points[i].t_s;
    EXPECT_NEAR(b.points[i].position_m[2], a.points[i].position_m[2], 1e-6 * a.points[i].position_m[2] + 1e-9) << a.points[i].t_s;
  }
  // The coefficients' contributions agree one by one.
  for (const auto& c : a.contributors) {
    if (c.name.find(".noise.") != std::string::npos || c.name.rfind("alignment.", 0) == 0) continue;
    const auto it = std::find_if(b.contributors.begin(), b.contributors.end(), [&](const auto& x) { return x.name == c.name; });
    ASSERT_NE(it, b.contributors.end()) << c.name;
    EXPECT_NEAR(it->variance_m2, c.variance_m2, 1e-6 * std::abs(a.contributors.front().variance_m2)) << c.name;
  }
}

TEST(NavigationTrajectory, AHalfTurnReversesAHorizontalGyroBiasInTheNavigationFrame) {
  // A body-fixed bias turned by 180 deg drives the tilt the other way: the error stops growing as
  // R eps (t - sin w_s t / w_s) and falls back, where the same bias at rest keeps growing.
  InstrumentSpec spec = quiet_spec();
  spec.one_sigma[gyro_index(0, kGyroBias)] = 0.01 * unit::kDegPerHour;
  NavigateOptions rest = at_rest(spec, Method::kGyrocompass, InitialAttitude::kPerfect, 1800.0);
  rest.output_interval_s = 60.0;
  NavigateOptions turning = rest;
  turning.trajectory = trajectory_from_legs({{600.0, 0.0, 0.0, 0.0}, {60.0, 0.0, unit::kPi / 60.0, 0.0}, {1140.0, 0.0, 0.0, 0.0}},
                                            rest.budget.earth.latitude_rad, 0.0, ned_from_uen() * rest.orientation.T_earth_from_body, 1.0);
  const NavigationResult a = run_navigation(rest), b = run_navigation(turning);
  EXPECT_NEAR(b.points[10].horizontal_m, a.points[10].horizontal_m, 1e-6 * a.points[10].horizontal_m);  // before the turn
  EXPECT_LT(b.points.back().horizontal_m, 0.5 * a.points.back().horizontal_m);
}

TEST(NavigationTrajectory, ARecordedTrajectoryIsTheLegsItRecords) {
  // The legs' samples written as a recorded table (t, lat, lon, alt, roll, pitch, yaw) and read back
  // give the same navigation: a drive east at 20 m/s with a turn north.
  NavigateOptions o = noisy_chart_6_10();
  o.orientation = orientation_from_matrix(matrix_from_yaw_pitch_roll(unit::kPi / 2.0, 0.0, 0.0), "east", "test");
  const Trajectory legs = trajectory_from_legs({{120.0, 20.0, 0.0, 0.0}, {90.0, 20.0, -unit::kPi / 180.0, 0.0}, {390.0, 20.0, 0.0, 1.0}},
                                               o.budget.earth.latitude_rad, unit::kPi / 2.0, ned_from_uen() * o.orientation.T_earth_from_body, 1.0);
  std::ostringstream text;
  text.precision(17);
  text << "# t lat lon alt roll pitch yaw\n";
  for (const auto& s : legs.samples) {
    const AttitudeAngles a = attitude_angles(ned_from_uen().transpose() * s.C_ned_from_body);
    text << s.t_s << " " << s.latitude_rad / unit::kDeg << " " << s.longitude_rad / unit::kDeg << " " << s.height_m << " " << a.roll / unit::kDeg
         << " " << a.pitch / unit::kDeg << " " << a.heading / unit::kDeg << "\n";
  }
  const std::string path = ::testing::TempDir() + "/recorded_trajectory.txt";
  std::ofstream(path) << text.str();
  NavigateOptions with_legs = o, recorded = o;
  with_legs.trajectory = legs;
  recorded.trajectory = load_trajectory(path, "--trajectory", o.budget.earth.latitude_rad, Mat3::Identity(), 1.0);
  EXPECT_TRUE(recorded.trajectory->recorded);
  const NavigationResult a = run_navigation(with_legs), b = run_navigation(recorded);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i)
    EXPECT_NEAR(b.points[i].horizontal_m, a.points[i].horizontal_m, 1e-6 * a.points[i].horizontal_m + 1e-9) << a.points[i].t_s;
  EXPECT_GT(a.points.back().horizontal_m, 0.0);
}

TEST(NavigationTrajectory, LegsFilesAreReadStrictly) {
  const std::string dir = ::testing::TempDir();
  auto load = [&](const std::string& text) {
    std::ofstream(dir + "/legs.json") << text;
    return load_trajectory(dir + "/legs.json", "--trajectory", 0.7, Mat3::Identity(), 1.0);
  };
  const Trajectory t = load(R"({"schema": "isu.trajectory/1", "heading": "90 deg",
      "legs": [{"duration": "2 min", "speed": "50 m/s"}, {"duration": "30 s", "heading": "0 deg"}]})");
  EXPECT_EQ(t.samples.back().t_s, 150.0);
  EXPECT_NEAR(t.samples[120].longitude_rad * wgs84_radii(0.7).east_m * std::cos(0.7), 50.0 * 120.0 / 2.0, 1.0);  // accelerating east
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {R"({"schema": "isu.trajectory/1", "legs": []})", "legs"},
           {R"({"schema": "isu.trajectory/1", "legs": [{"speed": "5 m/s"}]})", "duration"},
           {R"({"schema": "isu.trajectory/1", "legs": [{"duration": "1 min", "sped": "5 m/s"}]})", "sped"},
           {R"({"schema": "isu.trajectory/1", "legs": [{"duration": "1 min", "turn_rate": "1 deg/s", "heading": "0 deg"}]})", "heading"},
           {R"({"schema": "isu.trajectory/1", "legs": [{"duration": "-1 min"}]})", "duration"},
           {R"({"schema": "isu.trajectory/2", "legs": [{"duration": "1 min"}]})", "schema"}}) {
    try {
      load(text);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace isu
