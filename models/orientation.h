#pragma once
/// \file
/// Orientations of the ISU body frame (B1, B2, B3) in the earth frame (U, E, N).
/// T = T^BE maps body components to earth components: v_earth = T * v_body,
/// so T(i, j) = E_i . B_j and the rows of T are U, E, N in body components.
///
/// The four nominal orientations of the source (Charts 3-2..3-5) are built from
/// their geometric definitions, so they hold at any latitude:
///   case1: B1 east, B2 north, B3 up.
///   case2: B1, B2, B3 at equal angles from up; B1 in the up-east plane.
///   case3: B1 east, B3 along earth rate W.
///   case4: case2 with (W, E, W x E) in the place of (U, E, N): B1, B2, B3 at
///          equal angles from earth rate; B1 in the earth-rate-east plane.
#include <string>

#include "models/earth.h"

namespace isu {

/// An orientation of the body in the earth frame, with its name.
struct Orientation {
  std::string name;  ///< "case1".."case4", or the name given.
  Mat3 T_earth_from_body = Mat3::Identity();  ///< T: v_earth = T v_body.
};

/// Case `case_number` (1..4) at `latitude_rad`.
Orientation nominal_case(int case_number, double latitude_rad);

/// How far a matrix may be from a rotation: the largest element of |T Tt - I|. Files give T to
/// seven significant digits; the engine's typed options are held to the same.
inline constexpr double kRotationTolerance = 1e-6;

/// "" when T is a rotation (finite, orthonormal within kRotationTolerance, determinant +1); else what
/// is wrong, with the defect or the determinant and what is allowed. The one check of every T, read
/// from a file or given to the engine (BudgetRequest, SimConfig).
std::string rotation_defect(const Mat3& T);

/// Checks orthonormality (|T Tt - I| <= 1e-6) and handedness (det T = +1);
/// throws InputError naming `field` otherwise.
Orientation orientation_from_matrix(const Mat3& T, const std::string& name, const std::string& field);

/// Unit quaternion (w, x, y, z), Hamilton convention, rotating body vectors into
/// earth vectors: v_earth = q v_body q*. |q| must be 1 within 1e-6.
Mat3 matrix_from_quaternion(double w, double x, double y, double z, const std::string& field);

/// Aerospace yaw/pitch/roll (Z-Y-X) of a body with B1 forward, B2 right, B3 down,
/// relative to local north-east-down; at zero angles B1 = N, B2 = E, B3 = down.
/// T = T_UEN_from_NED * Rz(yaw) * Ry(pitch) * Rx(roll).
Mat3 matrix_from_yaw_pitch_roll(double yaw_rad, double pitch_rad, double roll_rad);

/// One line on an orientation for a budget's header: "up B3, north B2", or the body components of
/// an earth axis that is no body axis.
std::string orientation_description(const Orientation& o);

/// "case1".."case4", "ypr=YAW,PITCH,ROLL" (degrees, or each with its angle unit), or a JSON file {"T": [[..],[..],[..]]}, {"yaw_pitch_roll_deg": [y, p, r]}
/// or {"quaternion": [w, x, y, z]}, with an optional "name".
Orientation parse_orientation_argument(const std::string& argument, double latitude_rad, const std::string& field = "orientation");
/// Each of `words` as parse_orientation_argument reads it; none, or "all" alone, is the four cases.
std::vector<Orientation> parse_orientation_arguments(const std::vector<std::string>& words, double latitude_rad,
                                                     const std::string& field = "orientation");

}  // namespace isu
