#pragma once
/// \file
/// Where the instruments sit in the body frame: each gyro's input (G), spin (S) and
/// output (O) axes, each accelerometer's input axis (A) and the two cross axes its
/// misalignment angles tilt toward, all in body components.
///
/// The source's mounting, reconstructed from its error equations (docs/mounting.md):
///   gyro 1: I = B1, S = B2, O = B3
///   gyro 2: I = B2, S = B3, O = B1
///   gyro 3: I = B3, S = B2, O = -B1 (the source fixes O up to its sign; -B1 is right-handed)
///   accelerometer k: A = B_k, cross axes the other two body axes in increasing order.
#include <array>
#include <string>

#include "models/earth.h"

namespace isu {

/// One gyro's input, spin and output axes (body components, unit vectors).
struct GyroAxes {
  ///@{
  /// The input (I), spin (S) and output (O) axes.
  Vec3 input, spin, output;
  ///@}
};
/// One accelerometer's input axis and the two cross axes of its misalignments.
struct AccelAxes {
  ///@{
  /// The input axis (A) and the cross axes.
  Vec3 input, cross1, cross2;
  ///@}
};

/// How the six instruments sit in the body frame.
struct Mounting {
  std::array<GyroAxes, 3> gyro;  ///< Gyros 1..3.
  std::array<AccelAxes, 3> accel;  ///< Accelerometers 1..3.
};

/// The source's mounting (above).
Mounting source_mounting();

/// Each instrument's axes must be orthonormal (within 1e-6) and the three input axes
/// of each kind must span space (|det| >= 1e-3); throws InputError naming `field`.
void validate(const Mounting& m, const std::string& field);

}  // namespace isu
