#pragma once
/// \file
/// The document of isu design-plan --report (isu.plan-design/1, docs/plan-design.md): the designed
/// plan with its bound, its targets' predicted one-sigmas (with the alignment's noise and
/// quantization beside a budget target), every coefficient's predicted one-sigma, and the same
/// predictions for the plans it is compared with. The command line and the Python module both
/// build it here.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "calibration/noise_option.h"
#include "calibration/plan_design.h"

namespace isu {

/// A plan's predicted one-sigma of each target (nullopt: the plan holds a coefficient the target needs).
struct PlanComparison {
  ///@{
  /// The plan's name and file.
  std::string name, file;
  ///@}
  double total_time_s = 0.0;  ///< The plan's table time (s).
  std::vector<std::optional<double>> predicted;  ///< printed units, per target
  std::vector<std::string> unobserved;           ///< held: the plan does not observe them
  Eigen::VectorXd sigma;                         ///< every coefficient's predicted one-sigma
  std::vector<bool> estimated;                   ///< by the plan, less those it does not observe
};

/// A plan to compare with, read once (before the design, so that a bad file is refused first).
struct ComparedPlan {
  std::string file;  ///< Where it was read from.
  CalibrationPlan plan;  ///< The plan.
};
/// The plans of `files`, each read strictly; InputError naming `field`.
std::vector<ComparedPlan> load_compared_plans(const std::vector<std::string>& files, const std::string& field = "--compare");

/// The plan under the design's spec, noise and quantization, against its targets.
PlanComparison compare_plan(const ComparedPlan& plan, const DesignOptions& options);

/// Every plan (*.json) of a folder, sorted by name: the shipped plans for `cases_dir("plans")`.
std::vector<std::string> plan_files(const std::string& dir);

/// What a design's report shows beside the design.
struct PlanDesignReportInputs {
  double alignment_time_s = 600.0;                         ///< a budget target's alignment data time
  std::vector<std::optional<AlignmentParts>> alignment;    ///< per target: its alignment parts (budget targets)
  std::vector<PlanComparison> comparisons;  ///< The compared plans' predictions.
  NoiseOption noise;                                       ///< the readings' noise (the document says it: noise_json)
};

/// What the report adds to a design: each budget target's alignment parts over `alignment_time_s` in
/// the noise option's laboratory (spec noise: its own; else the source's), every plan of `compared`
/// predicted under the design's options, and the noise option's description (the laboratory was
/// checked when the noise option was read).
PlanDesignReportInputs plan_design_report_inputs(const DesignOptions& options, const DesignResult& result, const NoiseOption& noise,
                                                 double alignment_time_s, const std::vector<ComparedPlan>& compared);

/// The isu.plan-design/1 document.
nlohmann::json plan_design_report_json(const DesignOptions& options, const DesignResult& result, const PlanDesignReportInputs& in);

}  // namespace isu
