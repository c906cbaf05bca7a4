#pragma once
// The readout model of a calibration position (Chart 6-1 run forward): the gyro pulse count
// and the accelerometer string difference N2 - N1 that an instrument with coefficients c
// (SI) produces over a position's data time. Templated on the scalar, so that the same code
// generates readings (double) and is differentiated by the Ceres solve (ceres::Jet); no Ceres here.
// Turning positions are averaged over one turn by a 24-point rule (exact for the trigonometric
// polynomials of degree below 24 that the models produce), times the number of turns.
// The accelerometers sit at the centre of rotation (no centripetal acceleration).
#include <array>

#include "models/accelerometer_model.h"
#include "calibration/calibration_plan.h"
#include "models/gyro_model.h"
#include "models/instrument_spec.h"

namespace isu {

inline constexpr int kPointsPerTurn = 24;

// The environment of a position's samples, and its moments: the models are polynomials in the
// specific force and the rate (of degree 3 in a, 2 in w), so a position's averaged count needs
// only these sums, formed once per position in double instead of per sample in every residual
// evaluation (the solve differentiates each residual on every iteration).
struct PositionEnvironment {
  std::vector<Vec3> a_body, w_body;  // specific force and angular rate, one per sample (1 for static)
  double samples = 0.0;
  Vec3 a_sum = Vec3::Zero(), w_sum = Vec3::Zero();    // sum of a, of w
  Mat3 aa_sum = Mat3::Zero(), ww_sum = Mat3::Zero();  // sum of a a^t, of w w^t
  std::array<Mat3, 3> aaa_sum{Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};  // [i]: sum of a_i a a^t
};

inline void add_moments(PositionEnvironment& env) {
  env.samples = double(env.a_body.size());
  for (std::size_t j = 0; j < env.a_body.size(); ++j) {
    const Vec3& a = env.a_body[j];
    const Vec3& w = env.w_body[j];
    env.a_sum += a;
    env.w_sum += w;
    const Mat3 aa = a * a.transpose();
    env.aa_sum += aa;
    env.ww_sum += w * w.transpose();
    for (int i = 0; i < 3; ++i) env.aaa_sum[std::size_t(i)] += a[i] * aa;
  }
}

inline PositionEnvironment position_environment(const CalibrationPlan& plan, const PlanPosition& p) {
  PositionEnvironment env;
  const int n = p.rate_rad_s == 0.0 ? 1 : kPointsPerTurn;
  const double period = p.rate_rad_s == 0.0 ? 0.0 : 2.0 * 3.14159265358979323846 / std::abs(p.rate_rad_s);
  for (int j = 0; j < n; ++j) {
    const Mat3 T = p.orientation_at(period * j / n);
    env.a_body.push_back(T.transpose() * plan.earth.gravity_earth());
    env.w_body.push_back(T.transpose() * plan.earth.earth_rate_earth() + p.rate_rad_s * p.rotary_axis_body);
  }
  add_moments(env);
  return env;
}

namespace model_detail {

// v . x for a double vector and a vector of T; x^t M x.
template <typename T>
T dot(const Vec3& v, const Vec3T<T>& x) {
  return x[0] * v[0] + x[1] * v[1] + x[2] * v[2];
}
template <typename T>
T quadratic(const Mat3& M, const Vec3T<T>& x) {
  T sum = T(0.0);
  for (int i = 0; i < 3; ++i) sum += x[i] * dot<T>(M.row(i).transpose(), x);
  return sum;
}

}  // namespace model_detail

// gyro_pulse_rate averaged over the samples, times dt: the sum over samples of every term of
// Chart 6-1's model is the term's coefficient times a moment of the environment along the
// gyro's axes (the tests check it against the sample-by-sample sum).
template <typename T>
T predicted_gyro_pulses(const PositionEnvironment& env, const InstrumentSpec& inst, int k, const GyroCoefficients<T>& c,
                        double dt_s) {
  using model_detail::dot;
  using model_detail::quadratic;
  const GyroAxes& ax = inst.mounting.gyro[std::size_t(k)];
  const Vec3T<T> G = gyro_input_axis(ax, c);
  const Vec3 aa_I = env.aa_sum * ax.input, aa_S = env.aa_sum * ax.spin;
  const T sum = dot<T>(env.w_sum, G) + c[kGyroBias] * env.samples + c[kGyroUnbalanceI] * env.a_sum.dot(ax.input) +
                c[kGyroUnbalanceO] * env.a_sum.dot(ax.output) + c[kGyroUnbalanceS] * env.a_sum.dot(ax.spin) +
                c[kGyroComplianceII] * ax.input.dot(aa_I) + c[kGyroComplianceSS] * ax.spin.dot(aa_S) +
                c[kGyroComplianceIS] * ax.input.dot(aa_S) + c[kGyroComplianceOS] * ax.output.dot(aa_S) +
                c[kGyroComplianceIO] * ax.output.dot(aa_I) + c[kGyroDynamicII] * quadratic<T>(env.ww_sum, G) +
                c[kGyroDynamicIS] * dot<T>(env.ww_sum * ax.spin, G);
  return sum / (T(inst.gyro_pulse_weight_rad) * (T(1.0) + c[kGyroScaleFactor])) / T(env.samples) * T(dt_s);
}

// accel_pulse_rate averaged over the samples, times dt, by the moments of a along the
// accelerometer's (misaligned) input axis: sum x, sum x^2, sum x^3 with x = a . A.
template <typename T>
T predicted_accel_difference(const PositionEnvironment& env, const InstrumentSpec& inst, int k, const AccelCoefficients<T>& c,
                             double dt_s) {
  using model_detail::dot;
  using model_detail::quadratic;
  const Vec3T<T> A = accel_input_axis(inst.mounting.accel[std::size_t(k)], c);
  T x3 = T(0.0);
  for (int i = 0; i < 3; ++i) x3 += A[i] * quadratic<T>(env.aaa_sum[std::size_t(i)], A);
  const T y = dot<T>(env.a_sum, A) - c[kAccelBias] * env.samples + c[kAccelSecondOrder] * quadratic<T>(env.aa_sum, A) +
              c[kAccelThirdOrder] * x3;
  return T(inst.accel_pulses_per_s_per_mps2) * (T(1.0) + c[kAccelScaleFactor]) * y / T(env.samples) * T(dt_s);
}

}  // namespace isu
