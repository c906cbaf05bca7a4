#pragma once
// The report page: one self-contained HTML file (inline style, no scripts, no network) with
// the inputs, the budget tables per case and method, the verification table, and the charts
// beside it in charts/ (SVG shown, PNG, data and gnuplot script linked).
#include <string>
#include <vector>

#include "budget/budget.h"
#include "verify/published.h"
#include "reports/chart.h"

namespace isu {

struct ReportContent {
  BudgetRequest request;
  std::vector<BudgetResult> budget;
  std::vector<VerifyOutcome> verification;
  std::vector<std::pair<std::string, std::vector<Chart>>> chart_groups;  // heading, charts
  bool charts_rendered = false;  // false: gnuplot was not available
  std::string note;              // shown under the title (e.g. how to render the charts)
  int simulation_trials = 0;
};

std::string html_escape(const std::string& s);
std::string report_page(const ReportContent& content);

}  // namespace isu
