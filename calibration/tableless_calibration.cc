// The tableless calibration's options and entry points; its fits are in tableless_solve.cc.
#include "calibration/tableless_calibration.h"

#include "calibration/log_plausibility.h"
#include "calibration/tableless_solve.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {

Eigen::Matrix3d accel_triad_matrix(const double* p) {
  Eigen::Matrix3d T;
  T << 1, -p[0], p[1], 0, 1, -p[2], 0, 0, 1;
  return T * Eigen::Vector3d(p[3], p[4], p[5]).asDiagonal();
}

bool TablelessOptions::IsValid(std::string* why) const {
  if (!(gravity_m_s2 >= 1.0 && gravity_m_s2 <= 100.0)) {
    if (why) *why = "TablelessOptions.gravity_m_s2: " + format_number(gravity_m_s2) + "; allowed: 1 to 100 m/s^2";
    return false;
  }
  if (max_iterations < 1 || max_iterations > 10000) {
    if (why) *why = "TablelessOptions.max_iterations: " + std::to_string(max_iterations) + "; allowed: 1 to 10000";
    return false;
  }
  for (const auto& [name, v] : {std::pair<const char*, double>{"weak_fraction", weak_fraction}, {"weak_ratio", weak_ratio}})
    if (!(v > 0.0 && v < 1.0)) {
      if (why) *why = std::string("TablelessOptions.") + name + ": " + format_number(v) + "; allowed: above 0, below 1";
      return false;
    }
  for (const double w : candidate_windows_s)
    if (!(w > 0.0 && w <= 60.0)) {
      if (why) *why = "TablelessOptions.candidate_windows_s: " + format_number(w) + "; allowed: above 0 s, at most 60 s";
      return false;
    }
  if (automatic_window && candidate_windows_s.empty()) {
    if (why) *why = "TablelessOptions.candidate_windows_s: empty; allowed: windows above 0 s";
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
  check_log_plausible(log, options.gravity_m_s2);
  return tableless::calibrate_without_table(log, options);
}

TablelessResult calibrate_from_intervals(const ImuLog& log, StaticDetection detection, const TablelessOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InputError("", why);
  check_log_plausible(log, options.gravity_m_s2);
  return tableless::calibrate_from_intervals(log, std::move(detection), options);
}

}  // namespace isu
