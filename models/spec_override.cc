// The --set grammar: KIND.TERM=VALUE, KIND.TERM.bound=VALUE, KIND.TERM.nominal=VALUE and the
// autocollimator terms, applied to a spec (models/instrument_spec.h).
#include <algorithm>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/instrument_spec.h"
#include "models/json_fields.h"
#include "models/spec_fields.h"
#include "models/units.h"

namespace isu {
using namespace spec_fields;

void apply_override(InstrumentSpec& spec, const std::string& assignment, const std::string& set_field) {
  const std::string field = set_field + " " + excerpt(assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(field, "expected KIND.TERM=VALUE (e.g. gyro.bias=0.01deg/h)");
  const std::string lhs = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = lhs.find('.', start);
    parts.push_back(lhs.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (parts.size() < 2 || parts.size() > 3)
    throw InputError(field, "expected KIND.TERM=VALUE or KIND.TERM.bound=VALUE");
  Field which = Field::kSigma;
  if (parts.size() == 3) {
    if (parts[2] == "bound") which = Field::kBound;
    else if (parts[2] == "nominal") which = Field::kNominal;
    else if (parts[2] == "one_sigma") which = Field::kSigma;
    else throw InputError(field, "unknown qualifier \"" + excerpt(parts[2]) + "\"; allowed: bound, nominal, one_sigma");
  }
  if (parts[0] == "autocollimator") {
    const double v = parse_quantity(value, dim::kAngle, field, "1 arcsec");
    if (v < 0) throw InputError(field, "\"" + excerpt(value) + "\" is negative; allowed: zero or more");
    if (parts[1] == "azimuth") {
      if (which == Field::kBound) { spec.autocollimator_azimuth_bound_rad = v; spec.autocollimator_azimuth_bound_given = true; }
      else spec.autocollimator_azimuth_sigma_rad = v;
    } else if (parts[1] == "zenith") {
      if (which == Field::kBound) { spec.autocollimator_zenith_bound_rad = v; spec.autocollimator_zenith_bound_given = true; }
      else spec.autocollimator_zenith_sigma_rad = v;
    } else {
      throw InputError(field, "unknown autocollimator term \"" + excerpt(parts[1]) + "\"; allowed: azimuth, zenith");
    }
    return;
  }
  InstrumentKind kind;
  int first = 0, last = 2;
  std::string k = parts[0];
  if (k.size() == 5 && k.rfind("gyro", 0) == 0 && k[4] >= '1' && k[4] <= '3') { first = last = k[4] - '1'; k = "gyro"; }
  if (k.size() == 14 && k.rfind("accelerometer", 0) == 0 && k[13] >= '1' && k[13] <= '3') { first = last = k[13] - '1'; k = "accelerometer"; }
  if (k == "gyro") kind = InstrumentKind::kGyro;
  else if (k == "accelerometer") kind = InstrumentKind::kAccelerometer;
  else {
    const std::string guess = did_you_mean(k, {"gyro", "accelerometer", "autocollimator"});
    throw InputError(field, "unknown kind \"" + excerpt(parts[0]) + "\"" + (guess.empty() ? "" : " (did you mean \"" + excerpt(guess) + "\"?)") +
                                "; allowed: gyro, accelerometer, gyro1..3, accelerometer1..3, autocollimator");
  }
  bool matched = false;
  for (int t = 0; t < term_count(kind); ++t) {
    const TermInfo& info = term_info(kind, t);
    if (parts[1] != info.group && parts[1] != info.name) continue;
    matched = true;
    const double v = parse_quantity(value, info.dimension, field, info.examples);
    for (int i = first; i <= last; ++i) store(spec, which, flat_index(kind, i, t), v, field, value);
  }
  if (!matched) {
    const auto keys = term_keys(kind);
    std::string allowed;
    for (const auto& key : keys) allowed += (allowed.empty() ? "" : ", ") + key;
    const std::string guess = did_you_mean(parts[1], keys);
    throw InputError(field, "unknown " + std::string(kind_name(kind)) + " term \"" + excerpt(parts[1]) + "\"" +
                                (guess.empty() ? "" : " (did you mean \"" + excerpt(guess) + "\"?)") + "; allowed: " + allowed);
  }
}

void apply_overrides(InstrumentSpec& spec, const std::vector<std::string>& assignments, const std::string& field) {
  std::vector<std::string> keys;
  for (std::size_t i = 0; i < assignments.size(); ++i) {
    const std::string& a = assignments[i];
    std::string key = a.substr(0, a.find('='));
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
    for (std::size_t k = 0; k < keys.size(); ++k)
      if (keys[k] == key)
        throw InputError(field, "\"" + excerpt(key) + "\" is set twice, \"" + excerpt(assignments[k]) + "\" and \"" + excerpt(a) +
                                    "\"; allowed: each key once");
    keys.push_back(key);
    apply_override(spec, a, field);
  }
}

}  // namespace isu
