#include "models/instrument_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {
namespace {

const char* kDefaultSpecJson = R"JSON({
  "schema": "isu.instrument/1",
  "name": "Chart 6-10 (ERC one-sigmas), source mounting",
  "comment": "Chart 6-10 of the source. C_IO and Q_IS are left out of the source's numbers and Q_II has no sigma there, so they are zero here.",
  "gyro": {
    "pulse_weight": "12 arcsec/pulse",
    "quantization": "1 pulse",
    "one_sigma": {
      "bias": "0.1 deg/h",
      "scale_factor": "1e-4",
      "unbalance": "0.15 deg/h/g",
      "compliance": "0.04 deg/h/g^2",
      "compliance_IO": "0",
      "dynamic": "0",
      "misalignment": "3e-5 rad"
    }
  },
  "accelerometer": {
    "pulse_weight": "254 pulses/s/g",
    "quantization": "2 pulses",
    "nominal": { "bias": "-0.1 g" },
    "one_sigma": {
      "bias": "6.7e-6 g",
      "scale_factor": "1e-5",
      "second_order": "0.9e-6 g/g^2",
      "third_order": "0.1e-6 g/g^3",
      "misalignment": "1e-5 rad"
    }
  },
  "autocollimator": { "one_sigma": { "azimuth": "0 arcsec", "zenith": "0 arcsec" } },
  "mirrors": { "M1": [1, 0, 0], "M2": [0, 1, 0] }
})JSON";

enum class Field { kNominal, kSigma, kBound };

std::vector<std::string> term_keys(InstrumentKind kind) {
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

int flat_index(InstrumentKind kind, int instrument, int term) {
  return kind == InstrumentKind::kGyro ? gyro_index(instrument, term) : accel_index(instrument, term);
}

void store(InstrumentSpec& spec, Field field, int flat, double value, const std::string& where, const std::string& text) {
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

// Applies a term map ({"bias": "0.1 deg/h", "unbalance": ...}) to the given instruments:
// groups first, then fine names, so a fine name overrides its group.
void apply_term_map(InstrumentSpec& spec, InstrumentKind kind, const JsonObject& obj, Field field,
                    int first_instrument, int last_instrument) {
  obj.allow_only(term_keys(kind));
  for (int pass = 0; pass < 2; ++pass) {
    for (int t = 0; t < term_count(kind); ++t) {
      const TermInfo& info = term_info(kind, t);
      const std::string key = pass == 0 ? info.group : info.name;
      if (pass == 1 && key == info.group) continue;  // group and fine name coincide: done in pass 0
      if (!obj.has(key)) continue;
      const double v = obj.get_quantity(key, info.dimension, info.examples);
      const auto& raw = obj.raw(key);
      const std::string text = raw.is_string() ? raw.get<std::string>() : raw.dump();
      for (int i = first_instrument; i <= last_instrument; ++i) store(spec, field, flat_index(kind, i, t), v, obj.path(key), text);
    }
  }
}

void apply_kind_fields(InstrumentSpec& spec, InstrumentKind kind, const JsonObject& obj, int first, int last) {
  if (obj.has("nominal")) apply_term_map(spec, kind, obj.child("nominal"), Field::kNominal, first, last);
  if (obj.has("one_sigma")) apply_term_map(spec, kind, obj.child("one_sigma"), Field::kSigma, first, last);
  if (obj.has("bound")) apply_term_map(spec, kind, obj.child("bound"), Field::kBound, first, last);
}

void parse_kind(InstrumentSpec& spec, InstrumentKind kind, const JsonObject& obj) {
  const bool gyro = kind == InstrumentKind::kGyro;
  obj.allow_only({"pulse_weight", "quantization", "nominal", "one_sigma", "bound", "instruments", "comment"});
  if (gyro) {
    spec.gyro_pulse_weight_rad = obj.get_quantity("pulse_weight", dim::kAnglePerPulse, "12 arcsec/pulse");
    spec.gyro_quantization_pulses = obj.get_quantity("quantization", dim::kPulse, "1 pulse");
    if (spec.gyro_pulse_weight_rad <= 0.0) throw InputError(obj.path("pulse_weight"), "must be positive");
    if (spec.gyro_quantization_pulses < 0.0) throw InputError(obj.path("quantization"), "must not be negative");
  } else {
    spec.accel_pulses_per_s_per_mps2 = obj.get_quantity("pulse_weight", dim::kPulsePerSecondPerAccel, "254 pulses/s/g");
    spec.accel_quantization_pulses = obj.get_quantity("quantization", dim::kPulse, "2 pulses");
    if (spec.accel_pulses_per_s_per_mps2 <= 0.0) throw InputError(obj.path("pulse_weight"), "must be positive");
    if (spec.accel_quantization_pulses < 0.0) throw InputError(obj.path("quantization"), "must not be negative");
  }
  apply_kind_fields(spec, kind, obj, 0, 2);
  if (!obj.has("instruments")) return;
  const auto& arr = obj.raw("instruments");
  if (!arr.is_array() || arr.size() != 3)
    throw InputError(obj.path("instruments"), "expected an array of three instruments, got " + json_excerpt(arr));
  for (int i = 0; i < 3; ++i) {
    const JsonObject inst(arr[std::size_t(i)], obj.path("instruments[" + std::to_string(i) + "]"));
    inst.allow_only({"mounting", "nominal", "one_sigma", "bound", "comment"});
    apply_kind_fields(spec, kind, inst, i, i);
    if (!inst.has("mounting")) continue;
    const JsonObject m = inst.child("mounting");
    if (gyro) {
      m.allow_only({"input", "spin", "output"});
      spec.mounting.gyro[std::size_t(i)] = {m.get_vector3("input"), m.get_vector3("spin"), m.get_vector3("output")};
    } else {
      m.allow_only({"input", "cross"});
      const auto& cross = m.raw("cross");
      if (!cross.is_array() || cross.size() != 2)
        throw InputError(m.path("cross"), "expected two cross axes [[..],[..]], got " + json_excerpt(cross));
      nlohmann::json wrapped = {{"c1", cross[0]}, {"c2", cross[1]}};
      const JsonObject c(wrapped, m.path("cross"));
      spec.mounting.accel[std::size_t(i)] = {m.get_vector3("input"), c.get_vector3("c1"), c.get_vector3("c2")};
    }
  }
}

void parse_autocollimator(InstrumentSpec& spec, const JsonObject& obj) {
  obj.allow_only({"one_sigma", "bound", "comment"});
  auto read = [&](const char* block, double& az, double& zen, bool* az_given, bool* zen_given) {
    if (!obj.has(block)) return;
    const JsonObject b = obj.child(block);
    b.allow_only({"azimuth", "zenith"});
    if (b.has("azimuth")) {
      az = b.get_quantity("azimuth", dim::kAngle, "arcsec, rad");
      if (az < 0) throw InputError(b.path("azimuth"), "must not be negative");
      if (az_given) *az_given = true;
    }
    if (b.has("zenith")) {
      zen = b.get_quantity("zenith", dim::kAngle, "arcsec, rad");
      if (zen < 0) throw InputError(b.path("zenith"), "must not be negative");
      if (zen_given) *zen_given = true;
    }
  };
  read("one_sigma", spec.autocollimator_azimuth_sigma_rad, spec.autocollimator_zenith_sigma_rad, nullptr, nullptr);
  read("bound", spec.autocollimator_azimuth_bound_rad, spec.autocollimator_zenith_bound_rad,
       &spec.autocollimator_azimuth_bound_given, &spec.autocollimator_zenith_bound_given);
}

void parse_correlations(InstrumentSpec& spec, const JsonObject& parent) {
  const auto& arr = parent.raw("correlations");
  if (!arr.is_array()) throw InputError(parent.path("correlations"), "expected an array of {\"a\", \"b\", \"rho\"}");
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const JsonObject c(arr[i], parent.path("correlations[" + std::to_string(i) + "]"));
    c.allow_only({"a", "b", "rho"});
    Correlation corr;
    for (const char* key : {"a", "b"}) {
      const std::string name = c.get_string(key);
      const int idx = coefficient_index(name);
      if (idx < 0) {
        std::vector<std::string> names;
        for (int k = 0; k < kCoefficientCount; ++k) names.push_back(coefficient_name(k));
        const std::string guess = did_you_mean(name, names);
        throw InputError(c.path(key), "unknown coefficient \"" + name + "\"" +
                                          (guess.empty() ? "" : " (did you mean \"" + guess + "\"?)") +
                                          "; allowed: names like gyro1.bias, accelerometer2.scale_factor");
      }
      (key[0] == 'a' ? corr.a : corr.b) = idx;
    }
    corr.rho = c.get_number("rho");
    if (corr.rho < -1.0 || corr.rho > 1.0 || corr.a == corr.b)
      throw InputError(c.path("rho"), "a correlation must lie in [-1, 1] between two different coefficients");
    spec.correlations.push_back(corr);
  }
}

std::string format_quantity(double si, const TermInfo& info) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g %s", si / info.display_unit_si, info.display_unit);
  std::string s(buf);
  if (std::string(info.display_unit) == "1") s = s.substr(0, s.size() - 2);
  return s;
}

std::string format_angle_arcsec(double rad) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g arcsec", rad / unit::kArcsec);
  return buf;
}

}  // namespace

double InstrumentSpec::effective_bound(int i) const {
  return bound_given[std::size_t(i)] ? bound[i] : 3.0 * one_sigma[i];
}
double InstrumentSpec::autocollimator_azimuth_bound() const {
  return autocollimator_azimuth_bound_given ? autocollimator_azimuth_bound_rad : 3.0 * autocollimator_azimuth_sigma_rad;
}
double InstrumentSpec::autocollimator_zenith_bound() const {
  return autocollimator_zenith_bound_given ? autocollimator_zenith_bound_rad : 3.0 * autocollimator_zenith_sigma_rad;
}

Eigen::MatrixXd InstrumentSpec::coefficient_covariance() const {
  Eigen::MatrixXd cov = one_sigma.array().square().matrix().asDiagonal();
  for (const auto& c : correlations) {
    cov(c.a, c.b) = cov(c.b, c.a) = c.rho * one_sigma[c.a] * one_sigma[c.b];
  }
  return cov;
}

std::vector<std::string> InstrumentSpec::defaulted_bounds() const {
  std::vector<std::string> out;
  for (int i = 0; i < kCoefficientCount; ++i)
    if (!bound_given[std::size_t(i)] && one_sigma[i] > 0.0) out.push_back(coefficient_name(i));
  return out;
}

const std::string& default_instrument_spec_json() {
  static const std::string s = kDefaultSpecJson;
  return s;
}

InstrumentSpec default_instrument_spec() {
  // Parsed once: BudgetRequest, CaltimeConditions and the calibration noise model all start from it.
  static const InstrumentSpec spec =
      parse_instrument_spec(nlohmann::json::parse(default_instrument_spec_json()), "built-in default spec");
  return spec;
}

InstrumentSpec parse_instrument_spec(const nlohmann::json& j, const std::string& label) {
  const JsonObject root(j, label);
  root.allow_only({"schema", "isu_version", "name", "comment", "gyro", "accelerometer", "autocollimator", "mirrors", "correlations"});
  if (root.has("schema") && root.get_string("schema") != "isu.instrument/1")
    throw InputError(root.path("schema"), "unknown schema \"" + root.get_string("schema") + "\"; allowed: isu.instrument/1");
  InstrumentSpec spec;
  spec.name = root.has("name") ? root.get_string("name") : label;
  parse_kind(spec, InstrumentKind::kGyro, root.child("gyro"));
  parse_kind(spec, InstrumentKind::kAccelerometer, root.child("accelerometer"));
  if (root.has("autocollimator")) parse_autocollimator(spec, root.child("autocollimator"));
  if (root.has("mirrors")) {
    const JsonObject m = root.child("mirrors");
    m.allow_only({"M1", "M2"});
    if (m.has("M1")) spec.mirror1_body = m.get_vector3("M1");
    if (m.has("M2")) spec.mirror2_body = m.get_vector3("M2");
    for (const auto* key : {"M1", "M2"}) {
      const Vec3& v = key[1] == '1' ? spec.mirror1_body : spec.mirror2_body;
      if (std::abs(v.norm() - 1.0) > 1e-6)
        throw InputError(m.path(key), "a mirror normal must be a unit vector in body axes (norm " +
                                          format_number(v.norm()) + ")");
    }
    if (spec.mirror1_body.cross(spec.mirror2_body).norm() < 1e-3)
      throw InputError(m.path("M2"), "the two mirror normals are (nearly) parallel; allowed: at least 0.06 deg apart");
  }
  if (root.has("correlations")) parse_correlations(spec, root);
  validate(spec.mounting, label);
  return spec;
}

InstrumentSpec load_instrument_spec(const std::string& path, const std::string& field) {
  return parse_instrument_spec(read_json_file(path, field), path);
}

void apply_override(InstrumentSpec& spec, const std::string& assignment, const std::string& set_field) {
  const std::string field = set_field + " " + assignment;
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
    else throw InputError(field, "unknown qualifier \"" + parts[2] + "\"; allowed: bound, nominal, one_sigma");
  }
  if (parts[0] == "autocollimator") {
    const double v = parse_quantity(value, dim::kAngle, field, "1 arcsec");
    if (v < 0) throw InputError(field, "must not be negative");
    if (parts[1] == "azimuth") {
      if (which == Field::kBound) { spec.autocollimator_azimuth_bound_rad = v; spec.autocollimator_azimuth_bound_given = true; }
      else spec.autocollimator_azimuth_sigma_rad = v;
    } else if (parts[1] == "zenith") {
      if (which == Field::kBound) { spec.autocollimator_zenith_bound_rad = v; spec.autocollimator_zenith_bound_given = true; }
      else spec.autocollimator_zenith_sigma_rad = v;
    } else {
      throw InputError(field, "unknown autocollimator term \"" + parts[1] + "\"; allowed: azimuth, zenith");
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
    throw InputError(field, "unknown kind \"" + parts[0] + "\"" + (guess.empty() ? "" : " (did you mean \"" + guess + "\"?)") +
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
    throw InputError(field, "unknown " + std::string(kind_name(kind)) + " term \"" + parts[1] + "\"" +
                                (guess.empty() ? "" : " (did you mean \"" + guess + "\"?)") + "; allowed: " + allowed);
  }
}

nlohmann::json spec_to_json(const InstrumentSpec& spec) {
  nlohmann::json j;
  j["schema"] = "isu.instrument/1";
  j["name"] = spec.name;
  auto vec = [](const Vec3& v) { return nlohmann::json::array({v[0], v[1], v[2]}); };
  for (InstrumentKind kind : {InstrumentKind::kGyro, InstrumentKind::kAccelerometer}) {
    nlohmann::json block;
    char buf[64];
    if (kind == InstrumentKind::kGyro) {
      std::snprintf(buf, sizeof buf, "%.10g arcsec/pulse", spec.gyro_pulse_weight_rad / unit::kArcsec);
      block["pulse_weight"] = buf;
      std::snprintf(buf, sizeof buf, "%.10g pulse", spec.gyro_quantization_pulses);
      block["quantization"] = buf;
    } else {
      std::snprintf(buf, sizeof buf, "%.10g pulses/s/g", spec.accel_pulses_per_s_per_mps2 * unit::kStandardGravity);
      block["pulse_weight"] = buf;
      std::snprintf(buf, sizeof buf, "%.10g pulses", spec.accel_quantization_pulses);
      block["quantization"] = buf;
    }
    nlohmann::json instruments = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) {
      nlohmann::json inst, nominal, sigma, bound;
      for (int t = 0; t < term_count(kind); ++t) {
        const int f = flat_index(kind, i, t);
        const TermInfo& info = term_info(kind, t);
        nominal[info.name] = format_quantity(spec.nominal[f], info);
        sigma[info.name] = format_quantity(spec.one_sigma[f], info);
        bound[info.name] = format_quantity(spec.effective_bound(f), info);
      }
      if (kind == InstrumentKind::kGyro) {
        const auto& a = spec.mounting.gyro[std::size_t(i)];
        inst["mounting"] = {{"input", vec(a.input)}, {"spin", vec(a.spin)}, {"output", vec(a.output)}};
      } else {
        const auto& a = spec.mounting.accel[std::size_t(i)];
        inst["mounting"] = {{"input", vec(a.input)}, {"cross", {vec(a.cross1), vec(a.cross2)}}};
      }
      inst["nominal"] = nominal;
      inst["one_sigma"] = sigma;
      inst["bound"] = bound;
      instruments.push_back(inst);
    }
    block["instruments"] = instruments;
    j[kind_name(kind)] = block;
  }
  j["autocollimator"] = {
      {"one_sigma", {{"azimuth", format_angle_arcsec(spec.autocollimator_azimuth_sigma_rad)},
                     {"zenith", format_angle_arcsec(spec.autocollimator_zenith_sigma_rad)}}},
      {"bound", {{"azimuth", format_angle_arcsec(spec.autocollimator_azimuth_bound())},
                 {"zenith", format_angle_arcsec(spec.autocollimator_zenith_bound())}}}};
  j["mirrors"] = {{"M1", vec(spec.mirror1_body)}, {"M2", vec(spec.mirror2_body)}};
  if (!spec.correlations.empty()) {
    nlohmann::json c = nlohmann::json::array();
    for (const auto& corr : spec.correlations)
      c.push_back({{"a", coefficient_name(corr.a)}, {"b", coefficient_name(corr.b)}, {"rho", corr.rho}});
    j["correlations"] = c;
  }
  return j;
}

}  // namespace isu
