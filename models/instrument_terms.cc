#include "models/instrument_terms.h"

#include <vector>

namespace isu {

const std::array<TermInfo, kGyroTermCount>& gyro_terms() {
  static const std::array<TermInfo, kGyroTermCount> t = {{
      {"bias", "bias", "R", dim::kAngularRate, "deg/h", unit::kDegPerHour, "deg/h, rad/s"},
      {"scale_factor", "scale_factor", "d(1/dtheta)/(1/dtheta)", dim::kNone, "1", 1.0, "1e-4, 100 ppm"},
      {"unbalance_I", "unbalance", "B_I", dim::kRatePerAccel, "deg/h/g", unit::kDegPerHour / unit::kStandardGravity, "deg/h/g"},
      {"unbalance_O", "unbalance", "B_O", dim::kRatePerAccel, "deg/h/g", unit::kDegPerHour / unit::kStandardGravity, "deg/h/g"},
      {"unbalance_S", "unbalance", "B_S", dim::kRatePerAccel, "deg/h/g", unit::kDegPerHour / unit::kStandardGravity, "deg/h/g"},
      {"compliance_II", "compliance", "C_II", dim::kRatePerAccel2, "deg/h/g^2", unit::kDegPerHour / (unit::kStandardGravity * unit::kStandardGravity), "deg/h/g^2"},
      {"compliance_SS", "compliance", "C_SS", dim::kRatePerAccel2, "deg/h/g^2", unit::kDegPerHour / (unit::kStandardGravity * unit::kStandardGravity), "deg/h/g^2"},
      {"compliance_IS", "compliance", "C_IS", dim::kRatePerAccel2, "deg/h/g^2", unit::kDegPerHour / (unit::kStandardGravity * unit::kStandardGravity), "deg/h/g^2"},
      {"compliance_OS", "compliance", "C_OS", dim::kRatePerAccel2, "deg/h/g^2", unit::kDegPerHour / (unit::kStandardGravity * unit::kStandardGravity), "deg/h/g^2"},
      {"compliance_IO", "compliance", "C_IO", dim::kRatePerAccel2, "deg/h/g^2", unit::kDegPerHour / (unit::kStandardGravity * unit::kStandardGravity), "deg/h/g^2"},
      {"dynamic_II", "dynamic", "Q_II", dim::kPerRate, "1/(deg/h)", 1.0 / unit::kDegPerHour, "1/(deg/h), s/rad"},
      {"dynamic_IS", "dynamic", "Q_IS", dim::kPerRate, "1/(deg/h)", 1.0 / unit::kDegPerHour, "1/(deg/h), s/rad"},
      {"misalignment_S", "misalignment", "G.S", dim::kAngle, "rad", 1.0, "rad, arcsec, urad"},
      {"misalignment_O", "misalignment", "G.O", dim::kAngle, "rad", 1.0, "rad, arcsec, urad"},
  }};
  return t;
}

const std::array<TermInfo, kAccelTermCount>& accel_terms() {
  static const std::array<TermInfo, kAccelTermCount> t = {{
      {"bias", "bias", "D0", dim::kAcceleration, "g", unit::kStandardGravity, "g, ug, m/s^2"},
      {"scale_factor", "scale_factor", "dD1/D1", dim::kNone, "1", 1.0, "1e-5, 10 ppm"},
      {"second_order", "second_order", "D2", dim::kPerAccel, "g/g^2", 1.0 / unit::kStandardGravity, "g/g^2, ug/g^2"},
      {"third_order", "third_order", "D3", dim::kPerAccel2, "g/g^3", 1.0 / (unit::kStandardGravity * unit::kStandardGravity), "g/g^3, ug/g^3"},
      {"misalignment_1", "misalignment", "A.C1", dim::kAngle, "rad", 1.0, "rad, arcsec, urad"},
      {"misalignment_2", "misalignment", "A.C2", dim::kAngle, "rad", 1.0, "rad, arcsec, urad"},
  }};
  return t;
}

const TermInfo& term_info(InstrumentKind kind, int term) {
  return kind == InstrumentKind::kGyro ? gyro_terms()[std::size_t(term)] : accel_terms()[std::size_t(term)];
}

int term_count(InstrumentKind kind) { return kind == InstrumentKind::kGyro ? int(kGyroTermCount) : int(kAccelTermCount); }

const char* kind_name(InstrumentKind kind) { return kind == InstrumentKind::kGyro ? "gyro" : "accelerometer"; }

namespace {
struct Split {
  InstrumentKind kind;
  int instrument;
  int term;
};
Split split(int flat) {
  const int gyro_block = kInstrumentsPerKind * kGyroTermCount;
  if (flat < gyro_block) return {InstrumentKind::kGyro, flat / kGyroTermCount, flat % kGyroTermCount};
  const int a = flat - gyro_block;
  return {InstrumentKind::kAccelerometer, a / kAccelTermCount, a % kAccelTermCount};
}
}  // namespace

std::string coefficient_name(int flat_index) {
  const Split s = split(flat_index);
  return std::string(kind_name(s.kind)) + std::to_string(s.instrument + 1) + "." + term_info(s.kind, s.term).name;
}

std::string_view coefficient_name_view(int flat_index) {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (int i = 0; i < kCoefficientCount; ++i) v.push_back(coefficient_name(i));
    return v;
  }();
  return names[std::size_t(flat_index)];
}

const TermInfo& coefficient_info(int flat_index) {
  const Split s = split(flat_index);
  return term_info(s.kind, s.term);
}

int coefficient_index(std::string_view name) {
  for (int i = 0; i < kCoefficientCount; ++i)
    if (coefficient_name(i) == name) return i;
  return -1;
}

}  // namespace isu
