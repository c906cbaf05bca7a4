#pragma once
// Simulated logs of a unit turned by hand between positions, for the table-less calibration's
// consistency tests (issue 28): a rest, then holds of 2-4 s at random orientations joined by turns of
// 1-2 s about random axes; hand tremor (small rotations and linear accelerations), white noise, a
// random-walk bias, the earth rate; channels in counts (rounded, with offsets) or SI.
//
// The truth follows the calibration's own model exactly (calibration/tableless_calibration.h): the body
// frame is the accelerometers' (a = T_a K_a (raw - b_a), T_a upper triangular), the gyros'
// w = T_g K_g (raw - b_g). Each turn keeps its axis fixed, with the rate profile
// (Theta/T)(1 - cos 2 pi t/T), so the true rotation is exactly exp(Theta a).
#include <array>
#include <cmath>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "imu_log/imu_log.h"

namespace isu_test {

using Vec3 = Eigen::Vector3d;

struct HandTurnedUnit {
  std::array<double, 9> accel{};  // a_yz, a_zy, a_zx, s_x, s_y, s_z, b_x, b_y, b_z (raw units)
  std::array<double, 9> gyro{};   // g_yz, g_zy, g_xz, g_zx, g_xy, g_yx, k_x, k_y, k_z
  Vec3 gyro_bias = Vec3::Zero();  // raw units
  bool counts = false;            // rounded to whole counts
  double accel_noise_m_s2 = 0.0;  // white, per sample
  double gyro_noise_rad_s = 0.0;  // white, per sample
  double accel_bias_walk = 0.0;   // m/s^2/sqrt(s)
  double gyro_bias_walk = 0.0;    // rad/s/sqrt(s)
  double tremor_rad = 0.0;        // rms of the hand's small rotations in a hold
  double tremor_m_s2 = 0.0;       // rms of its linear accelerations in a hold
  std::string accel_unit = "m/s^2", gyro_unit = "rad/s";
};

inline Eigen::Matrix3d accel_matrix(const std::array<double, 9>& p) {
  Eigen::Matrix3d T;
  T << 1, -p[0], p[1], 0, 1, -p[2], 0, 0, 1;
  return T * Vec3(p[3], p[4], p[5]).asDiagonal();
}
inline Eigen::Matrix3d gyro_matrix(const std::array<double, 9>& p) {
  Eigen::Matrix3d T;
  T << 1, -p[0], p[1], p[2], 1, -p[3], -p[4], p[5], 1;
  return T * Vec3(p[6], p[7], p[8]).asDiagonal();
}

// A consumer MEMS in 16-bit counts: 16 384 counts per g, 131 counts per deg/s, offsets of tens of counts.
inline HandTurnedUnit consumer_mems_counts() {
  HandTurnedUnit u;
  const double g = 9.80665, deg = 3.14159265358979323846 / 180.0;
  u.accel = {0.004, -0.008, 0.012, g / 16384 * 1.01, g / 16384 * 0.99, g / 16384 * 1.02, 120, -85, 240};
  u.gyro = {0.006, -0.004, 0.009, 0.003, -0.007, 0.005, deg / 131 * 1.02, deg / 131 * 0.985, deg / 131 * 1.01};
  u.gyro_bias = Vec3(-25, 14, 40);
  u.counts = true;
  u.accel_noise_m_s2 = 2.5e-3;
  u.gyro_noise_rad_s = 8.7e-4;  // 0.3 deg/sqrt(h) at 100 Hz
  u.accel_bias_walk = 2e-5;
  u.gyro_bias_walk = 2e-6;
  u.tremor_rad = 2e-5;
  u.tremor_m_s2 = 5e-3;
  u.accel_unit = u.gyro_unit = "counts";
  return u;
}

// An Xsens-like unit: counts about a 32 768 offset, 2.4e-3 m/s^2 and 2.1e-4 rad/s per count.
inline HandTurnedUnit xsens_like_counts() {
  HandTurnedUnit u;
  u.accel = {0.0034, -0.0092, 0.0214, 2.413e-3, 2.427e-3, 2.412e-3, 33124, 33275, 32364};
  u.gyro = {-0.0062, 0.001, 0.0077, 0.054, -0.025, -0.0024, 2.0926e-4, 2.0991e-4, 2.0947e-4};
  u.gyro_bias = Vec3(32777, 32460, 32512);
  u.counts = true;
  u.accel_noise_m_s2 = 8e-3;
  u.gyro_noise_rad_s = 1.5e-3;
  u.accel_bias_walk = 3e-5;
  u.gyro_bias_walk = 3e-6;
  u.tremor_rad = 3e-5;
  u.tremor_m_s2 = 5e-3;
  u.accel_unit = u.gyro_unit = "counts";
  return u;
}

// A tactical unit in SI: small misalignments and scale errors, low noise.
inline HandTurnedUnit tactical_si() {
  HandTurnedUnit u;
  u.accel = {2e-4, -3e-4, 1e-4, 1.0002, 0.9998, 1.0001, 0.002, -0.001, 0.003};
  u.gyro = {3e-4, -2e-4, 1e-4, 4e-4, -1e-4, 2e-4, 1.0003, 0.9996, 1.0002};
  u.gyro_bias = Vec3(5e-6, -3e-6, 8e-6);
  u.accel_noise_m_s2 = 3e-4;
  u.gyro_noise_rad_s = 4.4e-4;  // 0.15 deg/sqrt(h) at 100 Hz
  u.accel_bias_walk = 3e-6;
  u.gyro_bias_walk = 3e-7;
  u.tremor_rad = 1e-5;
  u.tremor_m_s2 = 1e-3;
  return u;
}

struct HandTurnedPlan {
  double rate_hz = 100.0;
  double rest_s = 35.0;
  int positions = 16;
  double hold_min_s = 2.0, hold_max_s = 4.0;
  double turn_min_s = 1.0, turn_max_s = 2.0;
  double gravity_m_s2 = 9.80665;
  double latitude_rad = 0.785;
  // Turns about random axes, or (axis_spread < 1) about axes near `preferred_axis` (body frame),
  // from a start whose body z axis is horizontal when `start_z_horizontal`: a log that leaves some
  // parameters weakly determined.
  Vec3 preferred_axis = Vec3::Zero();
  double axis_spread = 1.0;
  bool start_z_horizontal = false;
  // Turns about axes in the plane normal to this (body frame) when it is not zero: a log whose gyro
  // about that normal never turns.
  Vec3 turn_plane_normal = Vec3::Zero();
  bool earth_rate = true;  // the earth's rotation in the gyros
};

// Small rotations of a hold: three sinusoids per axis from 2 to 8 Hz, zero at the hold's start.
struct Tremor {
  std::array<std::array<double, 3>, 3> amp{}, freq{};
  Vec3 angle(double t) const {
    Vec3 a = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) a[k] += amp[std::size_t(k)][std::size_t(i)] * std::sin(2.0 * 3.14159265358979323846 * freq[std::size_t(k)][std::size_t(i)] * t);
    return a;
  }
  Vec3 rate(double t) const {
    Vec3 a = Vec3::Zero();
    const double w = 2.0 * 3.14159265358979323846;
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i)
        a[k] += amp[std::size_t(k)][std::size_t(i)] * w * freq[std::size_t(k)][std::size_t(i)] *
                std::cos(w * freq[std::size_t(k)][std::size_t(i)] * t);
    return a;
  }
};

inline Eigen::Matrix3d exp_so3(const Vec3& v) {
  const double th = v.norm();
  if (th < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(th, v / th).toRotationMatrix();
}

inline isu::ImuLog simulate_hand_turned_log(const HandTurnedUnit& u, const HandTurnedPlan& plan, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double pi = 3.14159265358979323846, dt = 1.0 / plan.rate_hz;
  const auto random_unit = [&] {
    Vec3 v(normal(rng), normal(rng), normal(rng));
    return Vec3(v.normalized());
  };
  // The segments: rest, then (turn, hold) per position.
  struct Segment {
    bool turn;
    double t0, t1;
    Vec3 axis;
    double angle;
    Tremor tremor;
  };
  const auto make_tremor = [&] {
    Tremor tr;
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t i = 0; i < 3; ++i) {
        tr.freq[k][i] = 2.0 + 6.0 * uniform(rng);
        tr.amp[k][i] = u.tremor_rad * std::sqrt(2.0 / 3.0) * normal(rng);
      }
    return tr;
  };
  std::vector<Segment> segs;
  double t = 0.0;
  segs.push_back({false, 0.0, plan.rest_s, Vec3::Zero(), 0.0, Tremor{}});  // the rest on a bench: no tremor
  t = plan.rest_s;
  for (int k = 0; k < plan.positions; ++k) {
    const double T = plan.turn_min_s + (plan.turn_max_s - plan.turn_min_s) * uniform(rng);
    Vec3 axis = plan.axis_spread >= 1.0 ? random_unit() : Vec3((plan.preferred_axis + plan.axis_spread * random_unit()).normalized());
    if (plan.turn_plane_normal.norm() > 0.0) {
      const Vec3 nrm = plan.turn_plane_normal.normalized();
      axis = (axis - axis.dot(nrm) * nrm).normalized();
    }
    segs.push_back({true, t, t + T, axis, (60.0 + 100.0 * uniform(rng)) * pi / 180.0, Tremor{}});
    t += T;
    const double H = plan.hold_min_s + (plan.hold_max_s - plan.hold_min_s) * uniform(rng);
    segs.push_back({false, t, t + H, Vec3::Zero(), 0.0, make_tremor()});
    t += H;
  }
  const std::size_t n = std::size_t(std::floor(t / dt));
  isu::ImuLog log;
  log.t_s.resize(n);
  log.gyro.resize(Eigen::Index(n), 3);
  log.accel.resize(Eigen::Index(n), 3);
  const Eigen::Matrix3d Mai = accel_matrix(u.accel).inverse(), Mgi = gyro_matrix(u.gyro).inverse();
  const Vec3 ba(u.accel[6], u.accel[7], u.accel[8]);
  const Vec3 gravity_up(0, 0, plan.gravity_m_s2);
  const double W = 7.292115e-5;
  const Vec3 earth_world =
      plan.earth_rate ? Vec3(W * Vec3(std::cos(plan.latitude_rad), 0.0, std::sin(plan.latitude_rad))) : Vec3::Zero();  // north, west, up
  // Body-to-world orientation at each segment's start.
  Eigen::Matrix3d R = plan.start_z_horizontal ? exp_so3(Vec3(pi / 2, 0, 0)) : exp_so3(random_unit() * pi * uniform(rng));
  std::size_t seg = 0;
  Eigen::Matrix3d R_seg = R;
  Vec3 accel_walk = Vec3::Zero(), gyro_walk = Vec3::Zero();
  Vec3 lin_state = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = double(i) * dt;
    while (seg + 1 < segs.size() && ti >= segs[seg].t1) {
      // Close the segment: its end orientation starts the next.
      const Segment& s = segs[seg];
      if (s.turn) R_seg = R_seg * exp_so3(s.axis * s.angle);
      else R_seg = R_seg * exp_so3(s.tremor.angle(s.t1 - s.t0));
      ++seg;
    }
    const Segment& s = segs[seg];
    const double tau = ti - s.t0;
    Eigen::Matrix3d Rb;
    Vec3 w_body;
    if (s.turn) {
      const double T = s.t1 - s.t0, x = tau / T;
      const double theta = s.angle * (x - std::sin(2.0 * pi * x) / (2.0 * pi));
      Rb = R_seg * exp_so3(s.axis * theta);
      w_body = s.axis * (s.angle / T) * (1.0 - std::cos(2.0 * pi * x));
    } else {
      Rb = R_seg * exp_so3(s.tremor.angle(tau));
      w_body = s.tremor.rate(tau);  // small angles: the rate of the rotation vector
    }
    // Linear tremor in holds: a first-order filtered noise (about 5 Hz).
    const double alpha = std::exp(-2.0 * pi * 5.0 * dt);
    for (int k = 0; k < 3; ++k) lin_state[k] = alpha * lin_state[k] + std::sqrt(1.0 - alpha * alpha) * u.tremor_m_s2 * normal(rng);
    const Vec3 f = Rb.transpose() * gravity_up + (s.turn ? Vec3::Zero() : lin_state);
    for (int k = 0; k < 3; ++k) {
      accel_walk[k] += u.accel_bias_walk * std::sqrt(dt) * normal(rng);
      gyro_walk[k] += u.gyro_bias_walk * std::sqrt(dt) * normal(rng);
    }
    Vec3 noise_a, noise_g;
    for (int k = 0; k < 3; ++k) {
      noise_a[k] = u.accel_noise_m_s2 * normal(rng);
      noise_g[k] = u.gyro_noise_rad_s * normal(rng);
    }
    Vec3 raw_a = Mai * (f + accel_walk + noise_a) + ba;
    Vec3 raw_g = Mgi * (w_body + Rb.transpose() * earth_world + gyro_walk + noise_g) + u.gyro_bias;
    if (u.counts) {
      raw_a = raw_a.array().round().matrix();
      raw_g = raw_g.array().round().matrix();
    }
    log.t_s[i] = ti;
    log.accel.row(Eigen::Index(i)) = raw_a.transpose();
    log.gyro.row(Eigen::Index(i)) = raw_g.transpose();
  }
  log.gyro_counts = log.accel_counts = u.counts;
  log.gyro_unit = u.gyro_unit;
  log.accel_unit = u.accel_unit;
  log.source = "simulated hand-turned log";
  return log;
}

}  // namespace isu_test
