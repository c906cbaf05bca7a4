#pragma once
/// \file
/// The four-axis test table of the source's laboratory (glossary: theta1 trunnion, theta2
/// rotary, theta3 outer, theta4 inner), as isu models it:
///   T_earth_from_body = R_N(trunnion) R_U(rotary) R_E(outer) R_N(inner) T_mount
/// R_a(x) a right-handed rotation by x about the earth axis a (U, E, N), applied in this order
/// from the body outward, and T_mount the body on the inner gimbal at all angles zero (by default
/// Case 1: B1 east, B2 north, B3 up). Turning about the rotary axis at rate w adds w t to the
/// rotary angle; the body's angular velocity relative to the earth is then constant in body
/// components: w (R_E(outer) R_N(inner) T_mount)^t U.
#include "models/earth.h"

namespace isu {

/// The four gimbal angles of the test table (rad).
struct TableAngles {
  ///@{
  /// theta1 trunnion, theta2 rotary, theta3 outer, theta4 inner.
  double trunnion_rad = 0.0, rotary_rad = 0.0, outer_rad = 0.0, inner_rad = 0.0;
  ///@}
};

/// The right-handed rotation by `angle_rad` about `axis_earth` (a unit vector).
Mat3 rotation_about(const Vec3& axis_earth, double angle_rad);
/// T_earth_from_body at the table angles `a` with the body mounted as `T_mount`.
Mat3 table_orientation(const TableAngles& a, const Mat3& T_mount);
/// Body components of the rotary axis (the direction of the table rate).
Vec3 rotary_axis_body(const TableAngles& a, const Mat3& T_mount);

}  // namespace isu
