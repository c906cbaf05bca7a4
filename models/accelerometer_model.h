#pragma once
// Chart 6-1 accelerometer model, templated on the scalar.
//
// Indicated specific force along the input axis A (m/s^2), with x = a.A:
//   y = x - D0 + D2 x^2 + D3 x^3
// and the output is D1 y pulses per second with D1 = D1_nominal (1 + sf).
// The bias enters with the sign of the source's Chart 6-2, where the scale-factor
// error multiplies (g.A - D0); the source's nominal D0 is -0.1 g.
// The input axis is misaligned toward the two cross axes C1, C2:
// A = normalise(A0 + m1 C1 + m2 C2).
#include <Eigen/Core>

#include "models/instrument_terms.h"
#include "models/mounting.h"

namespace isu {

template <typename T>
using AccelCoefficients = Eigen::Matrix<T, kAccelTermCount, 1>;

template <typename T>
Eigen::Matrix<T, 3, 1> accel_input_axis(const AccelAxes& axes, const AccelCoefficients<T>& c) {
  using std::sqrt;
  Eigen::Matrix<T, 3, 1> a = axes.input.cast<T>() + c[kAccelMisalignment1] * axes.cross1.cast<T>() +
                             c[kAccelMisalignment2] * axes.cross2.cast<T>();
  return a / sqrt(a.squaredNorm());
}

template <typename T>
T accel_pulse_rate(const AccelAxes& axes, const AccelCoefficients<T>& c, double pulses_per_s_per_mps2,
                   const Eigen::Matrix<T, 3, 1>& a_body) {
  const T x = a_body.dot(accel_input_axis(axes, c));
  const T y = x - c[kAccelBias] + c[kAccelSecondOrder] * x * x + c[kAccelThirdOrder] * x * x * x;
  return T(pulses_per_s_per_mps2) * (T(1.0) + c[kAccelScaleFactor]) * y;
}

// Chart 6-1 preprocessing: the estimate of a.A from the pulse rate with the calibrated
// coefficients, inverting the nonlinearity by fixed-point iteration (the source's form,
// a.A = P/D1 + D0 - D2 (a.A)^2 - D3 (a.A)^3, iterated to convergence).
template <typename T>
T accel_specific_force_along_input(const AccelCoefficients<T>& c, double pulses_per_s_per_mps2, const T& pulse_rate) {
  const T y = pulse_rate / (T(pulses_per_s_per_mps2) * (T(1.0) + c[kAccelScaleFactor]));
  T x = y + c[kAccelBias];
  for (int i = 0; i < 6; ++i) x = y + c[kAccelBias] - c[kAccelSecondOrder] * x * x - c[kAccelThirdOrder] * x * x * x;
  return x;
}

}  // namespace isu
