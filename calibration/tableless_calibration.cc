// The tableless calibration's options; its two fits are in the solver module
// (solver/ceres_tableless.cc), loaded on the first call by calibration/solver_module.cc.
#include "calibration/tableless_calibration.h"

#include "calibration/solver_module.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {

bool TablelessOptions::IsValid(std::string* why) const {
  if (!(gravity_m_s2 >= 1.0 && gravity_m_s2 <= 100.0)) {
    if (why) *why = "TablelessOptions.gravity_m_s2: " + format_number(gravity_m_s2) + "; allowed: 1 to 100 m/s^2";
    return false;
  }
  if (max_iterations < 1 || max_iterations > 10000) {
    if (why) *why = "TablelessOptions.max_iterations: " + std::to_string(max_iterations) + "; allowed: 1 to 10000";
    return false;
  }
  if (candidate_multiples.empty()) {
    if (why) *why = "TablelessOptions.candidate_multiples: empty; allowed: multiples above 0";
    return false;
  }
  return detection.IsValid(why);
}

TablelessResult calibrate_without_table(const ImuLog& log, const TablelessOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InputError("", why);
  return solver_module().calibrate_without_table(log, options);
}

TablelessResult calibrate_from_intervals(const ImuLog& log, StaticDetection detection, const TablelessOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InputError("", why);
  return solver_module().calibrate_from_intervals(log, std::move(detection), options);
}

}  // namespace isu
