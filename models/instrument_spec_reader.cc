// Reading an instrument spec (isu.instrument/1, docs/instrument-spec.md): strict, every value
// with its unit, every error naming the file, the field path and the value.
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/instrument_spec.h"
#include "models/json_fields.h"
#include "models/noise_yaml.h"
#include "models/spec_fields.h"

namespace isu {
using namespace spec_fields;
namespace {

// Applies a term map ({"bias": "0.1 deg/h", "unbalance": ...}) to the given instruments:
// groups first, then fine names, so a fine name overrides its group.
void apply_term_map(InstrumentSpec& spec, InstrumentKind kind, const JsonObject& obj, Field field,
                    int first_instrument, int last_instrument, std::vector<std::string>& set_by) {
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
      for (int i = first_instrument; i <= last_instrument; ++i) {
        store(spec, field, flat_index(kind, i, t), v, obj.path(key), text);
        if (field == Field::kSigma) set_by[std::size_t(flat_index(kind, i, t))] = obj.path(key);
      }
    }
  }
}

void apply_kind_fields(InstrumentSpec& spec, InstrumentKind kind, const JsonObject& obj, int first, int last,
                       std::vector<std::string>& set_by) {
  if (obj.has("nominal")) apply_term_map(spec, kind, obj.child("nominal"), Field::kNominal, first, last, set_by);
  if (obj.has("one_sigma")) apply_term_map(spec, kind, obj.child("one_sigma"), Field::kSigma, first, last, set_by);
  if (obj.has("bound")) apply_term_map(spec, kind, obj.child("bound"), Field::kBound, first, last, set_by);
}

// The pulse weight and readout quantization: given, from the datasheet's resolution (one pulse is
// one least significant bit), or absent (no pulse output: a bookkeeping weight, no quantization).
void parse_pulse_output(InstrumentSpec& spec, InstrumentKind kind, const JsonObject& obj) {
  const bool gyro = kind == InstrumentKind::kGyro;
  double& weight = gyro ? spec.gyro_pulse_weight_rad : spec.accel_pulses_per_s_per_mps2;
  double& quantization = gyro ? spec.gyro_quantization_pulses : spec.accel_quantization_pulses;
  bool& output = gyro ? spec.gyro_pulse_output : spec.accel_pulse_output;
  const bool resolution = obj.has("datasheet") && obj.child("datasheet").has("resolution");
  if (obj.has("pulse_weight") && resolution)
    throw InputError(obj.child("datasheet").path("resolution"),
                     "the pulse weight is given twice, by pulse_weight and by datasheet.resolution; allowed: one of them");
  if (obj.has("pulse_weight")) {
    weight = gyro ? obj.get_positive_quantity("pulse_weight", dim::kAnglePerPulse, "12 arcsec/pulse")
                  : obj.get_positive_quantity("pulse_weight", dim::kPulsePerSecondPerAccel, "254 pulses/s/g");
  } else if (resolution) {
    const JsonObject d = obj.child("datasheet");
    // One least significant bit: an angle (gyro) or a velocity increment (accelerometer).
    const double lsb = gyro ? d.get_positive_quantity("resolution", dim::kAngle, "0.01 arcsec, 1e-7 rad")
                            : d.get_positive_quantity("resolution", dim::kVelocity, "1e-5 m/s");
    weight = gyro ? lsb : 1.0 / lsb;
  } else {
    output = false;
    weight = gyro ? kNominalGyroPulseWeightRad : kNominalAccelPulsesPerSPerMps2;
    if (obj.has("quantization"))
      throw InputError(obj.path("quantization"), "a readout quantization needs a pulse output; allowed: with \"pulse_weight\" or "
                                                 "\"datasheet\": {\"resolution\": ...}, or no quantization");
    quantization = 0.0;
    return;
  }
  output = true;
  // One pulse (one LSB) when not given.
  quantization = obj.has("quantization") ? obj.get_non_negative_quantity("quantization", dim::kPulse, gyro ? "1 pulse" : "2 pulses") : 1.0;
}

void parse_kind(InstrumentSpec& spec, InstrumentKind kind, const JsonObject& obj) {
  const bool gyro = kind == InstrumentKind::kGyro;
  obj.allow_only({"pulse_weight", "quantization", "datasheet", "nominal", "one_sigma", "bound", "instruments", "comment"});
  parse_pulse_output(spec, kind, obj);
  std::vector<std::string> sigma_set_by(kCoefficientCount);
  apply_kind_fields(spec, kind, obj, 0, 2, sigma_set_by);
  // The datasheets come after the mountings (a g-sensitivity in body axes needs them): kind level
  // first, then each instrument's own, which overrides it.
  const auto datasheets = [&] {
    if (obj.has("datasheet")) apply_datasheet(spec, kind, obj.child("datasheet"), 0, 2, sigma_set_by);
    if (!obj.has("instruments")) return;
    for (int i = 0; i < 3; ++i) {
      const JsonObject inst(obj.raw("instruments")[std::size_t(i)], obj.path("instruments[" + std::to_string(i) + "]"));
      if (inst.has("datasheet")) apply_datasheet(spec, kind, inst.child("datasheet"), i, i, sigma_set_by);
    }
  };
  if (!obj.has("instruments")) return datasheets();
  const auto& arr = obj.raw("instruments");
  if (!arr.is_array() || arr.size() != 3)
    throw InputError(obj.path("instruments"), "expected an array of three instruments, got " + json_excerpt(arr));
  for (int i = 0; i < 3; ++i) {
    const JsonObject inst(arr[std::size_t(i)], obj.path("instruments[" + std::to_string(i) + "]"));
    inst.allow_only({"mounting", "datasheet", "nominal", "one_sigma", "bound", "comment"});
    apply_kind_fields(spec, kind, inst, i, i, sigma_set_by);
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
  datasheets();
}

void parse_autocollimator(InstrumentSpec& spec, const JsonObject& obj) {
  obj.allow_only({"one_sigma", "bound", "comment"});
  auto read = [&](const char* block, double& az, double& zen, bool* az_given, bool* zen_given) {
    if (!obj.has(block)) return;
    const JsonObject b = obj.child(block);
    b.allow_only({"azimuth", "zenith"});
    if (b.has("azimuth")) {
      az = b.get_non_negative_quantity("azimuth", dim::kAngle, "arcsec, rad");
      if (az_given) *az_given = true;
    }
    if (b.has("zenith")) {
      zen = b.get_non_negative_quantity("zenith", dim::kAngle, "arcsec, rad");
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
        throw InputError(c.path(key), "unknown coefficient \"" + excerpt(name) + "\"" +
                                          (guess.empty() ? "" : " (did you mean \"" + excerpt(guess) + "\"?)") +
                                          "; allowed: names like gyro1.bias, accelerometer2.scale_factor");
      }
      (key[0] == 'a' ? corr.a : corr.b) = idx;
    }
    corr.rho = c.get_number("rho");
    if (corr.rho < -1.0 || corr.rho > 1.0 || corr.a == corr.b)
      throw InputError(c.path("rho"), "rho " + format_number(corr.rho) + " between " + coefficient_name(corr.a) + " and " +
                                          coefficient_name(corr.b) + "; allowed: -1 to 1, between two different coefficients");
    spec.correlations.push_back(corr);
  }
}

}  // namespace

InstrumentSpec parse_instrument_spec(const nlohmann::json& j, const std::string& label) {
  const JsonObject root(j, label);
  root.allow_only({"schema", "isu_version", "name", "comment", "gyro", "accelerometer", "autocollimator", "mirrors", "correlations",
                   "held"});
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
  if (root.has("held")) {
    // Coefficients a calibration held at their prior value (calibrate --spec-out writes them).
    const auto& arr = root.raw("held");
    if (!arr.is_array()) throw InputError(root.path("held"), "expected an array of coefficient names, e.g. [\"gyro1.unbalance_I\"]");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string at = root.path("held[" + std::to_string(i) + "]");
      if (!arr[i].is_string()) throw InputError(at, "expected a coefficient name, got " + json_excerpt(arr[i]));
      const int idx = coefficient_index(arr[i].get<std::string>());
      if (idx < 0) throw InputError(at, "unknown coefficient \"" + excerpt(arr[i].get<std::string>()) + "\"; allowed: names like gyro1.bias");
      spec.held[std::size_t(idx)] = true;
    }
  }
  // The checks that need the whole spec: the mounting, misalignments, the correlation matrix.
  if (std::string why; !spec.IsValid(&why, label)) throw InputError("", why);
  return spec;
}

InstrumentSpec load_instrument_spec(const std::string& path, const std::string& field) {
  if (is_yaml_path(path)) return noise_only_spec_from_yaml(path, field);  // a Kalibr / allan_variance_ros imu.yaml
  return parse_instrument_spec(read_json_file(path, field), path);
}

}  // namespace isu
