#pragma once
/// \file
/// The source's own trade, its allocation half (issue 36, docs/allocation.md): from accuracy
/// requirements on the alignment to the largest allowable one-sigma of every term that together meet
/// them, maximising sum_i w_i log sigma_i (each halving of a one-sigma costs w_i).
///
/// The terms: every Chart 6-1 coefficient's calibration one-sigma, the autocollimator's azimuth and
/// zenith one-sigmas, and with a data time each instrument kind's readout quantization (pulses) and
/// its noise (a scale on the spec's own noise terms, their shape kept). Each target is a one-sigma
/// measure of one case and method, whose square is linear in the terms' variances through the budget's
/// exact sensitivities: the problem is convex in the variances. It is solved by NLopt (SLSQP on the
/// logarithms of the variances), and the result carries its KKT residuals.
///
/// With a data time the laboratory's pier tilt and vibration are terms too (scales on their spectra).
///
/// Limits: the spec's correlations are taken as zero (a correlation is not linear in the variances);
/// an instrument noise the spec has no terms for (the spectra's) is kept and takes its part first.
///
/// Errors: InputError (AllocateOptions::IsValid names the field; a target that the fixed parts alone
/// exceed names the target and that floor), GeometryError (a method singular at a case).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "budget/budget.h"

namespace isu {

/// One requirement: a one-sigma measure of one case and method at most `target_rad`.
struct AllocationTarget {
  std::string text;                  ///< as given: "case1.gyrocompass.azimuth=1mrad"
  Orientation orientation;           ///< the case
  Method method = Method::kGyrocompass;  ///< the alignment
  ErrorMeasure measure = ErrorMeasure::kAzimuth;  ///< azimuth, level, up, east, north or total
  double target_rad = 0.0;           ///< above 0 (for a navigation target: metres)
  /// A worst-case target ("case1.gyrocompass.azimuth.worst=3mrad"): the calibration part's worst case
  /// (each bound three one-sigmas, as the allowable spec leaves them) rather than the one-sigma.
  bool worst_case = false;
  /// A navigation target ("nav.horizontal@1h=1nmi"): the free-inertial position one-sigma after
  /// `navigation_time_s` at rest after this case's alignment (isu navigate's model), `target_rad` in m.
  bool navigation = false;
  double navigation_time_s = 0.0;  ///< after the alignment (s)
  int navigation_axes = 3;         ///< 1 north, 2 east, 3 horizontal (both)
};

/// "CASE.METHOD.MEASURE=VALUE" (CASE: case1..case4 or all; METHOD: level, gyrocompass, mirror or all) as
/// one target per case and method, "CASE.METHOD.MEASURE.worst=VALUE" on the worst case; or a navigation target "nav[.CASE.METHOD].AXIS@TIME=LENGTH" (AXIS:
/// horizontal, north or east; case1 and gyrocompass when not given), e.g. nav.horizontal@1h=1nmi.
/// InputError naming `field`.
std::vector<AllocationTarget> parse_allocation_targets(const std::string& text, double latitude_rad, const std::string& field);

/// Every name a weight, a held term or a least one-sigma may use: the coefficient groups and terms,
/// autocollimator (and its azimuth and zenith), quantization and noise (and per kind).
std::vector<std::string> allocation_term_names();

/// Weights and least one-sigmas from a file (isu.weights/1: {"weights": {"gyro.bias": 3},
/// "at_least": {"gyro.bias": "0.001 deg/h"}}). InputError naming the file and field.
struct AllocationWeights {
  std::map<std::string, double> weights;   ///< AllocateOptions::weights
  std::map<std::string, double> at_least;  ///< AllocateOptions::at_least (SI)
};
/// Reads isu.weights/1; `field` names the option in an error.
AllocationWeights load_allocation_weights(const std::string& path, const std::string& field = "--weights");

/// "TERM=VALUE" of --at-least (a group as gyro.bias, or a term as gyro2.bias, or autocollimator): the
/// name and the value in SI, read in the term's dimension. InputError naming `field`.
std::pair<std::string, double> parse_at_least(const std::string& text, const std::string& field);

/// What to allocate for.
struct AllocateOptions {
  /// The baseline: the spec (its mounting, pulse weights, noise shape; its one-sigmas the upper bounds
  /// with `at_most_baseline`), the earth, the aids, the data time (with it, quantization and noise
  /// are allocated too) and the laboratory.
  BudgetRequest budget;
  /// The requirements (at least one).
  std::vector<AllocationTarget> targets;
  /// The weight of each term by group ("gyro.bias", "accelerometer.misalignment", "autocollimator",
  /// "quantization", "noise", "laboratory") or by term ("gyro2.bias", "laboratory.tilt"); the term's own
  /// name wins; 1 by default.
  std::map<std::string, double> weights;
  /// No term above its baseline one-sigma (what exists is the most one can ask for).
  bool at_most_baseline = false;
  /// Terms kept at their baseline, by group or by name as `weights` names them (isu allocate's trade
  /// holds what the hardware fixes: "quantization", "noise", "autocollimator"); each takes its part of
  /// every target first, as the laboratory does.
  std::vector<std::string> held;
  /// The least one-sigma technology can reach, by group or term as `weights` names them (SI: rad/s for
  /// a gyro bias, rad for an angle): no term is allocated below it. Coefficients and the autocollimator.
  std::map<std::string, double> at_least;
  /// Targets, weights (finite, above 0) and the budget request valid; `why` names the field.
  bool IsValid(std::string* why) const;
};

/// One allocated term.
struct AllocatedTerm {
  std::string name;       ///< "gyro1.bias", "autocollimator.azimuth", "gyro.quantization", "accelerometer.noise"
  std::string unit;       ///< the display unit of the values
  double unit_si = 1.0;   ///< SI value of one display unit
  double allowed = 0.0;   ///< the allowable one-sigma (display units; for noise: the scale on the spec's terms)
  double baseline = 0.0;  ///< the baseline spec's
  double weight = 1.0;    ///< its weight in the objective
  bool at_bound = false;  ///< held at its upper bound: the baseline (at_most_baseline) or the largest a spec may hold
  bool free = false;      ///< no target depends on it: kept at the baseline
  bool held = false;      ///< AllocateOptions::held names it: kept at the baseline
  bool at_least = false;  ///< held at its least (AllocateOptions::at_least): technology gives no better
};

/// One target at the optimum.
struct AllocatedTarget {
  AllocationTarget target;  ///< the requirement
  double value_rad = 0.0;   ///< the measure with the allowable one-sigmas (m for a navigation target)
  double fixed_rad = 0.0;   ///< the part no allocated term can lower (the laboratory; a navigation's noise)
  double multiplier = 0.0;  ///< its KKT multiplier (> 0: it binds)
  bool binding = false;     ///< met with equality (within 1e-6)
};

/// The allocation and its optimality.
struct AllocationResult {
  std::vector<AllocatedTerm> terms;      ///< in the spec's order, then the autocollimator, quantization, noise
  std::vector<AllocatedTarget> targets;  ///< in the order given
  double objective = 0.0;                ///< sum_i w_i log(allowed_i / baseline_i) over the allocated terms
  double stationarity = 0.0;   ///< the largest relative residual of the gradient condition over the terms off their bounds
  double feasibility = 0.0;    ///< the largest relative excess of a target (0 when every one is met)
  double complementarity = 0.0;  ///< the largest |multiplier x slack| (relative)
  int iterations = 0;          ///< the optimiser's evaluations
  InstrumentSpec spec;         ///< the baseline with the allowable one-sigmas (correlations dropped)
  /// The baseline's spectra with the allowable laboratory: its tilt and vibration scaled (with a data
  /// time; what isu budget --spectra reads back).
  CaltimeSpectra laboratory;
};

/// A target the parts no allocated term lowers already exceed: which target (its index in
/// AllocateOptions::targets) and that floor (rad; m for a navigation target).
class AllocationFloorError : public InputError {
 public:
  /// The error of target `index` with its `floor`, and the message.
  AllocationFloorError(std::size_t index, double floor, const std::string& field, const std::string& message)
      : InputError(field, message), index_(index), floor_(floor) {}
  /// The target's index in AllocateOptions::targets.
  std::size_t target_index() const { return index_; }
  /// The floor (rad; m for a navigation target).
  double floor() const { return floor_; }

 private:
  std::size_t index_;
  double floor_;
};

/// The allocation. Throws InputError for invalid options, AllocationFloorError for an unreachable target.
AllocationResult allocate(const AllocateOptions& options);

/// The result as isu.allocation/1.
nlohmann::json allocation_to_json(const AllocateOptions& options, const AllocationResult& result);

}  // namespace isu
