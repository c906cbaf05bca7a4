#pragma once
// The report's charts, built from the engines (docs/report.md):
//   - Figures 2-1..2-6: calibration-coefficient error against data time (caltime engine);
//   - alignment error against alignment time per orientation and method: the budget's parts at
//     each T (quantization worst case, noise and calibration one-sigma) and their combined
//     one-sigma (root sum of squares, as isu budget's), with the source's Section 3.3 quantization
//     formulas overlaid;
//   - the one-sigma variance breakdown by contributing coefficient, as bars;
//   - Figures 5-3..5-13 from the simulation presets, with the Table 5-1 entries overlaid, and
//     ours against every printed Table 5 entry.
#include <string>
#include <vector>

#include "budget/budget.h"
#include "caltime/caltime.h"
#include "verify/published.h"
#include "reports/chart.h"

namespace isu {

// `noise_label` names where the noise comes from (ReportInputs::noise_label), for the captions.
std::vector<Chart> calibration_time_charts(const CaltimeConditions& conditions, const CaltimeSpectra& spectra,
                                           const std::string& noise_label);

// Data time grid (min) of Figures 2-1..2-6.
std::vector<double> calibration_data_times_min();
// Alignment time grid (s) shared by the alignment charts.
std::vector<double> alignment_times_s();

// `published` holds the source's printed points to overlay; pass none when the report's inputs
// are not the source's (ReportInputs::source_inputs), since they belong to its instrument.
std::vector<Chart> alignment_time_charts(const BudgetRequest& request, const std::vector<BudgetResult>& budget,
                                         const std::vector<PublishedRecord>& published, const std::string& noise_label);

std::vector<Chart> contributor_charts(const std::vector<BudgetResult>& budget, std::size_t top);

// What the calibration costs in navigation (reports/navigation_charts.cc): the horizontal position
// one-sigma against time after gyrocompassing in the request's first orientation, from the aligned,
// uncorrelated and perfect starts, the Schuler period marked; and the final variance's contributors.
// The navigation answer of the report: the horizontal position one-sigma at the end of the
// navigation charts' run (reports/navigation_charts.cc) for each start, and the largest
// contributors of the aligned start.
struct NavigationSummary {
  std::string orientation;
  double duration_s = 0.0;
  double aligned_m = 0.0, independent_m = 0.0, perfect_m = 0.0;
  std::vector<std::pair<std::string, double>> contributors;  // name, share of the variance
};
std::vector<Chart> navigation_charts(const BudgetRequest& request, NavigationSummary* summary = nullptr);

// The Allan deviation of a log's channels with their fitted curves (isu report --log).
struct AllanAnalysis;
std::vector<Chart> allan_charts(const AllanAnalysis& analysis);

// Predicted gyro-bias one-sigma against table time: plans designed to a range of targets
// (isu design-plan) against the plans of `plans_dir` (cases/plans).
std::vector<Chart> plan_design_charts(const InstrumentSpec& spec, const Earth& earth, const std::string& plans_dir);

// The trade's total cost against the binding target's floor ratio, with its front (isu allocate
// --catalogue --plot; reports/trade_chart.cc).
struct TradeOptions;
struct TradeResult;
Chart trade_chart(const TradeOptions& options, const TradeResult& result);

// Runs the Section 5 presets with `trials` trials each (0: skip).
std::vector<Chart> simulation_charts(int trials, const std::string& presets_dir, const std::vector<VerifyOutcome>& outcomes);

}  // namespace isu
