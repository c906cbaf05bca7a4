#include "models/noise_yaml.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/input_file.h"
#include "models/json_fields.h"
#include "models/units.h"

namespace isu {
namespace {

const std::vector<std::string> kNoiseKeys = {"accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_noise_density",
                                             "gyroscope_random_walk", "update_rate"};
const std::vector<std::string> kOtherKeys = {"rostopic", "T_i_b", "time_offset", "model"};

bool is_noise_map(const YAML::Node& n) {
  if (!n.IsMap()) return false;
  for (const auto& k : kNoiseKeys)
    if (n[k]) return true;
  return false;
}

double number(const YAML::Node& n, const std::string& key, const std::string& at) {
  const YAML::Node v = n[key];
  const std::string shown = v.IsScalar() ? v.Scalar() : std::string("a ") + (v.IsMap() ? "map" : v.IsSequence() ? "list" : "null");
  if (!v.IsScalar()) throw InputError(at + "." + key, "got " + excerpt(shown) + "; allowed: a number (SI, per sqrt(Hz))");
  const auto value = parse_decimal(v.Scalar());
  if (!value || !std::isfinite(*value))
    throw InputError(at + "." + key, "\"" + excerpt(v.Scalar()) + "\" is not a number; allowed: a number in SI units");
  if (*value < 0.0) throw InputError(at + "." + key, "\"" + excerpt(v.Scalar()) + "\" is negative; allowed: zero or more");
  return *value;
}

}  // namespace

bool is_yaml_path(const std::string& path) {
  const auto ends = [&](const std::string& e) { return path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0; };
  return ends(".yaml") || ends(".yml");
}

namespace {
YamlNoiseTerms read_noise_yaml(const std::string& path, const std::string& field);
}  // namespace

YamlNoiseTerms read_noise_yaml_terms(const std::string& path, const std::string& field) {
  try {
    return read_noise_yaml(path, field);
  } catch (const YAML::Exception& e) {
    // A key that is not a plain scalar (a list or a map as a key) and the like.
    throw InputError(excerpt(path), "unreadable YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg +
                                        "; allowed: a map of scalar keys to numbers, as Kalibr and allan_variance_ros write");
  }
}

InstrumentSpec spec_from_noise_yaml(const std::string& path, const InstrumentSpec& base, const std::string& field) {
  const YamlNoiseTerms t = read_noise_yaml_terms(path, field);
  InstrumentSpec spec = base;
  // Each term the YAML gives replaces the base's, for every instrument of its kind; the base's
  // other terms (a bias instability, a quantization: Kalibr's YAML has none) stay.
  for (int k = 0; k < 6; ++k) {
    DatasheetNoise& n = spec.noise[std::size_t(k)];
    const auto& rw = k < 3 ? t.gyro_random_walk : t.accel_random_walk;
    const auto& rrw = k < 3 ? t.gyro_rate_random_walk : t.accel_rate_random_walk;
    if (rw) n.random_walk = *rw;
    if (rrw) n.rate_random_walk = *rrw;
  }
  if (std::string why; !spec.IsValid(&why, excerpt(path))) throw InputError("", why);
  return spec;
}

namespace {
YamlNoiseTerms read_noise_yaml(const std::string& path, const std::string& field) {
  std::string text = read_yaml_input_file(path, field);
  // OpenCV's FileStorage header ("%YAML:1.0", as OpenVINS writes its kalibr_imu_chain.yaml) is not a
  // YAML 1.2 directive: read it as the comment it is meant to be.
  if (text.rfind("%YAML:", 0) == 0) text.insert(0, "#");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(excerpt(path), "malformed YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                                        std::to_string(e.mark.column + 1) + ": " + e.msg + "; allowed: the imu.yaml of Kalibr or allan_variance_ros");
  }
  // The noise map itself, or one level down under a name such as imu0 (Kalibr's imu-camchain form).
  std::string at = excerpt(path);
  YAML::Node imu = root;
  if (!is_noise_map(root) && root.IsMap() && root.size() == 1) {
    const auto it = root.begin();
    if (is_noise_map(it->second)) {
      at += ": " + it->first.as<std::string>();
      imu = it->second;
    }
  }
  if (!is_noise_map(imu))
    throw InputError(at, "no noise terms found; allowed: a map with gyroscope_noise_density, gyroscope_random_walk, "
                         "accelerometer_noise_density, accelerometer_random_walk (SI per sqrt(Hz)) and update_rate (Hz)");
  std::vector<std::string> allowed = kNoiseKeys;
  allowed.insert(allowed.end(), kOtherKeys.begin(), kOtherKeys.end());
  std::vector<std::string> seen;
  for (const auto& kv : imu) {
    const std::string key = kv.first.as<std::string>();
    // yaml-cpp keeps both of a key given twice and answers with the first: refuse it, as the JSON
    // reader refuses a duplicate key.
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      throw InputError(at + "." + key, "given twice (line " + std::to_string(kv.first.Mark().line + 1) + "); allowed: each key once");
    seen.push_back(key);
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string guess = did_you_mean(key, allowed);
    throw InputError(at + "." + key, "unknown key" + (guess.empty() ? "" : " (did you mean \"" + guess + "\"?)") +
                                         "; allowed: gyroscope_noise_density, gyroscope_random_walk, accelerometer_noise_density, "
                                         "accelerometer_random_walk, update_rate, rostopic, T_i_b, time_offset, model");
  }
  YamlNoiseTerms t;
  if (imu["gyroscope_noise_density"]) t.gyro_random_walk = number(imu, "gyroscope_noise_density", at);
  if (imu["gyroscope_random_walk"]) t.gyro_rate_random_walk = number(imu, "gyroscope_random_walk", at);
  if (imu["accelerometer_noise_density"]) t.accel_random_walk = number(imu, "accelerometer_noise_density", at);
  if (imu["accelerometer_random_walk"]) t.accel_rate_random_walk = number(imu, "accelerometer_random_walk", at);
  if (imu["update_rate"]) {
    const double rate = number(imu, "update_rate", at);
    if (!(rate > 0.0)) throw InputError(at + ".update_rate", "0 Hz; allowed: an update rate above 0 Hz");
  }
  // Each density must be within the range a spec allows for its dimension (models/units.h).
  const auto check = [&](const char* key, const std::optional<double>& v, Dimension d) {
    if (v) check_quantity_range(*v, d, at + "." + key, format_number(*v));
  };
  check("gyroscope_noise_density", t.gyro_random_walk, dim::kAngleRandomWalk);
  check("gyroscope_random_walk", t.gyro_rate_random_walk, dim::kRateRandomWalk);
  check("accelerometer_noise_density", t.accel_random_walk, dim::kVelocityRandomWalk);
  check("accelerometer_random_walk", t.accel_rate_random_walk, dim::kAccelRandomWalk);
  return t;
}
}  // namespace

InstrumentSpec noise_only_spec_from_yaml(const std::string& path, const std::string& field) {
  const nlohmann::json empty = {{"schema", "isu.instrument/1"},
                                {"name", "noise of " + path + " (no calibration terms)"},
                                {"gyro", nlohmann::json::object()},
                                {"accelerometer", nlohmann::json::object()}};
  return spec_from_noise_yaml(path, parse_instrument_spec(empty, path), field);
}

}  // namespace isu
