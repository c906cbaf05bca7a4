#pragma once
/// \file
/// Optimal calibration plans (issue 18; docs/plan-design.md): the shortest table time whose
/// readings give every targeted coefficient (or alignment-budget quantity) its target one-sigma,
/// or the best one-sigmas for a fixed table time.
///
/// Design points are the candidate positions (axes and diagonals up, at two headings; whole-turn
/// rotations about each axis up; optional random directions or a given list) at each practical
/// dwell time. Each carries the information of its six readings (plan_information.h), which grows
/// with its data time as the readings' one-sigmas say (quantization: a fixed count, so as t²;
/// noise: caltime's integrals), and costs its dwell plus the table's move and settle time.
/// The relaxation puts a fraction w_d of the table time on each design point; with
/// M(w) = Σ w_d J_dᵀJ_d / cost_d (information per second), the time that meets every target k,
/// tr(W_kᵀ (T M(w))⁻¹ W_k) ≤ τ_k², is T(w) = max_k tr(W_kᵀ M(w)⁻¹ W_k) / τ_k²: convex on the
/// simplex. It is minimised by the multiplicative algorithm on the p-norm of the ratios (p up to
/// 256), with the Lagrangian lower bound that certifies how far any plan is from the best possible;
/// then rounded to whole repetitions (greedy additions, then removals).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "calibration/calibration_plan.h"
#include "budget/alignment_method.h"
#include "budget/budget.h"
#include "caltime/caltime.h"
#include "models/orientation.h"
#include "models/instrument_spec.h"

namespace isu {

/// The `table` block: which orientations the table can set, how fast it turns, what a move costs.
struct TableLimits {
  /// 1: a rotary axis only (the instrument as mounted, body 3 up, at any heading); 2 or 4: a
  /// two-axis or four-axis table (models/test_table.h), which sets any orientation.
  int axes = 4;
  double max_rate_rad_s = 12.0 * 3.14159265358979323846 / 180.0;  ///< turning positions turn at this rate
  double move_s = 30.0;    ///< to move to a position
  double settle_s = 30.0;  ///< to settle there before the data time starts
  double max_dwell_s = 1200.0;  ///< the longest practical data time of one position

  bool IsValid(std::string* why) const;  ///< names the field: table.max_rate, ...
};
/// Parses the plan's `table` block strictly; `label` names it in an InputError.
TableLimits parse_table_limits(const nlohmann::json& j, const std::string& label);

/// Which candidate positions the design chooses among.
struct CandidateOptions {
  ///@{
  /// Axes up, diagonals up, whole-turn rotations about each axis up.
  bool axes = true, diagonals = true, rotations = true;
  ///@}
  int random = 0;  ///< random up directions at random headings
  std::uint64_t seed = 1;  ///< The seed of the random directions.
  std::vector<PlanPosition> given;  ///< a given list (their orientation and rotation; dwell from the grid)
  std::vector<double> dwell_s = {60.0, 90.0, 120.0, 180.0, 300.0, 600.0, 1200.0};  ///< static dwell times
  std::vector<int> turns = {1, 2, 3, 5, 7, 10, 15, 20};                             ///< turning positions' whole turns
};
/// "axes,diagonals,rotations" (any of them, or none) as the candidate kinds of `c`, the others off;
/// InputError naming `field` for another word.
void set_candidate_kinds(const std::string& text, const std::string& field, CandidateOptions& c);

/// One target: tr(Wᵀ Σ W) ≤ sigma², Σ the coefficients' covariance in display units. A coefficient's
/// one-sigma has W = its unit column; a budget quantity's, the gradients of its dT·Tᵀ elements.
struct DesignTarget {
  std::string name;   ///< "gyro2.bias", "case2.gyrocompass.azimuth"
  std::string text;   ///< as given
  std::string field;  ///< where it was given: "--target", "--budget-target"
  Eigen::MatrixXd W;  ///< kCoefficientCount x m
  double sigma = 0.0; ///< display units (coefficients) or rad (budget)
  std::string unit;   ///< of sigma, as printed
  double unit_si = 1.0;  ///< sigma / unit_si is the printed number
  /// A budget target's alignment ("case2.gyrocompass.azimuth"): the calibration part is what a plan
  /// designs; the alignment's own noise and quantization over its data time are the rest of it.
  std::optional<Orientation> orientation;
  Method method = Method::kLevel;  ///< A budget target's alignment method.
  ErrorMeasure measure = ErrorMeasure::kAzimuth;  ///< A budget target's error measure.
};

/// The target on one coefficient's one-sigma (display units): W its unit column.
DesignTarget coefficient_target(int flat_index, double sigma_display);
/// "gyro.bias=0.01deg/h" (each gyro) or "gyro2.bias=..." (one): one target per coefficient.
std::vector<DesignTarget> parse_coefficient_targets(const std::string& text, const std::string& field);
/// The targets a table-less calibration names (isu calibrate --log --out FILE, its weakly_determined
/// and held_at_prior entries' design_target, tableless_spec.h name_design_targets): each the Chart
/// 6-1 coefficient the parameter weighs on most, at the one-sigma the log gave the rest of its group.
/// InputError naming `field` for a file that is not such a calibration, or that names none.
std::vector<DesignTarget> weak_parameter_targets(const std::string& path, const std::string& field);
/// "case2.gyrocompass.azimuth=20arcsec": the one-sigma of that measure of the budget of the
/// calibrated instrument (its calibration part) for the spec's mounting at `earth`.
DesignTarget parse_budget_design_target(const std::string& text, const InstrumentSpec& spec, const Earth& earth,
                                        const std::string& field);

inline constexpr std::size_t kMaxDesignTargets = 1000;  ///< The most targets one design takes.

/// A budget target's alignment over its own data time: the noise and quantization one-sigma it adds
/// to the designed calibration part (isu budget --dt for the same spec, earth and laboratory), and
/// their root sum of squares with it.
struct AlignmentParts {
  ///@{
  /// The alignment's noise, quantization and combined one-sigma (rad).
  double noise_rad = 0.0, quantization_rad = 0.0, combined_rad = 0.0;
  ///@}
};
/// nullopt for a coefficient target (no alignment), or an alignment without a noise part (mirror).
/// `designed_rad`: the plan's one-sigma of the target's measure. InputError naming --alignment-time
/// for a data time outside the budget's range.
std::optional<AlignmentParts> alignment_parts(const DesignTarget& target, double designed_rad, const InstrumentSpec& spec,
                                              const Earth& earth, const CaltimeSpectra& laboratory, double data_time_s);

/// The fewest positions a designed plan can have: each position gives one reading of each gyro, and
/// each gyro has kGyroTermCount (14) terms to determine (a plan of fewer leaves every gyro's block
/// singular, whatever its time).
inline constexpr int kMinDesignPositions = kGyroTermCount;

/// What design_plan designs for: the instrument, the site, the table, the candidates, the noise and the targets.
struct DesignOptions {
  InstrumentSpec spec = default_instrument_spec();  ///< The instrument to calibrate (its pulse weights and quantization; its one-sigmas with prior_targets).
  Earth earth = Earth::source_default();  ///< The site: latitude, earth rate and gravity.
  double clock_hz = 1e6;  ///< The pulse counters' clock (Hz), which sets the turning positions' timing quantization.
  TableLimits table;  ///< What the table can do.
  CandidateOptions candidates;  ///< The candidate positions and dwell times.
  std::optional<CaltimeSpectra> noise;  ///< the readings' noise model (none: quantization only)
  bool quantization = true;  ///< Whether the readings' quantization counts.
  std::vector<DesignTarget> targets;  ///< The targets to meet (coefficients or budget quantities).
  /// Each coefficient not named by a target also gets the spec's one-sigma as a target (for the
  /// source's spec, the Chart 6-10 calibration one-sigmas: a plan that reaches all of them).
  bool prior_targets = false;
  std::optional<double> total_time_s;  ///< spend this best (A-optimal on the targets, or on the spec's one-sigmas)
  /// Limits a laboratory can run: a target that needs more table time, or more positions, is
  /// refused ("unreachable within ..."), with its floor and the time it would need.
  double max_total_time_s = 8.0 * 3600.0;  ///< one working day of table time (--max-time)
  int max_positions = 48;                  ///< --max-positions: kMinDesignPositions to 100000
  int max_iterations = 400;  ///< of the relaxation, over its five stages
  /// The least conditioning of a designed plan's information, per instrument, in its correlation
  /// form (smallest over largest eigenvalue; the standard 24-position plan has 5e-3, the solve
  /// refuses below 1e-14). A plan just observable enough meets its targets only on paper: its
  /// weakest combination of terms is then so poorly known that the readout model's products of
  /// terms move it from dataset to dataset and the solve crawls along the valley.
  double min_conditioning = 1e-4;

  /// The earth, table, candidates, targets and limits in range; `why` names the field (DesignOptions.max_positions, ...).
  bool IsValid(std::string* why) const;
};

/// One position of a designed plan and how many times it is repeated.
struct DesignedPosition {
  PlanPosition position;  ///< The position (orientation, rotation, data time).
  int repeats = 1;  ///< Its repetitions.
};

/// What a designed plan gives one target.
struct TargetOutcome {
  ///@{
  /// The target's name and the unit it is printed in.
  std::string name, unit;
  ///@}
  ///@{
  /// printed units
  double target = 0.0, predicted = 0.0;
  ///@}
};

/// A designed plan and what it is predicted to give.
struct DesignResult {
  CalibrationPlan plan;  ///< The plan, whole repetitions (isu.plan/1).
  double total_time_s = 0.0;           ///< the rounded plan: data, moves and settling
  double relaxed_time_s = 0.0;         ///< the relaxation's best design found (not a bound: above the optimum)
  /// No plan from these candidates meets the targets in less (a Lagrangian bound of the relaxation,
  /// which any whole plan is a point of): never above total_time_s.
  double lower_bound_s = 0.0;
  Eigen::VectorXd predicted_sigma;     ///< display units, every coefficient
  std::vector<TargetOutcome> targets;  ///< Each target's predicted one-sigma.
  ///@{
  /// Candidate positions, design points (position x dwell) and relaxation iterations.
  int candidates = 0, design_points = 0, iterations = 0;
  ///@}
  double conditioning = 0.0;  ///< the plan's worst (DesignOptions::min_conditioning)
};

/// Throws InputError (invalid options, a target below what `max_total_time_s` can reach: names the
/// target and its floor) or GeometryError (a coefficient the candidates cannot observe, named).
DesignResult design_plan(const DesignOptions& options);

/// The table time of a plan: each position's data time plus one move and settle.
double plan_table_time_s(const CalibrationPlan& plan, const TableLimits& table);

/// The candidate positions for the options (exposed for tests and the report).
std::vector<PlanPosition> candidate_positions(const DesignOptions& options);

}  // namespace isu
