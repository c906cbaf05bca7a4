#pragma once
/// \file
/// Exact first-order sensitivities, by automatic differentiation (ceres::Jet) of the
/// real computations. Only sensitivity.cc includes Ceres.
///
/// Alignment (Charts 4-5..4-14): J_dT_dx (9 x n) and J_dTTt_dx = rows of dT * T^t, where
/// row 3i+j is element (i, j) of the 3x3 matrix (0-based, row-major) and the columns are
/// the inputs x of alignment_geometry.h (6 for level and gyrocompass, 4 for mirror).
///
/// Components (Chart 6-2): J_x_dcoef (6 x 60), the normalised component errors
/// x = [d(g.B_k)/g, d(w.B_k)/W] per unit error of each calibrated coefficient
/// (error = calibrated - true), and J_x_dpulse_rate (6 x 6), per pulse/s of readout
/// error of gyro 1..3 and accelerometer 1..3 (Chart 3-6).
#include <Eigen/Core>

#include "budget/alignment_geometry.h"
#include "models/instrument_spec.h"

namespace isu {

/// At most 6 inputs (level and gyrocompass; 4 for mirror): kept in place, no heap.
using Jacobian9 = Eigen::Matrix<double, 9, Eigen::Dynamic, Eigen::ColMajor, 9, 6>;

/// dT and dT T^t against the component errors x, at the nominal inputs.
struct AlignmentSensitivity {
  Mat3 T_computed = Mat3::Identity();  ///< T at the nominal inputs (equals the true T)
  Jacobian9 J_dT_dx;  ///< d(dT) / dx: 9 x n, row 3i+j is element (i, j).
  Jacobian9 J_dTTt_dx;  ///< d(dT T^t) / dx: 9 x n.
  Eigen::Matrix<double, 9, 1> J_dT_dalpha = Eigen::Matrix<double, 9, 1>::Zero();    ///< level only
  Eigen::Matrix<double, 9, 1> J_dTTt_dalpha = Eigen::Matrix<double, 9, 1>::Zero();  ///< level only
};

/// The alignment's sensitivities (automatic differentiation of the real computation).
AlignmentSensitivity alignment_sensitivity(const AlignmentGeometry& geo);

/// The component errors against each coefficient and readout error (Chart 6-2, Chart 3-6).
struct ComponentSensitivity {
  Eigen::Matrix<double, 6, kCoefficientCount> J_x_dcoef;  ///< x per unit (SI) error of each coefficient (6 x 60).
  Eigen::Matrix<double, 6, 6> J_x_dpulse_rate;  ///< x per pulse/s of readout error of gyro 1..3 and accelerometer 1..3 (6 x 6).
};

/// The errors of the estimated specific force and rate (body components, SI) per unit (SI) error of
/// each calibrated coefficient and per pulse/s of each instrument's readout error, for the instrument
/// in any environment: true specific force `a_body` (m/s^2) and rate `w_body` (rad/s). At rest these are
/// the component sensitivities times g and Omega; along a trajectory, the sensor errors a calibration
/// error makes there (isu navigate --trajectory).
struct SensorErrorSensitivity {
  Eigen::Matrix<double, 3, kCoefficientCount> force_per_coefficient;  ///< d(estimated f) / d(coefficient)
  Eigen::Matrix<double, 3, kCoefficientCount> rate_per_coefficient;   ///< d(estimated w) / d(coefficient)
  Eigen::Matrix<double, 3, 6> force_per_pulse_rate;                   ///< d(estimated f) / d(readout, pulse/s)
  Eigen::Matrix<double, 3, 6> rate_per_pulse_rate;                    ///< d(estimated w) / d(readout, pulse/s)
};
/// The sensitivities of `spec` in the environment (a_body, w_body).
SensorErrorSensitivity sensor_error_sensitivity(const InstrumentSpec& spec, const Vec3& a_body, const Vec3& w_body);

/// The component sensitivities of `spec` at orientation `T_true` and `earth`.
ComponentSensitivity component_sensitivity(const InstrumentSpec& spec, const Mat3& T_true, const Earth& earth);

}  // namespace isu
