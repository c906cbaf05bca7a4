#include "cli/budget_table.h"

#include <cstdio>
#include <string>

#include "models/units.h"

namespace isu {
namespace {
std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
}  // namespace

void print_budget_table(std::ostream& os, const BudgetRequest& req, const std::vector<BudgetResult>& results) {
  const double as = unit::kArcsec;
  os << "isu budget: " << req.spec.name << "\n"
     << "latitude " << fmt("%.4g", req.earth.latitude_rad / unit::kDeg) << " deg, earth rate "
     << fmt("%.5g", req.earth.earth_rate_rad_s / unit::kDegPerHour) << " deg/h, g "
     << fmt("%.6g", req.earth.gravity_m_s2) << " m/s^2, aids " << aids_to_string(req.aids);
  if (req.dt_s) os << ", quantization over " << fmt("%.4g", *req.dt_s / unit::kMinute) << " min";
  os << "\n\n";
  os << "                          one-sigma (arcsec)                 worst case (arcsec)";
  if (req.dt_s) os << "        quant.";
  os << "\n";
  os << "orientation method       up    east   north   total     up    east   north   total";
  if (req.dt_s) os << "     total";
  os << "\n";
  for (const auto& r : results) {
    char line[256];
    std::snprintf(line, sizeof line, "%-11s %-11s %6.2f %7.2f %7.2f %7.2f %6.2f %7.2f %7.2f %7.2f",
                  r.orientation.name.c_str(), method_name(r.method), r.one_sigma.cone.up / as,
                  r.one_sigma.cone.east / as, r.one_sigma.cone.north / as, r.one_sigma.total / as,
                  r.worst_case.cone.up / as, r.worst_case.cone.east / as, r.worst_case.cone.north / as,
                  r.worst_case.total / as);
    os << line;
    if (req.dt_s) os << (r.quantization ? fmt(" %9.1f", r.quantization->total / as) : std::string("         -"));
    os << "\n";
  }
  const auto defaulted = req.spec.defaulted_bounds();
  if (!defaulted.empty())
    os << "(worst case: " << defaulted.size() << " coefficients have no bound in the spec and use 3 x their one-sigma)\n";
  os << "\nlargest contributors to the one-sigma total rotation (share of its variance):\n";
  for (const auto& r : results) {
    os << "  " << r.orientation.name << " " << method_name(r.method) << ":";
    int shown = 0;
    for (const auto& c : r.one_sigma.contributors) {
      if (shown == 3 || c.total < 0.005) break;
      os << (shown ? "," : "") << " " << c.name << " " << fmt("%.0f%%", 100.0 * c.total);
      ++shown;
    }
    if (shown == 0) os << " none (all one-sigmas are zero)";
    os << "\n";
  }
}

}  // namespace isu
