#include "cli/noise_option.h"

#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {

NoiseOption parse_noise_option(const std::string& noise, const std::string& field) {
  NoiseOption o;
  if (noise == "none") return o;
  if (noise == "source") {
    o.model = NoiseModel::kSource;
    return o;
  }
  // A spectra file (isu.spectra/1): checked now.
  if (noise.find(".json") == std::string::npos && noise.find('/') == std::string::npos)
    throw InputError(field, "\"" + excerpt(noise) + "\"; allowed: none, source, or a spectra file (isu.spectra/1)");
  o.model = NoiseModel::kSpectra;
  o.spectra_json = read_json_file(noise, field);
  parse_spectra(o.spectra_json, noise);
  return o;
}

}  // namespace isu
