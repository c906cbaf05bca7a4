#pragma once
/// \file
/// The readings' noise model of design-plan, simulate-calibration and calibrate (--noise MODEL and
/// --laboratory LAB on the command line, noise= and laboratory= in Python):
/// the readings' noise is none (quantization only), source (Appendix A), a spectra file
/// (isu.spectra/1), or spec: the spec's own datasheet terms in a laboratory (source: Appendix A's
/// pier tilt and vibration, the default; none; or a spectra file's tilt and vibration). The default
/// is spec when the spec has noise terms, else none; either way the output says which.
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "calibration/calibration_data.h"
#include "models/instrument_spec.h"

namespace isu {

/// A readings noise option (--noise, --laboratory) as parsed.
struct NoiseOption {
  NoiseModel model = NoiseModel::kNone;  ///< The noise model.
  std::optional<CaltimeSpectra> file;  ///< kSpectra: the spectra file, parsed
  LaboratoryNoise laboratory;              ///< kSpec: the laboratory (the source's unless given)
  std::string given;                   ///< as given ("" when defaulted)
};
/// One model from its text alone (no laboratory, no default): none, source, spec or a spectra file.
NoiseOption parse_noise_option(const std::string& value, const std::string& field = "--noise");
/// The noise and laboratory as given (nullopt: not given), with the default for `spec` (spec when it
/// has noise terms, else none); checks that spec noise has terms to come from and that a laboratory
/// goes with spec noise only. `noise_field`, `laboratory_field` name them in messages (--noise, noise).
NoiseOption resolve_noise_option(const std::optional<std::string>& noise, const std::optional<std::string>& laboratory,
                                 const InstrumentSpec& spec, const std::string& noise_field = "--noise",
                                 const std::string& laboratory_field = "--laboratory");
/// A laboratory: "source", "none", or a spectra file (read and parsed); InputError naming `field` otherwise.
LaboratoryNoise laboratory_option(const std::string& value, const std::string& field = "--laboratory");

/// The spectra the readings are simulated and whitened with (nullopt for none; for spec the
/// laboratory's tilt and vibration alone: the instrument's noise is the spec's).
std::optional<CaltimeSpectra> noise_option_spectra(const NoiseOption& n);
/// One line for the output: "the spec's own noise terms (gyros, accelerometers) in the source's laboratory ...".
std::string noise_description(const NoiseOption& n, const InstrumentSpec& spec);
/// The same as JSON: {"model", "laboratory" (spec only), "description"}.
nlohmann::json noise_json(const NoiseOption& n, const InstrumentSpec& spec);

}  // namespace isu
