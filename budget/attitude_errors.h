#pragma once
/// \file
/// Roll, pitch and heading errors of an alignment (issue 29), beside the up/east/north cone
/// angles: the attitude as aerospace yaw (heading), pitch and roll (Z-Y-X) of a body with B1
/// forward and B3 down relative to north-east-down (models/orientation.h's yaw_pitch_roll), and the
/// first-order change of the three angles that the computed frame's error dT·Tᵀ makes:
///   [φ_UEN×] = dT·Tᵀ (its elements 12, 13, 23), φ_NED = P φ_UEN,
///   φ_NED = δroll·Rz(ψ)Ry(θ)x + δpitch·Rz(ψ)y + δheading·z,  so  (δroll, δpitch, δheading) = A⁻¹ φ_NED.
/// A is singular at pitch ±90 deg (B1 vertical): there roll and heading are not separate angles.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "budget/propagation.h"
#include "models/earth.h"

namespace isu {

/// Roll, pitch and heading errors (rad).
struct AttitudeAngles {
  ///@{
  /// rad
  double roll = 0.0, pitch = 0.0, heading = 0.0;
  ///@}
};

/// The orientation's own angles (rad).
AttitudeAngles attitude_angles(const Mat3& T_earth_from_body);

/// The linear map from (dT·Tᵀ)_12, _13, _23 (1-based) to (δroll, δpitch, δheading); nullopt where the
/// pitch is within 1e-6 of ±90 deg.
std::optional<Eigen::Matrix3d> attitude_error_map(const Mat3& T_earth_from_body);

/// The one-sigma (with the inputs' covariance; empty: independent inputs of one-sigma `size`) and the
/// worst case (Σ |∂angle/∂input| bound) of the three angles' errors.
AttitudeAngles attitude_one_sigma(const std::vector<PropagationInput>& inputs, const Eigen::MatrixXd& covariance, const Eigen::Matrix3d& map);
/// The worst case of the three angles' errors.
AttitudeAngles attitude_worst_case(const std::vector<PropagationInput>& inputs, const Eigen::Matrix3d& map);

}  // namespace isu
