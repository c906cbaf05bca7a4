// The one translation unit of the budget that differentiates: it instantiates the
// templated models and alignment computations with ceres::Jet.
#include "budget/sensitivity.h"

#include <Eigen/LU>
#include <ceres/jet.h>

#include "budget/component_estimate.h"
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

namespace {

constexpr int kAll = kCoefficientCount + 6;  // every coefficient, then the readouts (gyro 1..3, accelerometer 1..3)
using Derivative3 = Eigen::Matrix<double, 3, kAll>;

// A 3 x 3 system A x = f whose row k (and f_k) are Jets over block k's own entries alone, at
// columns col(k, t) for t < block of the 66. Returns x and fills dx = A^-1 (df - dA x), with
// `chained` added to df: the part of df through other estimates, already in the 66 columns.
template <typename Jet, typename ColumnOf>
Vec3 solve_differentiated(const std::array<Eigen::Matrix<Jet, 3, 1>, 3>& rows, const std::array<Jet, 3>& f, int block,
                          ColumnOf col, const Derivative3& chained, Derivative3& dx) {
  Mat3 A;
  Vec3 fv;
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 3; ++j) A(k, j) = rows[std::size_t(k)][j].a;
    fv[k] = f[std::size_t(k)].a;
  }
  const Eigen::PartialPivLU<Mat3> lu(A);
  const Vec3 x = lu.solve(fv);
  Derivative3 r = chained;
  for (int k = 0; k < 3; ++k) {
    auto own = f[std::size_t(k)].v.eval();
    for (int j = 0; j < 3; ++j) own -= x[j] * rows[std::size_t(k)][j].v;
    for (int t = 0; t < block; ++t) r(k, col(k, t)) += own[t];
  }
  dx.noalias() = lu.inverse() * r;
  return x;
}

}  // namespace

// Chart 6-1's preprocessing differentiated block by block. Each instrument's readout and its
// row of the 3 x 3 system depend only on that instrument's own terms (and readout), so each is
// differentiated with a narrow Jet over its own block, and the two 3 x 3 solves are carried by
// the chain rule: A a = f gives da = A^-1 (df - dA a). component_errors_from_calibration with a
// 66-wide Jet is the same derivative through the whole computation at once; the tests compare
// the two (to 1e-12), and this one is several times cheaper.
ComponentSensitivity component_sensitivity(const InstrumentSpec& spec, const Mat3& T_true, const Earth& earth) {
  const SensorErrorSensitivity s =
      sensor_error_sensitivity(spec, T_true.transpose() * earth.gravity_earth(), T_true.transpose() * earth.earth_rate_earth());
  ComponentSensitivity out;
  out.J_x_dcoef.topRows<3>() = s.force_per_coefficient / earth.gravity_m_s2;
  out.J_x_dcoef.bottomRows<3>() = s.rate_per_coefficient / earth.earth_rate_rad_s;
  out.J_x_dpulse_rate.topRows<3>() = s.force_per_pulse_rate / earth.gravity_m_s2;
  out.J_x_dpulse_rate.bottomRows<3>() = s.rate_per_pulse_rate / earth.earth_rate_rad_s;
  return out;
}

SensorErrorSensitivity sensor_error_sensitivity(const InstrumentSpec& spec, const Vec3& a_true, const Vec3& w_true) {
  constexpr int kNa = kAccelTermCount + 1;  // an accelerometer's terms and its readout
  constexpr int kNg = kGyroTermCount + 1;   // a gyro's terms and its readout
  using JA = ceres::Jet<double, kNa>;
  using JG = ceres::Jet<double, kNg + 4>;  // ... and the estimates a (3) and w.S (1) it reads
  constexpr int kA0 = kNg, kWS = kNg + 3;  // where a_est and w.S sit in a JG
  auto gyro_col = [](int k, int t) { return t < kGyroTermCount ? gyro_index(k, t) : kCoefficientCount + k; };
  auto accel_col = [](int k, int t) { return t < kAccelTermCount ? accel_index(k, t) : kCoefficientCount + 3 + k; };
  const Derivative3 none = Derivative3::Zero();

  const TrueReadouts truth = true_readouts(spec, a_true, w_true);

  // Accelerometers: rows of A and the specific forces along them, each over its own block.
  std::array<Eigen::Matrix<JA, 3, 1>, 3> A_row;
  std::array<JA, 3> fA;
  for (int k = 0; k < 3; ++k) {
    AccelCoefficients<JA> c;
    for (int t = 0; t < kAccelTermCount; ++t) c[t] = JA(spec.nominal[accel_index(k, t)], t);
    A_row[std::size_t(k)] = accel_input_axis(spec.mounting.accel[std::size_t(k)], c);
    fA[std::size_t(k)] = accel_specific_force_along_input(
        c, spec.accel_pulses_per_s_per_mps2, JA(truth.accel_pulse_rate[std::size_t(k)], kAccelTermCount));
  }
  Derivative3 Da;
  const Vec3 a_est = solve_differentiated(A_row, fA, kNa, accel_col, none, Da);

  // Gyros, first pass: rows of G and the raw rates, for the spin-axis rate of the Q_IS term.
  std::array<GyroCoefficients<JG>, 3> cg;
  std::array<JG, 3> pulses, raw;
  std::array<Eigen::Matrix<JG, 3, 1>, 3> G_row;
  for (int k = 0; k < 3; ++k) {
    auto& c = cg[std::size_t(k)];
    for (int t = 0; t < kGyroTermCount; ++t) c[t] = JG(spec.nominal[gyro_index(k, t)], t);
    pulses[std::size_t(k)] = JG(truth.gyro_pulse_rate[std::size_t(k)], kGyroTermCount);
    G_row[std::size_t(k)] = gyro_input_axis(spec.mounting.gyro[std::size_t(k)], c);
    raw[std::size_t(k)] = pulses[std::size_t(k)] * JG(spec.gyro_pulse_weight_rad) * (JG(1.0) + c[kGyroScaleFactor]) - c[kGyroBias];
  }
  Derivative3 Dw_raw;
  const Vec3 w_raw = solve_differentiated(G_row, raw, kNg, gyro_col, none, Dw_raw);

  // Second pass: each gyro's rate along its input axis from its own block, the estimated
  // specific force and its spin-axis rate (their derivatives chained in), then w = G^-1 wG.
  std::array<JG, 3> wG;
  Derivative3 chained;
  for (int k = 0; k < 3; ++k) {
    const auto& axes = spec.mounting.gyro[std::size_t(k)];
    Eigen::Matrix<JG, 3, 1> a;
    for (int j = 0; j < 3; ++j) a[j] = JG(a_est[j], kA0 + j);
    const JG wS(w_raw.dot(axes.spin), kWS);
    wG[std::size_t(k)] = gyro_rate_along_input(axes, cg[std::size_t(k)], spec.gyro_pulse_weight_rad, pulses[std::size_t(k)], a, wS);
    const auto& v = wG[std::size_t(k)].v;
    chained.row(k) = v.segment<3>(kA0).transpose() * Da + v[kWS] * (axes.spin.transpose() * Dw_raw);
  }
  Derivative3 Dw;
  solve_differentiated(G_row, wG, kNg, gyro_col, chained, Dw);

  SensorErrorSensitivity out;
  out.force_per_coefficient = Da.leftCols<kCoefficientCount>();
  out.rate_per_coefficient = Dw.leftCols<kCoefficientCount>();
  out.force_per_pulse_rate = Da.rightCols<6>();
  out.rate_per_pulse_rate = Dw.rightCols<6>();
  return out;
}

}  // namespace isu
