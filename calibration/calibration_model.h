#pragma once
// The readout model of a calibration position (Chart 6-1 run forward): the gyro pulse count
// and the accelerometer string difference N2 - N1 that an instrument with coefficients c
// (SI) produces over a position's data time. Templated on the scalar, so that the same code
// generates readings (double) and is differentiated by the Ceres solve (ceres::Jet); no Ceres here.
// Turning positions are averaged over one turn by a 24-point rule (exact for the trigonometric
// polynomials of degree below 24 that the models produce), times the number of turns.
// The accelerometers sit at the centre of rotation (no centripetal acceleration).
#include "models/accelerometer_model.h"
#include "calibration/calibration_plan.h"
#include "models/gyro_model.h"
#include "models/instrument_spec.h"

namespace isu {

inline constexpr int kPointsPerTurn = 24;

struct PositionEnvironment {
  std::vector<Vec3> a_body, w_body;  // specific force and angular rate, one per sample (1 for static)
};

inline PositionEnvironment position_environment(const CalibrationPlan& plan, const PlanPosition& p) {
  PositionEnvironment env;
  const int n = p.rate_rad_s == 0.0 ? 1 : kPointsPerTurn;
  const double period = p.rate_rad_s == 0.0 ? 0.0 : 2.0 * 3.14159265358979323846 / std::abs(p.rate_rad_s);
  for (int j = 0; j < n; ++j) {
    const Mat3 T = p.orientation_at(period * j / n);
    env.a_body.push_back(T.transpose() * plan.earth.gravity_earth());
    env.w_body.push_back(T.transpose() * plan.earth.earth_rate_earth() + p.rate_rad_s * p.rotary_axis_body);
  }
  return env;
}

template <typename T>
T predicted_gyro_pulses(const PositionEnvironment& env, const InstrumentSpec& inst, int k, const GyroCoefficients<T>& c,
                        double dt_s) {
  T sum = T(0.0);
  for (std::size_t j = 0; j < env.a_body.size(); ++j)
    sum += gyro_pulse_rate<T>(inst.mounting.gyro[std::size_t(k)], c, inst.gyro_pulse_weight_rad, env.a_body[j].cast<T>(),
                              env.w_body[j].cast<T>());
  return sum / T(double(env.a_body.size())) * T(dt_s);
}

template <typename T>
T predicted_accel_difference(const PositionEnvironment& env, const InstrumentSpec& inst, int k, const AccelCoefficients<T>& c,
                             double dt_s) {
  T sum = T(0.0);
  for (const Vec3& a : env.a_body)
    sum += accel_pulse_rate<T>(inst.mounting.accel[std::size_t(k)], c, inst.accel_pulses_per_s_per_mps2, a.cast<T>());
  return sum / T(double(env.a_body.size())) * T(dt_s);
}

}  // namespace isu
