#pragma once
// isu import-noise's engine: the noise terms of a Kalibr / allan_variance_ros imu.yaml put into a
// base spec's own JSON, so that the output keeps the base's form (a compact spec stays compact),
// every base term the YAML does not replace stays, and each term is written in the datasheet's
// unit (deg/sqrt(h), deg/h/sqrt(h), m/s/sqrt(h), ug/sqrt(h)). It lists what was kept, replaced and
// added, and remarks on values far outside the usual range of datasheets.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>  // the base spec is given as JSON; the result holds parsed data and the written text

#include "models/instrument_spec.h"

namespace isu {

struct NoiseImportTerm {
  std::string kind;      // "gyro", "accelerometer"
  std::string term;      // the datasheet's name: angle_random_walk, bias_instability, ...
  std::string action;    // "kept", "replaced", "added"
  std::string value;     // as written, in the datasheet's unit
  std::string previous;  // the base's, for "replaced"
};

struct NoiseImport {
  InstrumentSpec spec;       // the imported spec: the base's terms with the YAML's noise
  std::string document;      // the same as isu.instrument/1 text in the base's own form (what --out writes)
  std::vector<NoiseImportTerm> terms;
  std::vector<std::string> remarks;  // values far outside the usual range, named with it
};

// `base_json`: the base spec's JSON (null: a compact spec with no calibration terms, named after the
// YAML). `name`: replaces the spec's name. Throws InputError naming the YAML's key or the field.
NoiseImport import_noise(const std::string& yaml_path, const nlohmann::json* base_json, const std::string& base_label,
                         const std::optional<std::string>& name);

}  // namespace isu
