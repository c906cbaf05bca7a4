#pragma once
// --noise MODEL: none, source (Appendix A) or a spectra file (isu.spectra/1); shared by
// simulate-calibration and design-plan.
#include <string>

#include <nlohmann/json.hpp>

#include "calibration/calibration_data.h"

namespace isu {

struct NoiseOption {
  NoiseModel model = NoiseModel::kNone;
  nlohmann::json spectra_json;  // for kSpectra: the file, checked
};
NoiseOption parse_noise_option(const std::string& value, const std::string& field = "--noise");

}  // namespace isu
