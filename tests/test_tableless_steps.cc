// Two steps of the table-less calibration (calibration/tableless_solve.h) on logs made for them: the
// gyro fit's start in raw counts, and the hand's jitter at an interval's end.
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "calibration/tableless_solve.h"

namespace isu {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A log of one-second turns of `angle` about each of `axes` in turn (rate (angle)(1 - cos 2 pi t) on
// [0, 1] s), 100 Hz, in counts of `rad_per_count` with a bias of `bias_counts`, and the motions with
// the gravity directions before and after each turn.
struct Turns {
  ImuLog log;
  std::vector<DirectionMotion> motions;
};
Turns turns(const std::vector<Eigen::Vector3d>& axes, double angle, double rad_per_count, const Eigen::Vector3d& bias_counts) {
  Turns t;
  const int per_turn = 101;
  const std::size_t n = axes.size() * per_turn;
  t.log.t_s.resize(n);
  t.log.gyro.resize(Eigen::Index(n), 3);
  t.log.accel = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(Eigen::Index(n), 3);
  t.log.gyro_counts = t.log.accel_counts = true;
  Eigen::Vector3d u = Eigen::Vector3d::UnitZ();  // gravity in the body frame
  for (std::size_t k = 0; k < axes.size(); ++k)
    for (int i = 0; i < per_turn; ++i) {
      const std::size_t j = k * per_turn + std::size_t(i);
      const double s = i / double(per_turn - 1);
      t.log.t_s[j] = double(j) * 0.01;
      t.log.gyro.row(Eigen::Index(j)) = (axes[k] * angle * (1.0 - std::cos(2.0 * kPi * s)) / rad_per_count + bias_counts).transpose();
    }
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const Eigen::Vector3d after = Eigen::AngleAxisd(angle, axes[k]).toRotationMatrix().transpose() * u;
    t.motions.push_back({k * per_turn, k * per_turn + per_turn - 1, u, after});
    u = after;
  }
  return t;
}

TEST(GyroFitStart, FindsTheScaleOfACountsLogFromItsTurnsAcrossGravity) {
  const double rad_per_count = (kPi / 180.0) / 131.0;  // a consumer MEMS: 131 counts per deg/s
  const Eigen::Vector3d bias(12.0, -7.0, 3.0);
  const Turns t = turns({Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()},
                        kPi / 2.0, rad_per_count, bias);
  const std::array<double, 9> p = tableless::gyro_fit_start(t.log, t.motions, bias);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(p[std::size_t(k)], 0.0) << "no misalignment to start from";
  // One scale for the three axes, the true one to the integration's accuracy (the grid of factors
  // 0.5 .. 2 about the ratio keeps 1).
  EXPECT_EQ(p[6], p[7]);
  EXPECT_EQ(p[7], p[8]);
  EXPECT_NEAR(p[6] / rad_per_count, 1.0, 1e-3);
}

TEST(GyroFitStart, ALogInUnitsStartsFromUnitScales) {
  Turns t = turns({Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}, kPi / 2.0, 1.0, Eigen::Vector3d::Zero());
  t.log.gyro_counts = false;
  const std::array<double, 9> p = tableless::gyro_fit_start(t.log, t.motions, Eigen::Vector3d::Zero());
  EXPECT_EQ(p, (std::array<double, 9>{0, 0, 0, 0, 0, 0, 1, 1, 1}));
}

// A still interval of 3 s at 100 Hz whose gyros read white noise of one-sigma `sigma` rad/s and a wobble
// of amplitude `wobble` rad about x at 3 Hz in its first second.
ImuLog still_interval(double sigma, double wobble, unsigned seed) {
  ImuLog log;
  const int n = 300;
  log.t_s.resize(n);
  log.gyro.resize(n, 3);
  log.accel = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(n, 3);
  std::mt19937 rng(seed);
  std::normal_distribution<double> z;
  for (int i = 0; i < n; ++i) {
    log.t_s[std::size_t(i)] = 0.01 * i;
    const double t = 0.01 * i;
    const double w = t < 1.0 ? wobble * 2.0 * kPi * 3.0 * std::cos(2.0 * kPi * 3.0 * t) : 0.0;
    log.gyro.row(i) << w + sigma * z(rng), sigma * z(rng), sigma * z(rng);
  }
  return log;
}

TEST(EndJitterVariance, IsTheDetrendedWobbleAtTheIntervalsStartPerAxis) {
  StaticInterval v;
  v.begin = 0;
  v.end = 300;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const double A = 1e-3;  // rad
  const ImuLog log = still_interval(0.0, A, 1);
  // Three whole periods of A sin(6 pi t) on [0, 1]: variance A^2 / 2, less the straight line fitted to
  // it (cov(t, sin 6 pi t)^2 / var(t) = (1 / 6 pi)^2 * 12 of A^2), on one axis of three.
  const double expected = A * A * (0.5 - 1.0 / (3.0 * kPi * kPi)) / 3.0;
  const double start = tableless::end_jitter_variance(log, v, false, I, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero(), 0.01);
  EXPECT_NEAR(start / expected, 1.0, 0.01);
  // The interval's end is still: nothing there.
  EXPECT_LT(tableless::end_jitter_variance(log, v, true, I, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero(), 0.01), 1e-20);
}

TEST(EndJitterVariance, TheGyrosOwnWhiteNoiseIsNotTakenForJitter) {
  // White noise alone: what is left after its expected part comes off averages a small fraction of
  // that part (the difference is clipped at zero, so the average is not zero); a wobble of the noise's
  // own size stands well above it.
  StaticInterval v;
  v.begin = 0;
  v.end = 300;
  const double sigma = 0.01;  // rad/s per sample
  const Eigen::Matrix3d Q = sigma * sigma * Eigen::Matrix3d::Identity();
  const double white = sigma * sigma * 0.01 * 1.0 / 15.0;  // per axis over the one-second end
  double mean = 0.0;
  const int trials = 200;
  for (int s = 0; s < trials; ++s)
    mean += tableless::end_jitter_variance(still_interval(sigma, 0.0, unsigned(s + 10)), v, false, Eigen::Matrix3d::Identity(),
                                           Eigen::Vector3d::Zero(), Q, 0.01) / trials;
  EXPECT_LT(mean, 0.5 * white);
  const double wobble = std::sqrt(6.0 * white) * 3.0;  // A^2 / 6 = 9 times the white part
  double with = 0.0;
  for (int s = 0; s < trials; ++s)
    with += tableless::end_jitter_variance(still_interval(sigma, wobble, unsigned(s + 10)), v, false, Eigen::Matrix3d::Identity(),
                                           Eigen::Vector3d::Zero(), Q, 0.01) / trials;
  EXPECT_NEAR(with / (wobble * wobble * (0.5 - 1.0 / (3.0 * kPi * kPi)) / 3.0), 1.0, 0.1);
}

}  // namespace
}  // namespace isu
