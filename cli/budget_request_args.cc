#include "cli/budget_request_args.h"

#include "models/input_error.h"
#include "models/units.h"

namespace isu {

BudgetRequest budget_request_from_args(const Args& args) {
  BudgetRequest req;
  req.spec = args.has("spec") ? load_instrument_spec(args.value("spec"), "--spec") : default_instrument_spec();
  for (const auto& s : args.values("set")) apply_override(req.spec, s, "--set");

  req.earth = Earth::source_default();
  if (args.has("latitude")) req.earth.latitude_rad = parse_number(args.value("latitude"), "--latitude") * unit::kDeg;
  if (args.has("earth-rate"))
    req.earth.earth_rate_rad_s = parse_quantity(args.value("earth-rate"), dim::kAngularRate, "--earth-rate", "15.041 deg/h");
  if (args.has("gravity"))
    req.earth.gravity_m_s2 = parse_quantity(args.value("gravity"), dim::kAcceleration, "--gravity", "9.80665 m/s^2, 1 g");
  validate(req.earth, "--latitude", "--gravity", "--earth-rate");
  if (args.has("aids")) req.aids = parse_aids(args.value("aids"), "--aids");

  const std::string method = args.value_or("method", "level,gyrocompass");
  for (const auto& m : split_commas(method)) {
    if (m == "all") {
      req.methods = {Method::kLevel, Method::kGyrocompass, Method::kMirror};
      break;
    }
    req.methods.push_back(parse_method(m, "--method"));
  }

  std::vector<std::string> orientations;
  for (const auto& o : args.values("orientation"))
    for (const auto& item : split_commas(o)) orientations.push_back(item);
  if (orientations.empty() || (orientations.size() == 1 && orientations[0] == "all"))
    orientations = {"case1", "case2", "case3", "case4"};
  for (const auto& o : orientations) req.orientations.push_back(parse_orientation_argument(o, req.earth.latitude_rad, "--orientation"));

  if (args.has("dt")) {
    const double dt_min = parse_number(args.value("dt"), "--dt");
    if (!(dt_min * unit::kMinute >= kMinDataTimeS) || dt_min * unit::kMinute > kMaxDataTimeS)
      throw InputError("--dt", "\"" + excerpt(args.value("dt")) + "\" minutes is out of range; allowed: a data time from 0.001 to 1e6 minutes");
    req.dt_s = dt_min * unit::kMinute;
  }
  return req;
}

}  // namespace isu
