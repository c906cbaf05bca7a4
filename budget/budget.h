#pragma once
// The alignment error budget: for each orientation and method, the sensitivities
// (Section 4), the calibration-error budget as one-sigma and worst case (Section 6)
// and, given a data time, the worst-case readout quantization (Section 3.3).
#include <optional>
#include <string>
#include <vector>

#include "budget/alignment_geometry.h"
#include "budget/propagation.h"
#include "budget/sensitivity.h"
#include "models/data_time.h"
#include "models/instrument_spec.h"
#include "models/orientation.h"

namespace isu {

struct BudgetRequest {
  InstrumentSpec spec = default_instrument_spec();
  std::vector<Orientation> orientations;
  std::vector<Method> methods;
  Earth earth = Earth::source_default();
  AlignmentAids aids;
  std::optional<double> dt_s;  // data time for the quantization block

  // The earth within its limits (models/earth.h), a rotation for every orientation
  // (rotation_defect), a valid spec (InstrumentSpec::IsValid: ranges, mounting, correlations), a data
  // time from kMinDataTimeS to kMaxDataTimeS. On failure `why` names the field (BudgetRequest.dt_s, ...).
  // run_budget and run_budget_case call it first.
  bool IsValid(std::string* why) const;
};

// The normalised component errors behind a block: d(g.B_k)/g and d(w.B_k)/W
// (one-sigma or bound), and for mirror alignment the four mirror angles (rad).
struct ComponentErrors {
  Vec3 g = Vec3::Zero();
  Vec3 w = Vec3::Zero();
  Eigen::Vector4d mirror_rad = Eigen::Vector4d::Zero();
};

// The linearised total rotation against the exact one, for the component errors at
// their worst-case bounds with the signs that maximise the linear total rotation.
struct LinearizationCheck {
  Eigen::VectorXd x;  // component errors used (6, or 4 for mirror)
  double dalpha_rad = 0.0;
  double linear_total_rotation_rad = 0.0;
  double exact_total_rotation_rad = 0.0;
};

struct BudgetResult {
  Orientation orientation;
  Method method = Method::kLevel;
  double latitude_deg = 0.0;
  AlignmentGeometry geometry;
  AlignmentSensitivity sensitivity;
  ComponentSensitivity components;
  ErrorBlock one_sigma, worst_case;
  ComponentErrors one_sigma_components, worst_case_components;
  std::optional<ErrorBlock> quantization;
  ComponentErrors quantization_components;
  LinearizationCheck check;
};

BudgetResult run_budget_case(const BudgetRequest& request, const Orientation& orientation, Method method);
std::vector<BudgetResult> run_budget(const BudgetRequest& request);

}  // namespace isu
