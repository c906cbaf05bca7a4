#pragma once
/// \file
/// The source's own trade, its discrete half (issue 36, docs/allocation.md "The trade"): from a
/// catalogue of candidate gyros, accelerometers and laboratories, each with a cost, and costs per hour
/// of calibration and of alignment, the cheapest combination that meets the accuracy requirements.
///
/// Each combination (and each alignment data time the catalogue offers) is judged in four steps:
///  1. the allocation (allocation.h) of the calibration one-sigmas at that data time, the hardware's
///     noise, quantization, autocollimator and laboratory held as they are and no one-sigma above the instrument's
///     own (what it is known to without a calibration);
///  2. design_plan (calibration/plan_design.h) against the allocated one-sigmas that are below the
///     instrument's own, in the laboratory's noise and on its table: the calibration plan and its time;
///  3. the alignment time: the budget's time to target (budget.h) with the plan's predicted one-sigmas,
///     the longest over the one-sigma targets (at most the data time of step 1);
///  4. the cost: the hardware's, plus the calibration's and the alignment's hours at their rates.
/// A combination whose hardware alone exceeds a target says which target, its floor, and what would
/// have to change (the alignment time that would meet it with a perfect calibration, or that none does).
///
/// Errors: InputError (a catalogue field, named with its file; TradeOptions::IsValid names the field).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "allocate/allocation.h"
#include "caltime/caltime.h"
#include "calibration/plan_design.h"

namespace isu {

/// A candidate instrument triad: a spec file whose gyro (or accelerometer) part it stands for.
struct CatalogueInstrument {
  std::string name;     ///< as the catalogue names it
  std::string source;   ///< the spec file, as given
  double cost = 0.0;    ///< in the catalogue's currency
  InstrumentSpec spec;  ///< the spec read; the trade takes only its kind's part
};

/// A candidate laboratory set-up: its pier's tilt and vibration, its autocollimator and its table.
struct CatalogueLaboratory {
  std::string name;                  ///< as the catalogue names it
  double cost = 0.0;                 ///< in the catalogue's currency
  LaboratoryNoise laboratory;        ///< "source", "none" or a spectra file's tilt and vibration
  std::optional<double> autocollimator_azimuth_rad;  ///< its autocollimator's azimuth one-sigma; none: the gyro spec's
  std::optional<double> autocollimator_zenith_rad;   ///< its zenith one-sigma; none: the gyro spec's
  std::optional<TableLimits> table;  ///< its table; none: design_plan's four-axis default
};

/// A catalogue (isu.catalogue/1, docs/allocation.md).
struct Catalogue {
  std::string name;                                ///< its name
  std::string currency;                            ///< as printed ("EUR"; "" for none)
  std::vector<CatalogueInstrument> gyros;          ///< the candidate gyro triads
  std::vector<CatalogueInstrument> accelerometers; ///< the candidate accelerometer triads
  std::vector<CatalogueLaboratory> laboratories;   ///< the candidate laboratories
  double calibration_cost_per_hour = 0.0;          ///< per hour of table time
  double alignment_cost_per_hour = 0.0;            ///< per hour of alignment data time
  std::vector<double> alignment_times_s = {600.0}; ///< the alignment data times to allocate at (s)
};

/// Reads an isu.catalogue/1 file: its spec and spectra paths relative to the file. InputError naming
/// the file and field for a missing or unknown key, a negative cost, an unreadable spec.
Catalogue load_catalogue(const std::string& path, const std::string& field = "--catalogue");

/// What to trade for.
struct TradeOptions {
  /// The site, the aids and the mounting's source (each candidate brings its own kind's mounting); the
  /// spec, spectra and data time are the candidates'.
  BudgetRequest budget;
  std::vector<AllocationTarget> targets;        ///< the requirements (at least one)
  std::map<std::string, double> weights;        ///< the allocation's weights (AllocateOptions::weights)
  std::map<std::string, double> at_least;       ///< what technology can reach (AllocateOptions::at_least)
  Catalogue catalogue;                          ///< the candidates and the rates
  /// Parallel threads for the combinations (0: the machine's cores).
  int threads = 0;
  /// Targets, catalogue (at least one of each kind, costs finite and 0 or more, times in the budget's
  /// range) and budget valid; `why` names the field (TradeOptions.catalogue.gyros, ...).
  bool IsValid(std::string* why) const;
};

/// One combination at one alignment data time.
struct TradeRow {
  ///@{
  /// Indices into the catalogue's gyros, accelerometers and laboratories.
  std::size_t gyro = 0, accelerometer = 0, laboratory = 0;
  ///@}
  double data_time_s = 0.0;       ///< the alignment data time the one-sigmas were allocated at
  bool feasible = false;          ///< every target met
  std::string failed_target;      ///< infeasible: the target that stops it ("" when the calibration does)
  double floor = 0.0;             ///< infeasible: that target's floor (rad; m for a navigation target)
  std::string reason;             ///< infeasible: why, and what would have to change
  int calibrated_terms = 0;       ///< coefficients whose allocated one-sigma is below the instrument's own
  double calibration_time_s = 0.0;  ///< the designed plan's table time (0: no coefficient needs a calibration)
  int positions = 0;                ///< the designed plan's positions
  double alignment_time_s = 0.0;    ///< the budget's time to target with the plan's one-sigmas
  ///@{
  /// The costs: hardware (gyros, accelerometers, laboratory), calibration and alignment hours, total.
  double hardware_cost = 0.0, calibration_cost = 0.0, alignment_cost = 0.0, total_cost = 0.0;
  ///@}
  std::string binding_target;  ///< the target with the largest multiplier
  double binding_floor_ratio = 0.0;  ///< that target's floor (what the hardware takes) over the target: 0 to 1
  std::optional<CalibrationPlan> plan;  ///< the designed plan
  std::optional<InstrumentSpec> spec;   ///< the combination with the plan's one-sigmas (what isu budget reads)
};

/// The trade.
struct TradeResult {
  std::vector<TradeRow> rows;       ///< every combination and data time, in catalogue order
  std::optional<std::size_t> best;  ///< the cheapest feasible row
  /// The feasible rows on the front of cost against binding_floor_ratio (none cheaper with less floor),
  /// cheapest first.
  std::vector<std::size_t> pareto;
};

/// One combination at one data time (steps 1 to 4 above).
TradeRow trade_combination(const TradeOptions& options, std::size_t gyro, std::size_t accelerometer, std::size_t laboratory,
                           double data_time_s);

/// The gyros' part of `gyros` and the accelerometers' part of `accelerometers`, the laboratory's
/// autocollimator: the combination's spec.
InstrumentSpec combined_spec(const InstrumentSpec& gyros, const InstrumentSpec& accelerometers, const CatalogueLaboratory& laboratory);

/// Every combination, the cheapest and the front. Throws InputError for invalid options.
TradeResult run_trade(const TradeOptions& options);

/// The result as isu.trade/1.
nlohmann::json trade_to_json(const TradeOptions& options, const TradeResult& result);

}  // namespace isu
