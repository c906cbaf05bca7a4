#pragma once
/// \file
/// Chart 4-3 / 4-4 measures of alignment error, from dT T^t (to first order antisymmetric):
///   |U x U'|^2 = (dTTt)12^2 + (dTTt)13^2
///   |E x E'|^2 = (dTTt)21^2 + (dTTt)23^2
///   |N x N'|^2 = (dTTt)31^2 + (dTTt)32^2
///   (total rotation angle)^2 = (dTTt)12^2 + (dTTt)13^2 + (dTTt)23^2
/// (1-based indices as in the source; the code is 0-based). Applied to per-element
/// one-sigmas these give rms values; applied to per-element bounds, upper bounds.
#include "models/earth.h"

namespace isu {

/// The cone angles of an alignment error: the rotations that move up, east and north (rad).
struct ConeAngles {
  ///@{
  /// About up, east and north (rad).
  double up = 0.0, east = 0.0, north = 0.0;
  ///@}
};

/// The cone angles of dT T^t (linearised: the root sums of squares of its off-diagonal pairs).
ConeAngles cone_angles(const Mat3& dTTt);
/// The total rotation angle of dT T^t (linearised, rad).
double total_rotation(const Mat3& dTTt);

/// Exact angle of the rotation between the true and the computed earth frame,
/// R = T_computed T_true^t (computed orthonormal T), by the robust atan2 form.
/// For a non-orthonormal T_computed (surveyed-|g| aids), R is first orthonormalised.
double exact_rotation_angle(const Mat3& T_true, const Mat3& T_computed);
/// Exact cone angle between axis i of the true and of the computed earth frame.
double exact_cone_angle(const Mat3& T_true, const Mat3& T_computed, int axis);

}  // namespace isu
