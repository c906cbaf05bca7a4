// The one translation unit of the budget that differentiates: it instantiates the
// templated models and alignment computations with ceres::Jet.
#include "budget/sensitivity.h"

#include <Eigen/LU>
#include <ceres/jet.h>

#include "budget/component_estimate.h"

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
  const Vec3 a_true = T_true.transpose() * earth.gravity_earth();
  const Vec3 w_true = T_true.transpose() * earth.earth_rate_earth();
  const TrueReadouts truth = true_readouts(spec, a_true, w_true);
  std::array<J, kCoefficientCount> coef_error;
  for (int i = 0; i < kCoefficientCount; ++i) coef_error[std::size_t(i)] = J(0.0, i);
  std::array<J, 6> readout_error;
  for (int k = 0; k < 6; ++k) readout_error[std::size_t(k)] = J(0.0, kCoefficientCount + k);
  const Eigen::Matrix<J, 6, 1> x =
      component_errors_from_calibration<J>(spec, truth, a_true, w_true, earth, coef_error, readout_error);
  ComponentSensitivity out;
  for (int k = 0; k < 6; ++k) {
    out.J_x_dcoef.row(k) = x[k].v.head<kCoefficientCount>().transpose();
    out.J_x_dpulse_rate.row(k) = x[k].v.tail<6>().transpose();
  }
  return out;
}

}  // namespace isu
