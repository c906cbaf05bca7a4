#pragma once
// Chart 6-1 gyro model, templated on the scalar so that the same code gives values
// (double) and exact first-order sensitivities (ceres::Jet). No Ceres here.
//
// Indicated rate of gyro k (rad/s), with a the specific force (m/s^2) and w the
// angular velocity (rad/s), both in body components, and G, O, S the gyro's axes:
//   r = w.G + R + B_I (a.G) + B_O (a.O) + B_S (a.S)
//         + C_II (a.G)^2 + C_SS (a.S)^2 + C_IS (a.G)(a.S) + C_OS (a.O)(a.S) + C_IO (a.G)(a.O)
//         + Q_II (w.G)^2 + Q_IS (w.G)(w.S)
// The output is r / dtheta pulses per second with dtheta = dtheta_nominal (1 + sf).
// The input axis is misaligned toward the spin and the output axes by the angles
// G.S and G.O: G = normalise(I + (G.S) S + (G.O) O).
#include <Eigen/Core>

#include "models/instrument_terms.h"
#include "models/mounting.h"

namespace isu {

template <typename T>
using GyroCoefficients = Eigen::Matrix<T, kGyroTermCount, 1>;
template <typename T>
using Vec3T = Eigen::Matrix<T, 3, 1>;

template <typename T>
Vec3T<T> gyro_input_axis(const GyroAxes& axes, const GyroCoefficients<T>& c) {
  using std::sqrt;
  Vec3T<T> g = axes.input.cast<T>() + c[kGyroMisalignmentS] * axes.spin.cast<T>() +
               c[kGyroMisalignmentO] * axes.output.cast<T>();
  return g / sqrt(g.squaredNorm());
}

// The acceleration- and rate-dependent part of the indicated rate (everything but w.G,
// the bias and the scale factor), the part that the preprocessing subtracts.
template <typename T>
T gyro_sensitive_terms(const GyroAxes& axes, const GyroCoefficients<T>& c, const Vec3T<T>& a_body,
                       const T& w_dot_G, const T& w_dot_S) {
  const T aG = a_body.dot(axes.input.cast<T>());
  const T aO = a_body.dot(axes.output.cast<T>());
  const T aS = a_body.dot(axes.spin.cast<T>());
  return c[kGyroUnbalanceI] * aG + c[kGyroUnbalanceO] * aO + c[kGyroUnbalanceS] * aS +
         c[kGyroComplianceII] * aG * aG + c[kGyroComplianceSS] * aS * aS + c[kGyroComplianceIS] * aG * aS +
         c[kGyroComplianceOS] * aO * aS + c[kGyroComplianceIO] * aG * aO + c[kGyroDynamicII] * w_dot_G * w_dot_G +
         c[kGyroDynamicIS] * w_dot_G * w_dot_S;
}

// Pulses per second of a gyro with coefficients c in the environment (a, w).
template <typename T>
T gyro_pulse_rate(const GyroAxes& axes, const GyroCoefficients<T>& c, double pulse_weight_rad,
                  const Vec3T<T>& a_body, const Vec3T<T>& w_body) {
  const Vec3T<T> G = gyro_input_axis(axes, c);
  const T wG = w_body.dot(G);
  const T wS = w_body.dot(axes.spin.cast<T>());
  const T rate = wG + c[kGyroBias] + gyro_sensitive_terms(axes, c, a_body, wG, wS);
  return rate / (T(pulse_weight_rad) * (T(1.0) + c[kGyroScaleFactor]));
}

// Chart 6-1 preprocessing: the estimate of w.G from the pulse rate with the calibrated
// coefficients c, given the estimated specific force and the estimated w.S.
template <typename T>
T gyro_rate_along_input(const GyroAxes& axes, const GyroCoefficients<T>& c, double pulse_weight_rad,
                        const T& pulse_rate, const Vec3T<T>& a_body_est, const T& w_dot_S_est) {
  const T raw = pulse_rate * T(pulse_weight_rad) * (T(1.0) + c[kGyroScaleFactor]) - c[kGyroBias];
  // The dynamic terms are evaluated at the raw reading: exact to first order in Q.
  return raw - gyro_sensitive_terms(axes, c, a_body_est, raw, w_dot_S_est);
}

}  // namespace isu
