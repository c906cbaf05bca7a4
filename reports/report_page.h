#pragma once
// The report page: one self-contained HTML file (inline style, no scripts, no network). A title
// page (the instrument, the date, isu's version, the command); the answers (the budget with every
// part, the time to each target, the contributors, the navigation error, the calibration and Allan
// results when given); every input it was made from; the charts, embedded as SVG data URIs, so that
// the page alone, copied anywhere, shows them (the SVG, PNG, data and gnuplot script beside it in
// charts/ and data/ are linked); and, in the verification appendix, the Section 5 charts and the
// verification table. Printed (the PDF), it is paged on A4 or Letter with page numbers.
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <optional>

#include "budget/budget.h"
#include "budget/target_answer_text.h"
#include "imu_log/allan_analysis.h"
#include "verify/published.h"
#include "reports/chart.h"
#include "reports/report_charts.h"
#include "reports/report_inputs.h"
#include "reports/report_run.h"

namespace isu {


using ChartGroups = std::vector<std::pair<std::string, std::vector<Chart>>>;  // heading, charts

struct ReportContent {
  BudgetRequest request;
  std::vector<BudgetResult> budget;
  std::vector<BudgetTargetAnswers> targets;
  std::vector<VerifyOutcome> verification;  // the appendix's (empty without it)
  ChartGroups chart_groups;           // the answers' charts
  ChartGroups appendix_chart_groups;  // the verification appendix's (Section 5)
  ReportAppendix appendix = ReportAppendix::kNone;
  ReportPaper paper = ReportPaper::kA4;
  std::string date;  // of the run, UTC, YYYY-MM-DD
  std::optional<NavigationSummary> navigation;
  std::optional<AllanAnalysis> allan;         // with a log
  std::optional<RawToPhysical> calibration;  // the log's calibration, when given
  bool charts_rendered = false;  // false: gnuplot was not available
  std::map<std::string, std::string> chart_svgs;  // chart name -> its SVG text, embedded in the page
  ReportInputs inputs;
  std::string note;              // shown under the title (e.g. how to render the charts)
  int simulation_trials = 0;
};

std::string html_escape(const std::string& s);
std::string base64(const std::string& bytes);
std::string report_page(const ReportContent& content);

// The page's parts (reports/report_answers.cc, reports/report_appendix.cc).
void answers_section(std::ostringstream& os, const ReportContent& content);
void verification_section(std::ostringstream& os, const ReportContent& content);
// A number for the page, escaped: `digits` significant digits.
std::string page_number(double v, int digits = 4);

}  // namespace isu
