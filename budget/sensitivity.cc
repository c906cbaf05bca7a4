// The one translation unit of the budget that differentiates: it instantiates the
// templated models and alignment computations with ceres::Jet.
#include "budget/sensitivity.h"

#include <Eigen/LU>
#include <ceres/jet.h>

#include "models/accelerometer_model.h"
#include "models/gyro_model.h"

namespace isu {

AlignmentSensitivity alignment_sensitivity(const AlignmentGeometry& geo) {
  using J = ceres::Jet<double, 7>;  // 6 inputs (or 4 for mirror) + the level mirror azimuth
  const int n = geo.input_count();
  std::array<J, 6> x;
  for (int k = 0; k < 6; ++k) x[std::size_t(k)] = k < n ? J(0.0, k) : J(0.0);
  const J dalpha = geo.method == Method::kLevel ? J(0.0, 6) : J(0.0);
  const Eigen::Matrix<J, 3, 3> Tj = perturbed_alignment<J>(geo, x.data(), dalpha);

  AlignmentSensitivity s;
  s.J_dT_dx.setZero(9, n);
  s.J_dTTt_dx.setZero(9, n);
  Eigen::Matrix<double, 9, 7> dT;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      s.T_computed(i, j) = Tj(i, j).a;
      dT.row(3 * i + j) = Tj(i, j).v.transpose();
    }
  // dT * T^t, column by column of the inputs: (dT T^t)(i, j) = sum_m dT(i, m) T(j, m).
  Eigen::Matrix<double, 9, 7> dTTt;
  for (int c = 0; c < 7; ++c) {
    Mat3 d;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) d(i, j) = dT(3 * i + j, c);
    const Mat3 r = d * geo.T_true.transpose();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) dTTt(3 * i + j, c) = r(i, j);
  }
  s.J_dT_dx = dT.leftCols(n);
  s.J_dTTt_dx = dTTt.leftCols(n);
  s.J_dT_dalpha = dT.col(6);
  s.J_dTTt_dalpha = dTTt.col(6);
  return s;
}

ComponentSensitivity component_sensitivity(const InstrumentSpec& spec, const Mat3& T_true, const Earth& earth) {
  constexpr int kN = kCoefficientCount + 6;
  using J = ceres::Jet<double, kN>;
  using V = Eigen::Matrix<J, 3, 1>;
  const Vec3 a_true = T_true.transpose() * earth.gravity_earth();
  const Vec3 w_true = T_true.transpose() * earth.earth_rate_earth();

  // True readouts, from the true (nominal) coefficients.
  std::array<double, 3> gyro_rate{}, accel_rate{};
  for (int k = 0; k < 3; ++k) {
    GyroCoefficients<double> cg = spec.nominal.segment<kGyroTermCount>(gyro_index(k, 0));
    gyro_rate[std::size_t(k)] = gyro_pulse_rate<double>(spec.mounting.gyro[std::size_t(k)], cg,
                                                        spec.gyro_pulse_weight_rad, a_true, w_true);
    AccelCoefficients<double> ca = spec.nominal.segment<kAccelTermCount>(accel_index(k, 0));
    accel_rate[std::size_t(k)] =
        accel_pulse_rate<double>(spec.mounting.accel[std::size_t(k)], ca, spec.accel_pulses_per_s_per_mps2, a_true);
  }

  // Calibrated coefficients = true + infinitesimal error; readouts + infinitesimal error.
  auto calibrated = [&](int flat) { return J(spec.nominal[flat], flat); };
  auto readout = [&](double value, int slot) { return J(value, kCoefficientCount + slot); };

  // Accelerometers: a.A_k estimates, then body components through the calibrated axes.
  Eigen::Matrix<J, 3, 3> A_rows;
  V aA;
  for (int k = 0; k < 3; ++k) {
    AccelCoefficients<J> c;
    for (int t = 0; t < kAccelTermCount; ++t) c[t] = calibrated(accel_index(k, t));
    A_rows.row(k) = accel_input_axis(spec.mounting.accel[std::size_t(k)], c).transpose();
    aA[k] = accel_specific_force_along_input(c, spec.accel_pulses_per_s_per_mps2, readout(accel_rate[std::size_t(k)], 3 + k));
  }
  const V a_est = A_rows.lu().solve(aA);

  // Gyros: a first pass without the spin-axis rate for w.S, then the full preprocessing.
  Eigen::Matrix<J, 3, 3> G_rows;
  std::array<GyroCoefficients<J>, 3> cg;
  V raw;
  for (int k = 0; k < 3; ++k) {
    for (int t = 0; t < kGyroTermCount; ++t) cg[std::size_t(k)][t] = calibrated(gyro_index(k, t));
    G_rows.row(k) = gyro_input_axis(spec.mounting.gyro[std::size_t(k)], cg[std::size_t(k)]).transpose();
    raw[k] = readout(gyro_rate[std::size_t(k)], k) * J(spec.gyro_pulse_weight_rad) *
                 (J(1.0) + cg[std::size_t(k)][kGyroScaleFactor]) -
             cg[std::size_t(k)][kGyroBias];
  }
  const auto G_lu = G_rows.lu();
  const V w_raw = G_lu.solve(raw);
  V wG;
  for (int k = 0; k < 3; ++k) {
    const auto& axes = spec.mounting.gyro[std::size_t(k)];
    const J wS = w_raw.dot(axes.spin.cast<J>());
    wG[k] = gyro_rate_along_input(axes, cg[std::size_t(k)], spec.gyro_pulse_weight_rad,
                                  readout(gyro_rate[std::size_t(k)], k), a_est, wS);
  }
  const V w_est = G_lu.solve(wG);

  ComponentSensitivity out;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Matrix<double, kN, 1> dg = a_est[k].v / earth.gravity_m_s2;
    const Eigen::Matrix<double, kN, 1> dw = w_est[k].v / earth.earth_rate_rad_s;
    out.J_x_dcoef.row(k) = dg.head<kCoefficientCount>().transpose();
    out.J_x_dcoef.row(k + 3) = dw.head<kCoefficientCount>().transpose();
    out.J_x_dpulse_rate.row(k) = dg.tail<6>().transpose();
    out.J_x_dpulse_rate.row(k + 3) = dw.tail<6>().transpose();
  }
  return out;
}

}  // namespace isu
