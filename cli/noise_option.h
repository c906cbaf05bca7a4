#pragma once
// --noise MODEL and --laboratory LAB of a command (the model itself: calibration/noise_option.h).
#include "calibration/noise_option.h"
#include "cli/args.h"

namespace isu {

// --noise and --laboratory of a command, with the default for `spec` (resolve_noise_option).
inline NoiseOption noise_option_from_args(const Args& args, const InstrumentSpec& spec) {
  const auto given = [&](const char* name) { return args.has(name) ? std::optional<std::string>(args.value(name)) : std::nullopt; };
  return resolve_noise_option(given("noise"), given("laboratory"), spec);
}

}  // namespace isu
