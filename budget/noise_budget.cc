#include "budget/noise_budget.h"

#include <cmath>
#include <cstdio>

#include "budget/budget.h"
#include "caltime/noise_integral.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr const char* kRmsOfTheAverage = " (rms of the average)";

SizeDisplay display_sigma(double sigma_si, bool rate) {
  return rate ? SizeDisplay{sigma_si / unit::kDegPerHour, "deg/h", kRmsOfTheAverage, 0.0}
              : SizeDisplay{sigma_si / (1e-6 * unit::kStandardGravity), "ug", kRmsOfTheAverage, 0.0};
}

SizeDisplay display_angle(double sigma, const char* unit_text, double unit_si) { return {sigma / unit_si, unit_text, kRmsOfTheAverage, 0.0}; }

}  // namespace

NoiseVariances noise_variances(const BudgetRequest& req, double dt) {
  NoiseVariances v;
  const CaltimeSpectra& s = req.spectra;
  for (int k = 0; k < 6; ++k) {
    NoiseIntegralOptions o;
    if (s.sensor_dynamics) o.sensor_bandwidth_hz = k < 3 ? s.gyro_bandwidth_hz : s.accel_bandwidth_hz;
    const Spectrum own = instrument_noise(req.spec, s, k);
    v.sensor[std::size_t(k)] = own.empty() ? 0.0 : average_variance(own, dt, o);
  }
  // The laboratory's motion lies far below the sensors' bandwidths: its loop is taken as flat.
  v.tilt = average_variance(apply_bubble(s.angular_displacement, req.bubble), dt);
  v.tilt_rate = average_variance(s.angular_displacement.differentiated(), dt);
  v.vibration = average_variance(s.environment_acceleration, dt);
  return v;
}

std::vector<PropagationInput> noise_inputs(const BudgetRequest& req, const BudgetResult& r, const NoiseVariances& v) {
  std::vector<PropagationInput> in;
  if (r.method == Method::kMirror) return in;  // mirror alignment reads no inertial instrument
  const bool use_gyros = r.method != Method::kLevel;
  const auto& s = r.sensitivity;
  const Mat3& T = r.orientation.T_earth_from_body;
  // x per unit SI error of each sensor's output: the readout sensitivity per pulse/s, times the
  // pulses per unit (1 / pulse weight for a gyro, D1 for an accelerometer).
  Eigen::Matrix<double, 6, 6> J_x_dsensor;
  for (int k = 0; k < 6; ++k)
    J_x_dsensor.col(k) = r.components.J_x_dpulse_rate.col(k) *
                         (k < 3 ? 1.0 / req.spec.gyro_pulse_weight_rad : req.spec.accel_pulses_per_s_per_mps2);
  std::array<Vec3, 6> u;  // input axes, earth components
  for (int k = 0; k < 3; ++k) {
    u[std::size_t(k)] = T * req.spec.mounting.gyro[std::size_t(k)].input;
    u[std::size_t(k + 3)] = T * req.spec.mounting.accel[std::size_t(k)].input;
  }
  auto add = [&](std::string_view name, double sigma, const SizeDisplay& display, const Eigen::Matrix<double, 6, 1>& per_sensor) {
    PropagationInput p;
    p.name = name;
    p.size = sigma;
    p.display = display;
    const Eigen::Matrix<double, 6, 1> x = J_x_dsensor * per_sensor;
    p.J.head<9>() = s.J_dT_dx * x;
    p.J.tail<9>() = s.J_dTTt_dx * x;
    in.push_back(p);
  };
  for (int k = 0; k < 6; ++k) {
    const bool gyro = k < 3;
    if (gyro && !use_gyros) continue;
    const double sigma = std::sqrt(v.sensor[std::size_t(k)]);
    static const char* const names[6] = {"gyro1.noise", "gyro2.noise", "gyro3.noise",
                                         "accelerometer1.noise", "accelerometer2.noise", "accelerometer3.noise"};
    add(names[k], sigma, display_sigma(sigma, gyro), Eigen::Matrix<double, 6, 1>::Unit(k));
  }
  const Vec3 g = req.earth.gravity_earth(), w = req.earth.earth_rate_earth();
  static const char* const tilt_names[3] = {"", "laboratory.tilt_E", "laboratory.tilt_N"};
  static const char* const tilt_rate_names[3] = {"", "laboratory.tilt_rate_E", "laboratory.tilt_rate_N"};
  static const char* const vibration_names[3] = {"laboratory.vibration_U", "laboratory.vibration_E", "laboratory.vibration_N"};
  for (int a = 1; a <= 2; ++a) {  // tilt about east and north
    const Vec3 e = Vec3::Unit(a);
    Eigen::Matrix<double, 6, 1> tilt, rate;
    for (int k = 0; k < 6; ++k) {
      const bool gyro = k < 3;
      const Vec3& uk = u[std::size_t(k)];
      tilt[k] = gyro ? (use_gyros ? e.dot(uk.cross(w)) : 0.0) : e.dot(uk.cross(g));
      rate[k] = gyro && use_gyros ? uk.dot(e) : 0.0;
    }
    const double st = std::sqrt(v.tilt), sr = std::sqrt(v.tilt_rate);
    add(tilt_names[a], st, display_angle(st, "arcsec", unit::kArcsec), tilt);
    if (use_gyros) add(tilt_rate_names[a], sr, display_angle(sr, "deg/h", unit::kDegPerHour), rate);
  }
  for (int a = 0; a < 3; ++a) {  // vibration along up, east, north
    Eigen::Matrix<double, 6, 1> vib = Eigen::Matrix<double, 6, 1>::Zero();
    for (int k = 3; k < 6; ++k) vib[k] = u[std::size_t(k)][a];
    const double sv = std::sqrt(v.vibration);
    add(vibration_names[a], sv, display_sigma(sv, false), vib);
  }
  return in;
}

}  // namespace isu
