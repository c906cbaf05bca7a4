#include "calibration/plan_design_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "calibration/plan_information.h"
#include "models/json_fields.h"
#include "models/version.h"

namespace isu {
namespace fs = std::filesystem;
namespace {

// Every coefficient's predicted one-sigma; null where the plan holds it.
nlohmann::json coefficient_sigmas(const Eigen::VectorXd& sigma, const std::vector<bool>& estimated) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < kCoefficientCount; ++i)
    out.push_back({{"name", coefficient_name(i)}, {"unit", coefficient_info(i).display_unit},
                   {"predicted_one_sigma", estimated[std::size_t(i)] ? nlohmann::json(sigma[i]) : nlohmann::json(nullptr)}});
  return out;
}

}  // namespace

std::vector<ComparedPlan> load_compared_plans(const std::vector<std::string>& files, const std::string& field) {
  std::vector<ComparedPlan> out;
  for (const auto& f : files) out.push_back({f, load_calibration_plan(f, field)});
  return out;
}

PlanComparison compare_plan(const ComparedPlan& compared, const DesignOptions& o) {
  PlanComparison c;
  c.file = compared.file;
  const CalibrationPlan& plan = compared.plan;
  c.name = plan.name;
  c.total_time_s = plan_table_time_s(plan, o.table);
  std::vector<int> unobserved;
  const CaltimeSpectra* noise = o.noise ? &*o.noise : nullptr;
  const Eigen::MatrixXd C = predicted_covariance(plan, o.spec, noise, o.quantization, &unobserved);
  std::vector<bool> est = estimated_coefficients(plan);
  for (const int i : unobserved) est[std::size_t(i)] = false;
  for (const int i : unobserved) c.unobserved.push_back(coefficient_name(i));
  c.sigma = C.diagonal().cwiseMax(0.0).cwiseSqrt();
  c.estimated = est;
  for (const auto& t : o.targets) {
    bool held = false;
    for (int i = 0; i < kCoefficientCount; ++i) held = held || (t.W.row(i).norm() > 0 && !est[std::size_t(i)]);
    if (held) c.predicted.push_back(std::nullopt);
    else c.predicted.push_back(std::sqrt(std::max((t.W.transpose() * C * t.W).trace(), 0.0)) / t.unit_si);
  }
  return c;
}

std::vector<std::string> plan_files(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

PlanDesignReportInputs plan_design_report_inputs(const DesignOptions& o, const DesignResult& r, const NoiseOption& noise,
                                                 double alignment_time_s, const std::vector<ComparedPlan>& compared) {
  PlanDesignReportInputs in;
  in.alignment_time_s = alignment_time_s;
  // A budget target is the calibration part of an alignment; over the alignment's own data time
  // its noise and quantization add to it (isu budget --dt): said beside the target.
  const CaltimeSpectra laboratory = noise.model == NoiseModel::kSpec ? noise.laboratory.spectra : source_spectra();
  for (std::size_t k = 0; k < o.targets.size(); ++k)
    in.alignment.push_back(
        alignment_parts(o.targets[k], r.targets[k].predicted * o.targets[k].unit_si, o.spec, o.earth, laboratory, alignment_time_s));
  for (const auto& c : compared) in.comparisons.push_back(compare_plan(c, o));
  in.noise = noise;
  return in;
}

nlohmann::json plan_design_report_json(const DesignOptions& o, const DesignResult& r, const PlanDesignReportInputs& in) {
  nlohmann::json report;
  report["schema"] = "isu.plan-design/1";
  report["isu_version"] = isu_version();
  report["total_time_s"] = r.total_time_s;
  report["relaxed_time_s"] = r.relaxed_time_s;
  report["lower_bound_s"] = r.lower_bound_s;
  // How far the rounded plan may be from the best possible, and the relaxation from its bound.
  report["above_bound"] = r.lower_bound_s > 0 ? r.total_time_s / r.lower_bound_s - 1.0 : 0.0;
  report["relaxation_gap"] = r.relaxed_time_s > 0 ? 1.0 - r.lower_bound_s / r.relaxed_time_s : 0.0;
  report["conditioning"] = r.conditioning;
  report["min_conditioning"] = o.min_conditioning;
  report["positions"] = r.plan.positions.size();
  report["candidates"] = r.candidates;
  report["design_points"] = r.design_points;
  report["iterations"] = r.iterations;
  report["noise"] = noise_json(in.noise, o.spec);
  report["quantization"] = o.quantization && o.spec.gyro_pulse_output && o.spec.accel_pulse_output;
  report["max_time_s"] = o.max_total_time_s;
  report["max_positions"] = o.max_positions;
  nlohmann::json targets = nlohmann::json::array();
  for (std::size_t k = 0; k < r.targets.size(); ++k) {
    const auto& t = r.targets[k];
    targets.push_back({{"name", t.name}, {"unit", t.unit}, {"target", t.target}, {"predicted", t.predicted}, {"met", t.predicted <= t.target * (1 + 1e-9)}});
    if (k < in.alignment.size() && in.alignment[k]) {
      const double u = o.targets[k].unit_si;
      targets.back()["alignment"] = {{"data_time_s", in.alignment_time_s},
                                     {"rule", "the designed calibration part with the alignment's noise and quantization one-sigma over its data "
                                              "time (isu budget --dt), root sum of squares"},
                                     {"noise", in.alignment[k]->noise_rad / u},
                                     {"quantization", in.alignment[k]->quantization_rad / u},
                                     {"combined", in.alignment[k]->combined_rad / u},
                                     {"combined_met", in.alignment[k]->combined_rad <= o.targets[k].sigma * (1 + 1e-9)}};
    }
  }
  report["targets"] = targets;
  report["coefficients"] = coefficient_sigmas(r.predicted_sigma, std::vector<bool>(kCoefficientCount, true));
  nlohmann::json comp = nlohmann::json::array();
  for (const auto& c : in.comparisons) {
    nlohmann::json ct = nlohmann::json::array();
    bool meets = true;
    for (std::size_t k = 0; k < c.predicted.size(); ++k) {
      const bool met = c.predicted[k] && *c.predicted[k] <= r.targets[k].target * (1 + 1e-9);
      meets = meets && met;
      ct.push_back({{"name", r.targets[k].name}, {"predicted", c.predicted[k] ? nlohmann::json(*c.predicted[k]) : nlohmann::json(nullptr)}, {"met", met}});
    }
    comp.push_back({{"plan", c.name}, {"file", fs::path(c.file).filename().string()}, {"total_time_s", c.total_time_s}, {"meets_targets", meets}, {"targets", ct}, {"unobserved", c.unobserved},
                    {"coefficients", coefficient_sigmas(c.sigma, c.estimated)}});
  }
  report["comparison"] = comp;
  report["plan"] = calibration_plan_to_json(r.plan);
  return report;
}

}  // namespace isu
