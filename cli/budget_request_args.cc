#include "cli/budget_request_args.h"
#include <nlohmann/json.hpp>

#include "cli/noise_option.h"

#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/data_time.h"
#include "models/units.h"

namespace isu {

BudgetRequest budget_request_from_args(const Args& args) {
  BudgetRequest req;
  req.spec = args.has("spec") ? load_instrument_spec(args.value("spec"), "--spec") : default_instrument_spec();
  apply_overrides(req.spec, args.values("set"), "--set");

  auto given = [&](const char* name) { return args.has(name) ? std::optional<std::string>(args.value(name)) : std::nullopt; };
  req.earth = earth_from_text(args.has("latitude") ? parse_number_or_quantity(args.value("latitude"), dim::kAngle, unit::kDeg, "--latitude", "48.1, 48.1deg, 0.84rad") / unit::kDeg
                                                    : Earth::source_default().latitude_rad / unit::kDeg,
                              given("earth-rate"),
                              given("gravity"), {"--latitude", "--gravity", "--earth-rate"});
  if (args.has("aids")) req.aids = parse_aids(args.value("aids"), "--aids");

  req.methods = parse_methods(split_commas(args.value_or("method", "level,gyrocompass")), "--method");
  std::vector<std::string> orientations;
  for (const auto& o : args.values("orientation")) {
    const std::vector<std::string> items = split_commas(o);
    for (std::size_t i = 0; i < items.size(); ++i) {
      // "ypr=0,0,90deg" is one orientation: its three angles stay together.
      if (items[i].rfind("ypr=", 0) == 0 && i + 2 < items.size()) {
        orientations.push_back(items[i] + "," + items[i + 1] + "," + items[i + 2]);
        i += 2;
      } else {
        orientations.push_back(items[i]);
      }
    }
  }
  req.orientations = parse_orientation_arguments(orientations, req.earth.latitude_rad, "--orientation");
  if (args.has("dt"))
    req.dt_s = data_time_s_from_minutes(
        parse_number_or_quantity(args.value("dt"), dim::kTime, unit::kMinute, "--dt", "10, 10min, 600s, 0.5h") / unit::kMinute, "--dt",
        args.value("dt"));
  if (args.has("spectra") && args.has("laboratory"))
    throw InputError("--laboratory", "given with --spectra; allowed: one of them (a spectra file carries its own laboratory)");
  if (args.has("spectra")) {
    req.spectra = load_spectra(args.value("spectra"), "--spectra");
    req.laboratory = "the laboratory of the spectra file " + args.value("spectra") + " (its tilt and vibration)";
  }
  if (args.has("laboratory")) {
    const LaboratoryNoise lab = laboratory_option(args.value("laboratory"));
    req.spectra = lab.spectra;
    req.laboratory = laboratory_description(lab.name);
  }
  if (args.has("bubble")) req.bubble = parse_bubble(args.value("bubble"), "--bubble");
  return req;
}

}  // namespace isu
