// The plan-design chart of isu report (issue 18): the predicted one-sigma of the gyro biases
// against the table time, for plans designed to each of a range of targets and for the plans of
// cases/plans (docs/plan-design.md).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "calibration/plan_design.h"
#include "calibration/plan_information.h"
#include "models/units.h"
#include "reports/report_charts.h"
#include "simulate/parallel_for.h"

namespace isu {

std::vector<Chart> plan_design_charts(const InstrumentSpec& spec, const Earth& earth, const std::string& plans_dir) {
  Chart ch;
  ch.name = "plan-design-gyro-bias";
  ch.title = "Calibration plans: the gyro bias one-sigma against table time, designed and standard";
  ch.xlabel = "table time, moves and settling included (h)";
  ch.ylabel = "predicted one-sigma of the worst gyro bias (deg/h)";
  ch.logx = ch.logy = true;
  ch.caption = "Designed: isu design-plan for each target (gyro.bias=TARGET, the full model estimated, readout quantization, "
               "the default table and candidates); standard: the plans of cases/plans, predicted the same way (their "
               "information, inverted). Each point's one-sigma is the worst of the three gyros.";
  auto worst_gyro_bias = [](const Eigen::VectorXd& sigma) {
    double w = 0.0;
    for (int k = 0; k < 3; ++k) w = std::max(w, sigma[gyro_index(k, kGyroBias)]);
    return w;
  };
  const std::vector<double> targets_deg_h = {0.003, 0.005, 0.01, 0.02};
  std::vector<double> hours(targets_deg_h.size()), sigma(targets_deg_h.size());
  parallel_for(int(targets_deg_h.size()), 2, [&](int i) {
    DesignOptions o;
    o.spec = spec;
    o.earth = earth;
    for (auto& t : parse_coefficient_targets("gyro.bias=" + format_number(targets_deg_h[std::size_t(i)]) + "deg/h", "report"))
      o.targets.push_back(t);
    const DesignResult r = design_plan(o);
    hours[std::size_t(i)] = r.total_time_s / 3600.0;
    sigma[std::size_t(i)] = worst_gyro_bias(r.predicted_sigma);  // the design's own prediction
  });
  ch.series.push_back({"designed (isu design-plan)", hours, sigma});
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(plans_dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  const TableLimits table;
  for (const auto& f : files) {
    const CalibrationPlan plan = load_calibration_plan(f.string(), "cases/plans");
    std::vector<int> held;
    const Eigen::VectorXd C = predicted_covariance(plan, spec, nullptr, true, &held).diagonal().cwiseMax(0.0).cwiseSqrt();
    // A plan that estimates fewer terms (holding the rest at their nominal values) has fewer
    // nuisance terms to separate: its point is not the same model's, and its label says so.
    const bool subset = !plan.estimate_gyro.empty() || !plan.estimate_accelerometer.empty();
    ch.series.push_back({f.stem().string() + (subset ? " (cases/plans; estimates fewer terms)" : " (cases/plans)"),
                         {plan_table_time_s(plan, table) / 3600.0}, {worst_gyro_bias(C)}, true});
  }
  return {ch};
}

}  // namespace isu
