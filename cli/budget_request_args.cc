#include "cli/budget_request_args.h"

#include "models/input_error.h"
#include "models/data_time.h"
#include "models/units.h"

namespace isu {

BudgetRequest budget_request_from_args(const Args& args) {
  BudgetRequest req;
  req.spec = args.has("spec") ? load_instrument_spec(args.value("spec"), "--spec") : default_instrument_spec();
  for (const auto& s : args.values("set")) apply_override(req.spec, s, "--set");

  auto given = [&](const char* name) { return args.has(name) ? std::optional<std::string>(args.value(name)) : std::nullopt; };
  req.earth = earth_from_text(args.has("latitude") ? parse_number(args.value("latitude"), "--latitude")
                                                    : Earth::source_default().latitude_rad / unit::kDeg,
                              given("earth-rate"),
                              given("gravity"), {"--latitude", "--gravity", "--earth-rate"});
  if (args.has("aids")) req.aids = parse_aids(args.value("aids"), "--aids");

  req.methods = parse_methods(split_commas(args.value_or("method", "level,gyrocompass")), "--method");
  std::vector<std::string> orientations;
  for (const auto& o : args.values("orientation"))
    for (const auto& item : split_commas(o)) orientations.push_back(item);
  req.orientations = parse_orientation_arguments(orientations, req.earth.latitude_rad, "--orientation");
  if (args.has("dt")) req.dt_s = data_time_s_from_minutes(parse_number(args.value("dt"), "--dt"), "--dt", args.value("dt"));
  if (args.has("spectra")) req.spectra = load_spectra(args.value("spectra"), "--spectra");
  if (args.has("bubble")) req.bubble = parse_bubble(args.value("bubble"), "--bubble");
  return req;
}

}  // namespace isu
