#pragma once
// A whole report (docs/report.md): the budget, the charts (data, gnuplot scripts and, when gnuplot
// is found, the rendered SVG/PNG), the source's verification, the page (index.html) and, on
// request, its PDF, written as one folder. The folder is staged beside its target and renamed in
// when complete (models/output_file.h, StagedFolder): a run that fails leaves the old report as it
// was. `isu report` and isu.report in Python both call write_report().
#include <optional>
#include <string>
#include <vector>

#include "budget/budget.h"
#include "imu_log/allan_analysis.h"
#include "imu_log/imu_log.h"
#include "reports/report_inputs.h"

namespace isu {

struct ReportOptions {
  BudgetRequest request;
  ReportInputs inputs;          // what the report was made from, as the page lists it
  std::string dir = "report";   // the report's folder (created with its parents; an earlier report is replaced)
  int trials = 100;             // Monte Carlo trials of Section 5's simulations; 0: none
  std::string gnuplot = "gnuplot";    // a program name or path; "none": the chart data and scripts only
  bool pdf = false;                   // also report.pdf (needs gnuplot and chromium)
  std::string chromium = "chromium";  // headless Chromium for the PDF
  // A still raw log for the Allan charts (none: no Allan charts), in physical units through
  // `calibration` when given, between the times given (s from the log's start).
  std::optional<ImuLog> log;
  std::optional<RawToPhysical> calibration;
  std::optional<double> log_start_s, log_end_s;
  // How an error names these options: "--" for the command line ("--pdf"), "" for Python ("pdf").
  std::string option_prefix;

  // dir non-empty, trials from 0 to 100000, a valid request (BudgetRequest::IsValid); `why`
  // names the field.
  bool IsValid(std::string* why) const;
};

struct ReportOutcome {
  std::string dir, index_html, pdf;  // pdf empty unless asked for
  int charts = 0;                    // chart scripts written
  int verified_records = 0;
  bool charts_rendered = false;      // false: gnuplot was not found (or "none"): data and scripts only
};

// Throws InputError for bad options (a folder that cannot be a report, --pdf without gnuplot or
// Chromium, a gnuplot that fails on the scripts), before the folder replaces anything.
ReportOutcome write_report(const ReportOptions& options);

}  // namespace isu
