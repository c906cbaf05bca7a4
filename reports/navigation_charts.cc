// The report's navigation charts (issue 33): the horizontal position one-sigma against time after
// alignment, from the alignment's correlated start, a perfect one and an uncorrelated one, with the
// Schuler period marked; and the contributors to the final horizontal variance.
#include <algorithm>
#include <cmath>

#include "models/units.h"
#include "navigate/navigation.h"
#include "reports/report_charts.h"

namespace isu {

std::vector<Chart> navigation_charts(const BudgetRequest& request, NavigationSummary* summary) {
  NavigateOptions o;
  o.budget = request;
  o.orientation = request.orientations.empty() ? nominal_case(1, request.earth.latitude_rad) : request.orientations.front();
  o.method = Method::kGyrocompass;
  const double schuler_s = schuler_period_s(request.earth);
  o.duration_s = std::ceil(1.25 * schuler_s / 60.0) * 60.0;
  o.output_interval_s = 30.0;
  Chart h;
  h.name = "navigation-horizontal-" + o.orientation.name;
  h.title = "Free-inertial horizontal position one-sigma after gyrocompassing, orientation " + o.orientation.name + " (isu navigate)";
  h.xlabel = "time after alignment (min)";
  h.ylabel = "horizontal position one-sigma (m)";
  h.x_from_zero = h.y_from_zero = true;
  NavigationResult aligned;
  double top = 0.0;
  NavigationSummary sum;
  sum.orientation = o.orientation.name;
  sum.duration_s = o.duration_s;
  for (InitialAttitude initial : {InitialAttitude::kAligned, InitialAttitude::kIndependent, InitialAttitude::kPerfect}) {
    o.initial = initial;
    NavigationResult r = run_navigation(o);
    Series s;
    s.title = std::string(initial_attitude_name(initial)) + " start";
    for (const auto& p : r.points) {
      s.x.push_back(p.t_s / unit::kMinute);
      s.y.push_back(p.horizontal_m);
      top = std::max(top, p.horizontal_m);
    }
    const double last = r.points.empty() ? 0.0 : r.points.back().horizontal_m;
    (initial == InitialAttitude::kAligned ? sum.aligned_m : initial == InitialAttitude::kIndependent ? sum.independent_m : sum.perfect_m) = last;
    h.series.push_back(std::move(s));
    if (initial == InitialAttitude::kAligned) aligned = std::move(r);
  }
  Series mark;
  mark.title = "Schuler period";
  mark.dashed = true;
  mark.x = {schuler_s / unit::kMinute, schuler_s / unit::kMinute};
  mark.y = {0.0, top};
  h.series.push_back(mark);
  h.labels.push_back({schuler_s / unit::kMinute, top, "Schuler period " + format_number(schuler_s / unit::kMinute, 4) + " min", true});
  h.caption = "The instrument's calibration one-sigmas (and its datasheet noise) through the phi-angle error equations at rest; the "
              "aligned start is the alignment's own attitude error, correlated with the sensor errors that caused it.";
  Chart c;
  c.name = "navigation-contributors-" + o.orientation.name;
  c.title = "Share of the final horizontal variance after " + format_number(o.duration_s / unit::kMinute) + " min by source (aligned start)";
  c.xlabel = "source";
  c.ylabel = "share of the variance (%)";
  for (std::size_t i = 0; i < std::min<std::size_t>(12, aligned.contributors.size()); ++i) {
    if (i < 3) sum.contributors.emplace_back(aligned.contributors[i].name, aligned.contributors[i].share);
    c.bar_labels.push_back(aligned.contributors[i].name);
    c.bar_values.push_back(100.0 * aligned.contributors[i].share);
  }
  if (c.bar_labels.empty()) {
    c.bar_labels.push_back("(no contributor)");
    c.bar_values.push_back(0.0);
  }
  if (summary) *summary = sum;
  return {h, c};
}

}  // namespace isu
