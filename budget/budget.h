#pragma once
// The alignment error budget: for each orientation and method, the sensitivities
// (Section 4), the calibration-error budget as one-sigma and worst case (Section 6)
// and, given a data time, the worst-case readout quantization (Section 3.3).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "budget/alignment_geometry.h"
#include "budget/attitude_errors.h"
#include "budget/propagation.h"
#include "budget/noise_budget.h"
#include "budget/sensitivity.h"
#include "caltime/caltime.h"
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
  std::optional<double> dt_s;  // data time: adds the quantization and noise parts
  // The laboratory's spectra, and the instruments' noise where the spec has none (caltime's
  // spectra; the source's Appendix A by default), and the bubble-level model of the tilt.
  CaltimeSpectra spectra = source_spectra();
  BubbleModel bubble = BubbleModel::kNone;
  // The laboratory `spectra` stands for, as the budget's header and JSON name it.
  std::string laboratory = "the source's laboratory (Appendix A: pier tilt and vibration)";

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
  // The calibration part as roll, pitch and heading errors (budget/attitude_errors.h); none where
  // the orientation's pitch is ±90 deg (B1 vertical).
  std::optional<AttitudeAngles> attitude_one_sigma, attitude_worst_case;
  std::optional<ErrorBlock> quantization;
  ComponentErrors quantization_components;
  // The worst case of the quantization that a set of readout errors within their bounds can
  // produce (propagation.h): the cone angles and total rotation at or below `quantization`'s bounds.
  std::optional<AttainableWorstCase> quantization_attainable;
  // With a data time (not for mirror alignment): the noise part (one-sigma), the quantization as
  // a one-sigma (each readout error uniform within its bound: bound / sqrt(3)), and the combined
  // one-sigma of calibration, quantization and noise (independent parts: the element variances add).
  std::optional<ErrorBlock> noise;
  std::optional<ErrorBlock> quantization_one_sigma;
  std::optional<ErrorBlock> combined;
  LinearizationCheck check;
  // The first-order analysis breaks down (docs/budget-json.md): the exact total rotation at the
  // worst-case inputs differs from the linear one by more than kLinearizationTolerance of it.
  bool linearization_breaks_down() const;
  // The combined one-sigma total rotation (or, without a data time, the calibration one-sigma)
  // beyond kFirstOrderLimitRad: a first-order budget then only says that the method cannot align.
  bool beyond_first_order() const;
};

// 0.1 rad (5.7 deg): where the second-order terms of the alignment reach 5 % of the first-order ones.
inline constexpr double kFirstOrderLimitRad = 0.1;

// Relative disagreement between the exact and the linear worst-case total rotation beyond which
// the budget says the first-order analysis breaks down. Second-order terms grow with the angle: the
// source's own worst case (0.07 rad, gyrocompass) differs by 8 %; a tactical MEMS (0.8 rad) by 50 %.
inline constexpr double kLinearizationTolerance = 0.10;

// An alignment error measure a target may name: azimuth (|(dT T^t)23|, the rotation about up),
// level and up (the up cone angle), east, north, total (the total rotation angle).
enum class ErrorMeasure { kAzimuth, kLevel, kUp, kEast, kNorth, kTotal };
const char* measure_name(ErrorMeasure m);
ErrorMeasure parse_measure(const std::string& name, const std::string& field);
double measure_value(const ErrorBlock& b, ErrorMeasure m);

// A target "MEASURE=VALUE", e.g. azimuth=1mrad: the measure and the value in rad (above 0).
struct BudgetTarget {
  ErrorMeasure measure = ErrorMeasure::kAzimuth;
  double target_rad = 0.0;
  std::string text;
};
BudgetTarget parse_budget_target(const std::string& text, const std::string& field);

// The parts of one case at a data time: quantization (worst case and one-sigma), noise, combined.
void add_time_parts(const BudgetRequest& request, BudgetResult& result, double dt_s, const NoiseVariances& v);

// The shortest data time at which a case's combined one-sigma `measure` meets `target_rad`
// (searched from kMinDataTimeS to kMaxDataTimeS). Never reached: dt_s empty, with the floor
// (the least combined value found, where) and why.
struct TargetAnswer {
  ErrorMeasure measure = ErrorMeasure::kAzimuth;
  double target_rad = 0.0;
  std::optional<double> dt_s;
  double floor_rad = 0.0, floor_dt_s = 0.0;     // the least combined value over the data times searched
  double calibration_rad = 0.0;                 // the calibration part alone (no data time lowers it)
  std::string reason;                           // why it is never met
};
// The noise variances at each data time asked, computed once for all the cases of one request.
class NoiseVarianceCache {
 public:
  explicit NoiseVarianceCache(const BudgetRequest& request) : request_(request) {}
  const NoiseVariances& at(double dt_s);

 private:
  const BudgetRequest& request_;
  std::map<double, NoiseVariances> cache_;
};
TargetAnswer time_to_target(const BudgetRequest& request, const BudgetResult& result, ErrorMeasure measure, double target_rad,
                            NoiseVarianceCache& cache);
// One target's answer for every result, in their order.
std::vector<TargetAnswer> time_to_target(const BudgetRequest& request, const std::vector<BudgetResult>& results,
                                         const BudgetTarget& target, NoiseVarianceCache& cache);

BudgetResult run_budget_case(const BudgetRequest& request, const Orientation& orientation, Method method);
std::vector<BudgetResult> run_budget(const BudgetRequest& request);

}  // namespace isu
