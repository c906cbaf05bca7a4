#include "models/noise_import.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "models/datasheet_noise.h"
#include "models/input_error.h"
#include "models/noise_yaml.h"
#include "models/units.h"

namespace isu {
namespace {

// The noise terms a YAML may give or a base may hold, per kind, with every name a datasheet block
// may use for it (datasheet_noise_keys) and the usual range of datasheets in its display unit.
struct NoiseTermInfo {
  const char* name;                   // the datasheet's name, written
  std::vector<const char*> aliases;   // every name a block may use for it
  double DatasheetNoise::*field;
  double usual_low, usual_high;       // display units, navigation to consumer grade
  const char* unit;
};

const std::vector<NoiseTermInfo>& terms(bool gyro) {
  static const std::vector<NoiseTermInfo> g = {
      {"angle_random_walk", {"random_walk", "angle_random_walk"}, &DatasheetNoise::random_walk, 1e-4, 3.0, "deg/sqrt(h)"},
      {"bias_instability", {"bias_instability"}, &DatasheetNoise::bias_instability, 1e-4, 100.0, "deg/h"},
      {"rate_random_walk", {"rate_random_walk"}, &DatasheetNoise::rate_random_walk, 1e-5, 10.0, "deg/h/sqrt(h)"},
      {"quantization", {"quantization"}, &DatasheetNoise::quantization, 0.0, 1e300, "arcsec"}};
  static const std::vector<NoiseTermInfo> a = {
      {"velocity_random_walk", {"random_walk", "velocity_random_walk"}, &DatasheetNoise::random_walk, 1e-4, 1.0, "m/s/sqrt(h)"},
      {"bias_instability", {"bias_instability"}, &DatasheetNoise::bias_instability, 0.1, 10000.0, "ug"},
      {"acceleration_random_walk", {"rate_random_walk", "acceleration_random_walk"}, &DatasheetNoise::rate_random_walk, 0.1, 3000.0, "ug/sqrt(h)"},
      {"quantization", {"quantization"}, &DatasheetNoise::quantization, 0.0, 1e300, "m/s"}};
  return gyro ? g : a;
}

// One term's value as datasheet_noise_to_json writes it (the spec's display unit).
std::string term_text(const NoiseTermInfo& t, double value, bool gyro) {
  DatasheetNoise n;
  n.*(t.field) = value;
  n.sample_time_s = 1.0;
  const nlohmann::json j = datasheet_noise_to_json(n, gyro);
  for (const char* alias : t.aliases)
    if (j.contains(alias)) return j.at(alias).get<std::string>();
  return format_number(value) + " (SI)";
}

double display_value(const std::string& text) { return std::stod(text); }

}  // namespace

NoiseImport import_noise(const std::string& yaml_path, const nlohmann::json* base_json, const std::string& base_label,
                         const std::optional<std::string>& name) {
  NoiseImport out;
  const YamlNoiseTerms yaml = read_noise_yaml_terms(yaml_path, yaml_path);
  // The base's own JSON is edited, so that the written spec keeps its form and every term it holds.
  nlohmann::json doc = base_json ? *base_json
                            : nlohmann::json{{"schema", "isu.instrument/1"},
                                             {"name", "noise of " + yaml_path + " (no calibration terms)"},
                                             {"gyro", nlohmann::json::object()},
                                             {"accelerometer", nlohmann::json::object()}};
  const InstrumentSpec base = parse_instrument_spec(doc, base_label);
  if (name) doc["name"] = *name;
  for (const bool gyro : {true, false}) {
    const char* kind = gyro ? "gyro" : "accelerometer";
    const std::optional<double> given[] = {gyro ? yaml.gyro_random_walk : yaml.accel_random_walk, std::nullopt,
                                           gyro ? yaml.gyro_rate_random_walk : yaml.accel_rate_random_walk, std::nullopt};
    nlohmann::json& kind_json = doc[kind];
    if (!kind_json.is_object()) kind_json = nlohmann::json::object();
    const DatasheetNoise& before = base.noise[gyro ? 0 : 3];
    const auto& list = terms(gyro);
    for (std::size_t t = 0; t < list.size(); ++t) {
      const NoiseTermInfo& info = list[t];
      const double old_value = before.*(info.field);
      if (!given[t]) {
        if (old_value > 0.0) out.terms.push_back({kind, info.name, "kept", term_text(info, old_value, gyro), ""});
        continue;
      }
      // The YAML's value for every instrument of the kind: written once, in the kind's datasheet;
      // the same term under any of its names goes from the kind's and each instrument's blocks.
      if (!kind_json.contains("datasheet") || !kind_json["datasheet"].is_object()) kind_json["datasheet"] = nlohmann::json::object();
      for (const char* alias : info.aliases) kind_json["datasheet"].erase(alias);
      if (kind_json.contains("instruments") && kind_json["instruments"].is_array())
        for (auto& inst : kind_json["instruments"])
          if (inst.is_object() && inst.contains("datasheet") && inst["datasheet"].is_object())
            for (const char* alias : info.aliases) inst["datasheet"].erase(alias);
      const std::string text = term_text(info, *given[t], gyro);
      if (*given[t] > 0.0 || old_value > 0.0) kind_json["datasheet"][info.name] = text;
      if (kind_json["datasheet"].empty()) kind_json.erase("datasheet");
      if (old_value > 0.0) out.terms.push_back({kind, info.name, "replaced", text, term_text(info, old_value, gyro)});
      else if (*given[t] > 0.0) out.terms.push_back({kind, info.name, "added", text, ""});
      const double shown = *given[t] > 0.0 ? display_value(text) : 0.0;
      if (*given[t] > 0.0 && (shown < info.usual_low || shown > info.usual_high))
        out.remarks.push_back(std::string(kind) + " " + info.name + " " + text + " is far " + (shown > info.usual_high ? "above" : "below") +
                              " the usual " + format_number(info.usual_low) + " to " + format_number(info.usual_high) + " " + info.unit +
                              " of datasheets (navigation to consumer grade); Kalibr's YAMLs are often inflated tenfold or more for "
                              "robustness: check the value before a budget relies on it");
    }
  }
  out.spec = parse_instrument_spec(doc, yaml_path);
  out.document = doc.dump(2) + "\n";
  return out;
}

}  // namespace isu
