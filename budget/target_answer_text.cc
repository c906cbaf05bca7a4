#include "budget/target_answer_text.h"

#include <cstdio>

#include "models/units.h"

namespace isu {
namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

std::string minutes_text(double s) { return fmt(s < 60.0 ? "%.3g min" : "%.4g min", s / unit::kMinute); }

std::vector<BudgetTargetAnswers> answer_targets(const BudgetRequest& request, const std::vector<BudgetResult>& results,
                                                const std::vector<BudgetTarget>& targets) {
  NoiseVarianceCache cache(request);
  std::vector<BudgetTargetAnswers> out;
  for (const auto& t : targets) out.push_back({t, time_to_target(request, results, t, cache)});
  return out;
}

std::string target_as_given(const BudgetTarget& t) {
  const auto eq = t.text.find('=');
  return eq == std::string::npos ? t.text : t.text.substr(eq + 1);
}

std::string target_answer_text(const BudgetResult& r, const BudgetTarget& t, const TargetAnswer& a, double unit_rad,
                               const std::string& unit_name, const char* angle_format) {
  auto angle = [&](double rad) { return fmt(angle_format, rad / unit_rad) + " " + unit_name; };
  // No data time changes it: level alignment takes its azimuth from the autocollimator.
  if (r.method == Method::kLevel && t.measure == ErrorMeasure::kAzimuth)
    return (a.dt_s ? "given by the autocollimator (met: " : "given by the autocollimator (not met: ") + angle(a.calibration_rad) + ")";
  if (a.dt_s && *a.dt_s <= kMinDataTimeS) return "met already at the shortest data time searched, " + fmt("%.4g s", *a.dt_s);
  if (a.dt_s) return minutes_text(*a.dt_s) + " (" + fmt("%.4g s", *a.dt_s) + ")";
  std::string s = "never: " + a.reason + "; calibration part " + angle(a.calibration_rad) + ", least combined " + angle(a.floor_rad);
  if (a.floor_dt_s > 0.0) s += " at " + minutes_text(a.floor_dt_s);
  return s;
}

}  // namespace isu
