// The plan-design chart of isu report (issue 18): the predicted one-sigma of the gyro biases
// against the table time, for plans designed to each of a range of targets and for the plans of
// cases/plans (docs/plan-design.md).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "calibration/noise_option.h"
#include "calibration/plan_design.h"
#include "calibration/plan_information.h"
#include "models/input_error.h"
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
  // The readings' noise as isu design-plan takes it by default for this spec: its own noise terms
  // (in the source's laboratory) when it has them, else readout quantization alone.
  const NoiseOption noise = resolve_noise_option(std::nullopt, std::nullopt, spec);
  ch.caption = "Designed: isu design-plan for each target (gyro.bias=TARGET, the full model estimated, " + noise_description(noise, spec) +
               ", the default table and candidates); standard: the plans of cases/plans, predicted the same way (their "
               "information, inverted). Each point's one-sigma is the worst of the three gyros.";
  auto worst_gyro_bias = [](const Eigen::VectorXd& sigma) {
    double w = 0.0;
    for (int k = 0; k < 3; ++k) w = std::max(w, sigma[gyro_index(k, kGyroBias)]);
    return w;
  };
  const std::vector<double> targets_deg_h = {0.003, 0.005, 0.01, 0.02};
  std::vector<double> hours(targets_deg_h.size(), 0.0), sigma(targets_deg_h.size(), 0.0);
  std::vector<std::string> refused(targets_deg_h.size());
  parallel_for(int(targets_deg_h.size()), 2, [&](int i) {
    DesignOptions o;
    o.spec = spec;
    o.earth = earth;
    o.noise = noise_option_spectra(noise);
    for (auto& t : parse_coefficient_targets("gyro.bias=" + format_number(targets_deg_h[std::size_t(i)]) + "deg/h", "report"))
      o.targets.push_back(t);
    try {
      const DesignResult r = design_plan(o);
      hours[std::size_t(i)] = r.total_time_s / 3600.0;
      sigma[std::size_t(i)] = worst_gyro_bias(r.predicted_sigma);  // the design's own prediction
    } catch (const InputError& e) {
      refused[std::size_t(i)] = e.what();  // a plan this spec cannot have: said in the caption, not a failed report
    }
  });
  Series designed{"designed (isu design-plan)", {}, {}};
  for (std::size_t i = 0; i < targets_deg_h.size(); ++i)
    if (refused[i].empty()) designed.x.push_back(hours[i]), designed.y.push_back(sigma[i]);
  for (std::size_t i = 0; i < targets_deg_h.size(); ++i)
    if (!refused[i].empty()) {
      ch.caption += " No plan is designed to " + format_number(targets_deg_h[i]) + " deg/h: " + refused[i] + ".";
      break;
    }
  if (!designed.x.empty()) ch.series.push_back(designed);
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
