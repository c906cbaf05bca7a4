#include "calibration/noise_option.h"
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {

NoiseOption parse_noise_option(const std::string& noise, const std::string& field) {
  NoiseOption o;
  o.given = noise;
  if (noise == "none") return o;
  if (noise == "source") {
    o.model = NoiseModel::kSource;
    return o;
  }
  if (noise == "spec") {
    o.model = NoiseModel::kSpec;
    return o;
  }
  // A spectra file (isu.spectra/1): checked now.
  if (noise.find(".json") == std::string::npos && noise.find('/') == std::string::npos)
    throw InputError(field, "\"" + excerpt(noise) + "\"; allowed: none, source, spec (the spec's own noise terms), or a spectra file (isu.spectra/1)");
  o.model = NoiseModel::kSpectra;
  o.file = parse_spectra(read_json_file(noise, field), noise);
  return o;
}

LaboratoryNoise laboratory_option(const std::string& lab, const std::string& field) {
  nlohmann::json j;
  if (lab == "source" || lab == "none") j = lab;
  else if (lab.find(".json") != std::string::npos || lab.find('/') != std::string::npos) j = read_json_file(lab, field);
  else throw InputError(field, "\"" + excerpt(lab) + "\"; allowed: source (Appendix A's pier tilt and vibration), none, or a spectra file (isu.spectra/1)");
  return LaboratoryNoise{laboratory_name(j), laboratory_spectra(j, field + " " + lab)};  // named by the option
}

NoiseOption resolve_noise_option(const std::optional<std::string>& noise, const std::optional<std::string>& laboratory,
                                 const InstrumentSpec& spec, const std::string& noise_field, const std::string& laboratory_field) {
  const bool has_terms = spec.has_instrument_noise();
  NoiseOption o = noise ? parse_noise_option(*noise, noise_field) : parse_noise_option(has_terms ? "spec" : "none", noise_field);
  if (!noise) o.given.clear();
  if (o.model == NoiseModel::kSpec && !has_terms)
    throw InputError(noise_field, "spec, but the spec \"" + excerpt(spec.name) +
                                      "\" has no noise terms (random_walk, bias_instability, ... of each instrument); allowed: none, source, a "
                                      "spectra file, or a spec with noise terms (isu import-noise adds them)");
  if (laboratory) {
    if (o.model != NoiseModel::kSpec)
      throw InputError(laboratory_field, "given with " + noise_field + " " + std::string(noise_model_name(o.model)) +
                                             "; allowed: with " + noise_field + " spec only (source and a spectra file carry their own laboratory)");
    o.laboratory = laboratory_option(*laboratory, laboratory_field);
  }
  return o;
}

std::optional<CaltimeSpectra> noise_option_spectra(const NoiseOption& n) {
  switch (n.model) {
    case NoiseModel::kNone: return std::nullopt;
    case NoiseModel::kSource: return source_spectra();
    case NoiseModel::kSpectra: return n.file;
    case NoiseModel::kSpec: return spec_noise_laboratory(n.laboratory.spectra);
  }
  return std::nullopt;
}

std::string noise_description(const NoiseOption& n, const InstrumentSpec& spec) {
  switch (n.model) {
    case NoiseModel::kNone:
      return std::string("none: quantization only") +
             (n.given.empty() ? " (the spec has no noise terms)" : spec.has_instrument_noise() ? " (--noise none: the spec's own noise terms are left out)" : " (--noise none)");
    case NoiseModel::kSource: return "the source's (Appendix A: Table A-1 gyro noise unless the spec has its own, pier tilt and vibration)";
    case NoiseModel::kSpectra: return "a spectra file (" + n.given + ")";
    case NoiseModel::kSpec: {
      const bool g = spec.has_instrument_noise(InstrumentKind::kGyro), a = spec.has_instrument_noise(InstrumentKind::kAccelerometer);
      const std::string kinds = g && a ? "gyros and accelerometers" : g ? "gyros only; the accelerometers have none" : "accelerometers only; the gyros have none";
      return "the spec's own noise terms (" + kinds + "), in " + laboratory_description(n.laboratory.name);
    }
  }
  return "";
}

nlohmann::json noise_json(const NoiseOption& n, const InstrumentSpec& spec) {
  nlohmann::json j = {{"model", noise_model_name(n.model)}, {"description", noise_description(n, spec)}};
  if (n.model == NoiseModel::kSpec) j["laboratory"] = n.laboratory.name;
  if (n.model == NoiseModel::kSpectra) j["file"] = n.given;
  return j;
}

}  // namespace isu
