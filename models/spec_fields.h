#pragma once
// What the instrument-spec reader (instrument_spec_reader.cc) and the --set grammar
// (spec_override.cc) share: which field of a coefficient a value sets, the keys a term map takes,
// and the one place a value is stored (negative one-sigmas and bounds refused). Internal: not
// part of the public API, though installed beside it.
#include <algorithm>
#include <string>
#include <vector>

#include "models/input_error.h"
#include "models/instrument_spec.h"
#include "models/json_fields.h"

namespace isu::spec_fields {

enum class Field { kNominal, kSigma, kBound };

inline std::vector<std::string> term_keys(InstrumentKind kind) {
  std::vector<std::string> keys;
  for (int t = 0; t < term_count(kind); ++t) {
    const TermInfo& info = term_info(kind, t);
    if (std::find(keys.begin(), keys.end(), info.group) == keys.end()) keys.push_back(info.group);
  }
  for (int t = 0; t < term_count(kind); ++t) {
    const std::string name = term_info(kind, t).name;
    if (std::find(keys.begin(), keys.end(), name) == keys.end()) keys.push_back(name);
  }
  return keys;
}

inline int flat_index(InstrumentKind kind, int instrument, int term) {
  return kind == InstrumentKind::kGyro ? gyro_index(instrument, term) : accel_index(instrument, term);
}

inline void store(InstrumentSpec& spec, Field field, int flat, double value, const std::string& where, const std::string& text) {
  if (field != Field::kNominal && value < 0.0)
    throw InputError(where, "a " + std::string(field == Field::kSigma ? "one-sigma" : "bound") +
                                " must not be negative, got \"" + text + "\"; allowed: zero or more");
  switch (field) {
    case Field::kNominal: spec.nominal[flat] = value; break;
    case Field::kSigma: spec.one_sigma[flat] = value; break;
    case Field::kBound:
      spec.bound[flat] = value;
      spec.bound_given[std::size_t(flat)] = true;
      break;
  }
}

// Applies a "datasheet" block (instrument_spec_datasheet.cc, docs/instrument-spec.md) to
// instruments first..last: its noise terms to spec.noise, its calibration terms (bias_repeatability,
// scale_factor, misalignment, g_sensitivity, g2_sensitivity) to the Chart 6-1 one-sigmas. A
// one-sigma already set by a one_sigma map (set_by[flat] names where) is refused as given twice.
void apply_datasheet(InstrumentSpec& spec, InstrumentKind kind, const JsonObject& d, int first, int last,
                     const std::vector<std::string>& set_by);

}  // namespace isu::spec_fields
