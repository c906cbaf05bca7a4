#pragma once
// The report page: one self-contained HTML file (inline style, no scripts, no network) with
// every input it was made from, the budget tables per case and method, the verification table,
// and the charts embedded as SVG data URIs, so that the page alone, copied anywhere, shows them
// (the SVG, PNG, data and gnuplot script beside it in charts/ and data/ are linked).
#include <map>
#include <string>
#include <vector>

#include "budget/budget.h"
#include "verify/published.h"
#include "reports/chart.h"
#include "reports/report_inputs.h"

namespace isu {

struct ReportContent {
  BudgetRequest request;
  std::vector<BudgetResult> budget;
  std::vector<VerifyOutcome> verification;
  std::vector<std::pair<std::string, std::vector<Chart>>> chart_groups;  // heading, charts
  bool charts_rendered = false;  // false: gnuplot was not available
  std::map<std::string, std::string> chart_svgs;  // chart name -> its SVG text, embedded in the page
  ReportInputs inputs;
  std::string note;              // shown under the title (e.g. how to render the charts)
  int simulation_trials = 0;
};

std::string html_escape(const std::string& s);
std::string base64(const std::string& bytes);
std::string report_page(const ReportContent& content);

}  // namespace isu
