#pragma once
/// \file
/// The alignment error budget: for each orientation and method, the sensitivities
/// (Section 4), the calibration-error budget as one-sigma and worst case (Section 6)
/// and, given a data time, the worst-case readout quantization (Section 3.3).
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

/// What to budget: the instrument, the orientations and methods, the site, the aids and, optionally, a data time.
struct BudgetRequest {
  InstrumentSpec spec = default_instrument_spec();  ///< The instrument: its coefficient one-sigmas and worst cases (Chart 6-10 by default).
  std::vector<Orientation> orientations;  ///< The body orientations to budget (the four cases of Section 4 by default, or any rotation).
  std::vector<Method> methods;  ///< The alignment methods: level, gyrocompass, mirror.
  Earth earth = Earth::source_default();  ///< The site: latitude, earth rate and gravity.
  AlignmentAids aids;  ///< The external references: the azimuth mirror's and the bubble level's errors.
  std::optional<double> dt_s;  ///< data time: adds the quantization and noise parts
  /// The laboratory's spectra, and the instruments' noise where the spec has none (caltime's
  /// spectra; the source's Appendix A by default), and the bubble-level model of the tilt.
  CaltimeSpectra spectra = source_spectra();
  BubbleModel bubble = BubbleModel::kNone;  ///< The bubble-level model applied to the tilt in the noise part.
  /// The laboratory `spectra` stands for, as the budget's header and JSON name it.
  std::string laboratory = "the source's laboratory (Appendix A: pier tilt and vibration)";

  /// The earth within its limits (models/earth.h), a rotation for every orientation
  /// (rotation_defect), a valid spec (InstrumentSpec::IsValid: ranges, mounting, correlations), a data
  /// time from kMinDataTimeS to kMaxDataTimeS. On failure `why` names the field (BudgetRequest.dt_s, ...).
  /// run_budget and run_budget_case call it first.
  bool IsValid(std::string* why) const;
};

/// The normalised component errors behind a block: d(g.B_k)/g and d(w.B_k)/W
/// (one-sigma or bound), and for mirror alignment the four mirror angles (rad).
struct ComponentErrors {
  Vec3 g = Vec3::Zero();  ///< d(g.B_k)/g, k = 1..3 (dimensionless).
  Vec3 w = Vec3::Zero();  ///< d(w.B_k)/W, k = 1..3 (dimensionless).
  Eigen::Vector4d mirror_rad = Eigen::Vector4d::Zero();  ///< The four mirror angles (rad), for mirror alignment.
};

/// The linearised total rotation against the exact one, for the component errors at
/// their worst-case bounds with the signs that maximise the linear total rotation.
struct LinearizationCheck {
  Eigen::VectorXd x;  ///< component errors used (6, or 4 for mirror)
  double dalpha_rad = 0.0;  ///< The exact rotation angle between the true and the computed alignment (rad).
  double linear_total_rotation_rad = 0.0;  ///< The linearised total rotation from dT (rad).
  double exact_total_rotation_rad = 0.0;  ///< The total rotation of the exactly computed alignment (rad).
};

/// The budget of one orientation and method.
struct BudgetResult {
  Orientation orientation;  ///< The body orientation budgeted.
  Method method = Method::kLevel;  ///< The alignment method.
  double latitude_deg = 0.0;  ///< The latitude of the site (deg).
  AlignmentGeometry geometry;  ///< The alignment matrix T and the vectors it is computed from (Section 4).
  AlignmentSensitivity sensitivity;  ///< dT and dT·Tᵀ against each normalised component error (Charts 6-3 to 6-6).
  ComponentSensitivity components;  ///< The component errors against each instrument coefficient.
  ///@{
  /// The calibration-error part: one-sigma (root sum of squares) and worst case (sum of magnitudes).
  ErrorBlock one_sigma, worst_case;
  ///@}
  ///@{
  /// The component errors behind one_sigma and worst_case.
  ComponentErrors one_sigma_components, worst_case_components;
  ///@}
  /// The calibration part as roll, pitch and heading errors (budget/attitude_errors.h); none where
  /// the orientation's pitch is ±90 deg (B1 vertical).
  ///@{
  /// Roll, pitch and heading errors of one_sigma and worst_case.
  std::optional<AttitudeAngles> attitude_one_sigma, attitude_worst_case;
  ///@}
  std::optional<ErrorBlock> quantization;  ///< With a data time: the readout quantization's worst case (Section 3.3).
  ComponentErrors quantization_components;  ///< The component errors behind quantization.
  /// The worst case of the quantization that a set of readout errors within their bounds can
  /// produce (propagation.h): the cone angles and total rotation at or below `quantization`'s bounds.
  std::optional<AttainableWorstCase> quantization_attainable;
  /// With a data time (not for mirror alignment): the noise part (one-sigma), the quantization as
  /// a one-sigma (each readout error uniform within its bound: bound / sqrt(3)), and the combined
  /// one-sigma of calibration, quantization and noise (independent parts: the element variances add).
  std::optional<ErrorBlock> noise;
  std::optional<ErrorBlock> quantization_one_sigma;  ///< With a data time: the quantization as a one-sigma.
  std::optional<ErrorBlock> combined;  ///< With a data time: calibration, quantization and noise combined (one-sigma).
  LinearizationCheck check;  ///< The linearised total rotation against the exact one at the worst-case inputs.
  /// The first-order analysis breaks down (docs/budget-json.md): the exact total rotation at the
  /// worst-case inputs differs from the linear one by more than kLinearizationTolerance of it.
  bool linearization_breaks_down() const;
  /// The combined one-sigma total rotation (or, without a data time, the calibration one-sigma)
  /// beyond kFirstOrderLimitRad: a first-order budget then only says that the method cannot align.
  bool beyond_first_order() const;
};

/// 0.1 rad (5.7 deg): where the second-order terms of the alignment reach 5 % of the first-order ones.
inline constexpr double kFirstOrderLimitRad = 0.1;

/// Relative disagreement between the exact and the linear worst-case total rotation beyond which
/// the budget says the first-order analysis breaks down. Second-order terms grow with the angle: the
/// source's own worst case (0.07 rad, gyrocompass) differs by 8 %; a tactical MEMS (0.8 rad) by 50 %.
inline constexpr double kLinearizationTolerance = 0.10;

/// An alignment error measure a target may name: azimuth (|(dT T^t)23|, the rotation about up),
/// level and up (the up cone angle), east, north, total (the total rotation angle).
enum class ErrorMeasure { kAzimuth, kLevel, kUp, kEast, kNorth, kTotal };
/// "azimuth", "level", "up", "east", "north" or "total".
const char* measure_name(ErrorMeasure m);
/// The measure a name gives; an InputError naming `field` otherwise.
ErrorMeasure parse_measure(const std::string& name, const std::string& field);
/// The measure's value in a block (rad).
double measure_value(const ErrorBlock& b, ErrorMeasure m);

/// A target "MEASURE=VALUE", e.g. azimuth=1mrad: the measure and the value in rad (above 0).
struct BudgetTarget {
  ErrorMeasure measure = ErrorMeasure::kAzimuth;  ///< The measure the target is on.
  double target_rad = 0.0;  ///< The target (rad).
  std::string text;  ///< The target as given, for messages and output.
};
/// Parses "MEASURE=VALUE" (e.g. "azimuth=1mrad"); an InputError naming `field` otherwise.
BudgetTarget parse_budget_target(const std::string& text, const std::string& field);

/// The parts of one case at a data time: quantization (worst case and one-sigma), noise, combined.
void add_time_parts(const BudgetRequest& request, BudgetResult& result, double dt_s, const NoiseVariances& v);

/// The shortest data time at which a case's combined one-sigma `measure` meets `target_rad`
/// (searched from kMinDataTimeS to kMaxDataTimeS). Never reached: dt_s empty, with the floor
/// (the least combined value found, where) and why.
struct TargetAnswer {
  ErrorMeasure measure = ErrorMeasure::kAzimuth;  ///< The measure the target is on.
  double target_rad = 0.0;  ///< The target (rad).
  std::optional<double> dt_s;  ///< The shortest data time that meets the target (s); empty when none does.
  ///@{
  /// the least combined value over the data times searched
  double floor_rad = 0.0, floor_dt_s = 0.0;
  ///@}
  double calibration_rad = 0.0;                 ///< the calibration part alone (no data time lowers it)
  std::string reason;                           ///< why it is never met
};
/// The noise variances at each data time asked, computed once for all the cases of one request.
class NoiseVarianceCache {
 public:
  /// A cache for `request`, which must outlive it.
  explicit NoiseVarianceCache(const BudgetRequest& request) : request_(request) {}
  /// The noise variances at data time `dt_s` (s), computed on first use.
  const NoiseVariances& at(double dt_s);

 private:
  const BudgetRequest& request_;
  std::map<double, NoiseVariances> cache_;
};
/// The shortest data time at which `result`'s combined one-sigma `measure` meets `target_rad`.
TargetAnswer time_to_target(const BudgetRequest& request, const BudgetResult& result, ErrorMeasure measure, double target_rad,
                            NoiseVarianceCache& cache);
/// One target's answer for every result, in their order.
std::vector<TargetAnswer> time_to_target(const BudgetRequest& request, const std::vector<BudgetResult>& results,
                                         const BudgetTarget& target, NoiseVarianceCache& cache);

/// A case's one-sigma inputs, each with its column of dT and dT·Tᵀ (PropagationInput::J), for error
/// propagation beyond the alignment (isu navigate, navigate/navigation.h): the alignment's attitude
/// error is their linear function, so a caller that also carries what the same inputs do later keeps
/// the correlation exact.
struct AlignmentErrorInputs {
  /// Every coefficient in flat order (kCoefficientCount of them, SI one-sigmas; zero columns where the
  /// method does not read the instrument), then the method's autocollimator angles (rad).
  std::vector<PropagationInput> calibration;
  /// The covariance of `calibration`'s inputs: the spec's coefficient covariance (its correlations),
  /// the autocollimator angles independent.
  Eigen::MatrixXd calibration_covariance;
  /// With a data time (not for mirror alignment): the readout quantization (one-sigma: bound / sqrt 3)
  /// and the noise over the data time, independent of each other and of the calibration.
  std::vector<PropagationInput> time_parts;
};
/// The inputs behind `result`, a case of `request` (run_budget_case).
AlignmentErrorInputs alignment_error_inputs(const BudgetRequest& request, const BudgetResult& result);

/// The budget of one orientation and method; IsValid first (InputError), GeometryError where the method is singular.
BudgetResult run_budget_case(const BudgetRequest& request, const Orientation& orientation, Method method);
/// The budget of every orientation and method of `request`, orientations first.
std::vector<BudgetResult> run_budget(const BudgetRequest& request);

}  // namespace isu
