#pragma once
/// \file
/// The source's published numbers (cases/published/*.json) and their recomputation.
/// Each record: id, chart, quantity (what to compute, docs/published-numbers.md), printed
/// (the value as printed, reconstructed where the OCR garbled it), printed_text, tolerance
/// (absolute), status "reproduces" or "known-discrepancy" (with reason).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>  // the records are read from JSON, the outcomes written to it; their files include json.hpp

namespace isu {

/// What a simulation_rms record selects among its preset's results (docs/published-numbers.md):
/// the preset, and each result field the record names.
struct SimulationSelection {
  std::string preset;  ///< The preset (cases/simulate/PRESET.json) to run.
  ///@{
  /// The result's estimator, orientation and noise, where the record names them.
  std::optional<std::string> estimator, orientation, noise;
  ///@}
  ///@{
  /// The result's K, dt_s, quantization steps, word length and step, where the record names them.
  std::optional<double> K, dt_s, accelerometer_ft_s, gyro_rad, word_bits, step;
  ///@}
};

/// A record's quantity, read and checked once, when the records are loaded (docs/published-numbers.md):
/// its kind, the fields the report's charts pick records by, and the computation with its values bound.
struct PublishedQuantity {
  std::string kind;  ///< "T", "one_sigma", ..., "simulation_rms"
  ///@{
  /// Where the kind names them ("" otherwise): the orientation ("case1"), the method, the measure.
  std::string orientation, method, measure;
  ///@}
  std::optional<SimulationSelection> simulation;  ///< A simulation_rms record's selection.
  /// Recomputes the quantity with the source's conditions (Chart 6-10 spec, latitude 45 deg, Omega 15
  /// deg/h); empty for simulation_rms, which the simulation verifier ranges.
  std::function<double()> evaluate;
};

/// Parses a record's quantity; InputError naming `where`'s field for a malformed one.
PublishedQuantity parse_published_quantity(const nlohmann::json& quantity, const std::string& where);

/// One published number of the source and how isu holds it (docs/published-numbers.md).
struct PublishedRecord {
  std::string file;  ///< The records file it came from.
  std::string id;  ///< Its unique id.
  std::string chart;  ///< The chart or table it is printed in.
  PublishedQuantity quantity;  ///< What to compute (docs/published-numbers.md), parsed.
  double printed = 0.0;  ///< The value as printed (reconstructed where the OCR garbled it), in the quantity's unit.
  std::string printed_text;  ///< The text as the OCR gives it.
  double tolerance = 0.0;  ///< The absolute tolerance of the comparison.
  /// "" (an absolute tolerance) or "ten_trial_rms_99": the printed value is a 10-trial rms and
  /// must lie in the central 99 % range of 10-trial rms values of our simulation.
  std::string tolerance_rule;
  std::string status;  ///< "reproduces" or "known-discrepancy"
  std::string reason;  ///< For a known discrepancy: why the printed number disagrees with the math.
  /// Set when the printed value is isu's own reading of illegible text (a digit or an exponent
  /// reconstructed, a range's end read one way): such a record agrees by construction, and the counts
  /// give it as a reading, not a reproduction. Says what was read and how.
  std::string reading;
  /// isu's own value when the record was last reviewed, and how far it may move (absolute): required
  /// of a known discrepancy, which would otherwise pass at any size of disagreement.
  std::optional<double> ours;
  double ours_tolerance = 0.0;  ///< How far isu's value may move from `ours` (absolute).
};

/// Quantities that need more than the budget engine (the simulation) are evaluated by a
/// caller-supplied evaluator: ours and the range the printed value must fall in.
struct RangeEvaluation {
  ///@{
  /// isu's value and the range the printed value must fall in.
  double ours = 0.0, low = 0.0, high = 0.0;
  ///@}
};
/// Evaluates the records the budget engine cannot (the simulation's); nullopt: not one of them.
using ExtraEvaluator = std::function<std::optional<RangeEvaluation>(const PublishedRecord&)>;

/// One record recomputed and judged.
struct VerifyOutcome {
  PublishedRecord record;  ///< The record.
  double ours = 0.0;  ///< isu's value.
  double difference = 0.0;  ///< ours - printed
  bool within = false;      ///< |difference| <= tolerance, or printed in [low, high]
  bool ranged = false;      ///< judged by a range (tolerance_rule)
  ///@{
  /// The range of a ranged record.
  double low = 0.0, high = 0.0;
  ///@}
  bool ours_moved = false;  ///< isu's value left [record.ours -+ record.ours_tolerance]
  bool ok = false;          ///< reproduces and within, or known-discrepancy and outside; and not moved
};

/// The counts of judged records as verify, the report and Python give them.
struct VerifyCounts {
  ///@{
  /// ok and reproducing (not a reading); ok readings; ok known discrepancies; not ok.
  int reproduce = 0, readings = 0, known = 0, failed = 0;
  ///@}
};
/// Counts `outcomes`: a reading (PublishedRecord::reading) is not counted as a reproduction.
VerifyCounts count_outcomes(const std::vector<VerifyOutcome>& outcomes);

/// Reads every *.json in `dir` (each {"records": [...]}), strictly.
std::vector<PublishedRecord> load_published(const std::string& dir, const std::string& field = "published");

/// Recomputes and judges each record; `extra` for the quantities beyond the budget engine.
std::vector<VerifyOutcome> verify_records(const std::vector<PublishedRecord>& records, const ExtraEvaluator& extra = {});

/// Every record in `dir` (the installed cases/published when empty) recomputed, with the simulation
/// presets beside it (DIR/../simulate) for the Monte Carlo records: what isu verify does.
std::vector<VerifyOutcome> verify_published(const std::string& dir, const std::string& field = "published");

/// The outcomes as isu verify --json writes them: one object per record at full precision (id,
/// chart, status, printed, ours, difference, within, ours_moved, ok, and range or tolerance).
nlohmann::json verify_outcomes_to_json(const std::vector<VerifyOutcome>& outcomes);

}  // namespace isu
