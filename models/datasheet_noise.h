#pragma once
// The noise terms of a datasheet block (IEEE Std 952 gyros, Std 1293 accelerometers), read
// and written in one place for the instrument spec ("gyro": {"datasheet": {...}}) and the
// spectra files ("gyro_noise": {"datasheet": {...}}). docs/instrument-spec.md lists the keys.
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "models/json_fields.h"
#include "models/spectrum.h"

namespace isu {

// The noise keys a datasheet block takes for a gyro (rate) or an accelerometer. Each has the
// generic name of the spectra files and the datasheet's own name (angle_random_walk or
// velocity_random_walk for random_walk; acceleration_random_walk for an accelerometer's
// rate_random_walk); a block may use either, not both.
std::vector<std::string> datasheet_noise_keys(bool gyro);

// Reads those keys of `d` (other keys are the caller's), each with its unit; negative values,
// a corner order that is not low < high, a quantization without its sample time and a
// correlation time with explicit corners are refused, naming the field.
DatasheetNoise read_datasheet_noise(const JsonObject& d, bool gyro);

// The same terms as JSON in display units (deg/sqrt(h), deg/h, m/s/sqrt(h), ug, ...), only those
// that are set: read_datasheet_noise reads them back to the same values.
nlohmann::json datasheet_noise_to_json(const DatasheetNoise& n, bool gyro);

bool has_noise(const DatasheetNoise& n);

}  // namespace isu
