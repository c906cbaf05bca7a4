#pragma once
// A whole report (docs/report.md): the budget, the charts (data, gnuplot scripts and, when gnuplot
// is found, the rendered SVG/PNG), the source's verification, the page (index.html) and, on
// request, its PDF, written as one folder. The folder is staged beside its target and renamed in
// when complete (models/output_file.h, StagedFolder): a run that fails leaves the old report as it
// was. `isu report` and isu.report in Python both call write_report().
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "budget/budget.h"
#include "imu_log/allan_analysis.h"
#include "imu_log/imu_log.h"
#include "reports/report_inputs.h"

namespace isu {

// What follows the answers: the source's verification (every cases/published record, and the
// Section 5 simulation charts) or nothing.
enum class ReportAppendix { kNone, kVerification };
const char* report_appendix_name(ReportAppendix appendix);  // "none", "verification"
// The PDF's paper: ISO A4 (210 x 297 mm) or US Letter (8.5 x 11 in).
enum class ReportPaper { kA4, kLetter };
const char* report_paper_name(ReportPaper paper);  // "a4", "letter"
// The names back, for the command line and Python: InputError naming `field` for another.
ReportAppendix parse_report_appendix(const std::string& text, const std::string& field);
ReportPaper parse_report_paper(const std::string& text, const std::string& field);

struct ReportOptions {
  BudgetRequest request;
  std::vector<BudgetTarget> targets;  // the answers' time to each target (isu budget --target), per case
  ReportInputs inputs;          // what the report was made from, as the page lists it
  std::string dir = "report";   // the report's folder (created with its parents; an earlier report is replaced)
  // Empty: the verification for a report of the source's own inputs (ReportInputs::source_inputs),
  // none for a what-if, whose answers do not depend on the source's numbers.
  std::optional<ReportAppendix> appendix;
  int trials = 100;             // Monte Carlo trials of the appendix's Section 5 simulations; 0: none
  ReportPaper paper = ReportPaper::kA4;  // the PDF's paper
  std::string gnuplot = "gnuplot";    // a program name or path; "none": the chart data and scripts only
  bool pdf = false;                   // also report.pdf (needs gnuplot and chromium)
  std::string chromium = "chromium";  // headless Chromium for the PDF
  // A still raw log for the Allan charts (none: no Allan charts), in physical units through
  // `calibration` when given, between the times given (s from the log's start).
  std::optional<ImuLog> log;
  std::optional<RawToPhysical> calibration;
  std::optional<double> log_start_s, log_end_s;
  // One line per stage (the budget, each group of charts, the rendering, the page, the PDF), as
  // the stage starts; empty: silent.
  std::function<void(const std::string&)> progress;
  // How an error names these options: "--" for the command line ("--pdf"), "" for Python ("pdf").
  std::string option_prefix;

  // dir non-empty, trials from 0 to 100000, a valid request (BudgetRequest::IsValid); `why`
  // names the field.
  bool IsValid(std::string* why) const;
  // `appendix`, or what it means when empty.
  ReportAppendix resolved_appendix() const;
};

struct ReportOutcome {
  std::string dir, index_html, pdf;  // pdf empty unless asked for
  int charts = 0;                    // chart scripts written
  int verified_records = 0;          // 0 without the verification appendix
  ReportAppendix appendix = ReportAppendix::kNone;
  bool charts_rendered = false;      // false: gnuplot was not found (or "none"): data and scripts only
};

// Throws InputError for bad options (a folder that cannot be a report, --pdf without gnuplot or
// Chromium, a gnuplot that fails on the scripts), before the folder replaces anything.
ReportOutcome write_report(const ReportOptions& options);

}  // namespace isu
