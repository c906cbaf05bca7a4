#pragma once
/// \file
/// The coefficient terms of the Chart 6-1 instrument models, their names (as used
/// in JSON specs, --set and the flat parameter list "gyro1.bias"), groups, units.
#include <array>
#include <string>
#include <string_view>

#include "models/units.h"

namespace isu {

/// Gyro terms (Chart 6-1): R bias; scale factor (relative error of the pulse weight);
/// unbalance B_I B_O B_S; compliance C_II C_SS C_IS C_OS C_IO; dynamic coupling
/// Q_II Q_IS; misalignment of the input axis toward the spin and the output axis.
enum GyroTerm : int {
  kGyroBias,
  kGyroScaleFactor,
  kGyroUnbalanceI,
  kGyroUnbalanceO,
  kGyroUnbalanceS,
  kGyroComplianceII,
  kGyroComplianceSS,
  kGyroComplianceIS,
  kGyroComplianceOS,
  kGyroComplianceIO,
  kGyroDynamicII,
  kGyroDynamicIS,
  kGyroMisalignmentS,
  kGyroMisalignmentO,
  kGyroTermCount
};

/// Accelerometer terms: D0 bias, D1 scale factor (relative error), D2, D3, and the
/// misalignment of the input axis toward its two cross axes.
enum AccelTerm : int {
  kAccelBias,
  kAccelScaleFactor,
  kAccelSecondOrder,
  kAccelThirdOrder,
  kAccelMisalignment1,
  kAccelMisalignment2,
  kAccelTermCount
};

/// Gyro or accelerometer.
enum class InstrumentKind { kGyro, kAccelerometer };

/// What one coefficient term is: its names, dimension and display unit.
struct TermInfo {
  const char* name;          ///< fine name, e.g. "unbalance_I"
  const char* group;         ///< --set group, e.g. "unbalance"
  const char* symbol;        ///< source's symbol, e.g. "B_I"
  Dimension dimension;       ///< SI dimension of the coefficient
  const char* display_unit;  ///< unit used in outputs and in the flat parameter list
  double display_unit_si;    ///< SI value of one display unit
  const char* examples;      ///< units accepted, for error messages
};

/// The 14 gyro terms, in GyroTerm order.
const std::array<TermInfo, kGyroTermCount>& gyro_terms();
/// The 6 accelerometer terms, in AccelTerm order.
const std::array<TermInfo, kAccelTermCount>& accel_terms();
/// Term `term` of `kind`.
const TermInfo& term_info(InstrumentKind kind, int term);
/// kGyroTermCount or kAccelTermCount.
int term_count(InstrumentKind kind);
const char* kind_name(InstrumentKind kind);  ///< "gyro", "accelerometer"

/// The flat coefficient vector: gyros 1..3 (14 terms each), then accelerometers 1..3.
inline constexpr int kInstrumentsPerKind = 3;
inline constexpr int kCoefficientCount = kInstrumentsPerKind * (int(kGyroTermCount) + int(kAccelTermCount));  ///< 60: every coefficient of the six instruments.
/// The flat index of gyro `gyro` (0..2), term `term`.
inline constexpr int gyro_index(int gyro, int term) { return gyro * kGyroTermCount + term; }
/// The flat index of accelerometer `accel` (0..2), term `term`.
inline constexpr int accel_index(int accel, int term) {
  return kInstrumentsPerKind * kGyroTermCount + accel * kAccelTermCount + term;
}
/// "gyro1.bias", "accelerometer3.misalignment_2"
std::string coefficient_name(int flat_index);
/// The same, viewing a table built once (valid for the program's life): for hot paths.
std::string_view coefficient_name_view(int flat_index);
/// The term of a flat index.
const TermInfo& coefficient_info(int flat_index);
/// Index of a flat name, or -1.
int coefficient_index(std::string_view name);

}  // namespace isu
