#pragma once
// Chart 6-1 preprocessing as a computation: the true readouts of every instrument (from
// the true coefficients, in the true environment), then the estimates of g.B_k and w.B_k
// from those readouts with the calibrated coefficients. Templated on the scalar: with
// double it gives exact component errors (for Monte Carlo and tests); with a 66-wide
// ceres::Jet it is the reference that the tests hold sensitivity.cc's block-by-block
// Chart 6-2 sensitivities to. No Ceres here.
//
// Returns x = [(g_est - g_true).B_k / g, (w_est - w_true).B_k / W] for k = 1..3.
#include <array>

#include <Eigen/Core>
#include <Eigen/LU>

#include "models/accelerometer_model.h"
#include "models/earth.h"
#include "models/gyro_model.h"
#include "models/instrument_spec.h"

namespace isu {

struct TrueReadouts {
  std::array<double, 3> gyro_pulse_rate{};   // pulses/s
  std::array<double, 3> accel_pulse_rate{};  // pulses/s
};

inline TrueReadouts true_readouts(const InstrumentSpec& spec, const Vec3& a_body, const Vec3& w_body) {
  TrueReadouts r;
  for (int k = 0; k < 3; ++k) {
    const GyroCoefficients<double> cg = spec.nominal.segment<kGyroTermCount>(gyro_index(k, 0));
    r.gyro_pulse_rate[std::size_t(k)] =
        gyro_pulse_rate<double>(spec.mounting.gyro[std::size_t(k)], cg, spec.gyro_pulse_weight_rad, a_body, w_body);
    const AccelCoefficients<double> ca = spec.nominal.segment<kAccelTermCount>(accel_index(k, 0));
    r.accel_pulse_rate[std::size_t(k)] =
        accel_pulse_rate<double>(spec.mounting.accel[std::size_t(k)], ca, spec.accel_pulses_per_s_per_mps2, a_body);
  }
  return r;
}

// `coef_error` (size kCoefficientCount) is calibrated - true; `readout_error` (size 6) is
// the pulse-rate error of gyro 1..3 and accelerometer 1..3 (pulses/s).
template <typename T, typename CoefVector, typename ReadoutVector>
Eigen::Matrix<T, 6, 1> component_errors_from_calibration(const InstrumentSpec& spec, const TrueReadouts& truth,
                                                         const Vec3& a_true, const Vec3& w_true, const Earth& earth,
                                                         const CoefVector& coef_error,
                                                         const ReadoutVector& readout_error) {
  using V = Eigen::Matrix<T, 3, 1>;
  auto calibrated = [&](int flat) { return T(spec.nominal[flat]) + coef_error[flat]; };

  Eigen::Matrix<T, 3, 3> A_rows;
  V aA;
  for (int k = 0; k < 3; ++k) {
    AccelCoefficients<T> c;
    for (int t = 0; t < kAccelTermCount; ++t) c[t] = calibrated(accel_index(k, t));
    A_rows.row(k) = accel_input_axis(spec.mounting.accel[std::size_t(k)], c).transpose();
    aA[k] = accel_specific_force_along_input(c, spec.accel_pulses_per_s_per_mps2,
                                             T(truth.accel_pulse_rate[std::size_t(k)]) + readout_error[3 + k]);
  }
  const V a_est = A_rows.lu().solve(aA);

  Eigen::Matrix<T, 3, 3> G_rows;
  std::array<GyroCoefficients<T>, 3> cg;
  V raw;
  std::array<T, 3> pulses;
  for (int k = 0; k < 3; ++k) {
    auto& c = cg[std::size_t(k)];
    for (int t = 0; t < kGyroTermCount; ++t) c[t] = calibrated(gyro_index(k, t));
    G_rows.row(k) = gyro_input_axis(spec.mounting.gyro[std::size_t(k)], c).transpose();
    pulses[std::size_t(k)] = T(truth.gyro_pulse_rate[std::size_t(k)]) + readout_error[k];
    raw[k] = pulses[std::size_t(k)] * T(spec.gyro_pulse_weight_rad) * (T(1.0) + c[kGyroScaleFactor]) - c[kGyroBias];
  }
  const auto G_lu = G_rows.lu();
  const V w_raw = G_lu.solve(raw);  // a first pass, for the spin-axis rate of the Q_IS term
  V wG;
  for (int k = 0; k < 3; ++k) {
    const auto& axes = spec.mounting.gyro[std::size_t(k)];
    const T wS = w_raw.dot(axes.spin.cast<T>());
    wG[k] = gyro_rate_along_input(axes, cg[std::size_t(k)], spec.gyro_pulse_weight_rad, pulses[std::size_t(k)], a_est, wS);
  }
  const V w_est = G_lu.solve(wG);

  Eigen::Matrix<T, 6, 1> x;
  for (int k = 0; k < 3; ++k) {
    x[k] = (a_est[k] - T(a_true[k])) / T(earth.gravity_m_s2);
    x[k + 3] = (w_est[k] - T(w_true[k])) / T(earth.earth_rate_rad_s);
  }
  return x;
}

}  // namespace isu
