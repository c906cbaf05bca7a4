// isu report: the charts and the report page (docs/report.md). The report itself is the engine's
// (reports/report_run.h); the command maps its options and prints where it went.
#include <cmath>
#include <iostream>
#include <string>

#include "cli/args.h"
#include "cli/budget_request_args.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/log_options.h"
#include "models/input_error.h"
#include "reports/report_run.h"

namespace isu {
namespace {

// The command as run, for the page: "isu report --set 'gyro.bias=0.01 deg/h'".
std::string command_line(int argc, char** argv) {
  std::string line = "isu";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_=./:,+%@") == std::string::npos;
    line += " " + (plain ? a : shell_quoted(a));
  }
  return line;
}

}  // namespace

int report_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("report"));
  ReportOptions o;
  o.option_prefix = "--";
  o.request = budget_request_from_args(args);
  o.dir = args.value_or("dir", "report");
  for (const auto& t : args.values("target")) o.targets.push_back(parse_budget_target(t, "--target"));
  if (args.has("appendix")) o.appendix = parse_report_appendix(args.value("appendix"), "--appendix");
  if (args.has("paper")) {
    o.paper = parse_report_paper(args.value("paper"), "--paper");
    if (!args.flag("pdf")) throw InputError("--paper", "given without --pdf; allowed: with --pdf (the paper of the PDF)");
  }
  if (args.has("trials")) {
    const double t = parse_number(args.value("trials"), "--trials");
    if (t != std::floor(t) || t < 1 || t > 100000)
      throw InputError("--trials", "\"" + excerpt(args.value("trials")) + "\" is not allowed; allowed: a whole number from 1 to 100000");
    o.trials = int(t);
  }
  if (args.flag("no-simulation")) o.trials = 0;
  // Trials are the appendix's: asking for them asks for it, unless --appendix none says otherwise.
  if (args.has("trials") && !o.appendix) o.appendix = ReportAppendix::kVerification;
  if (args.has("trials") && o.appendix == ReportAppendix::kNone)
    throw InputError("--trials", "given with --appendix none; allowed: --trials with --appendix verification (the simulation is the "
                                 "verification appendix's)");
  o.gnuplot = args.value_or("gnuplot", "gnuplot");
  o.pdf = args.flag("pdf");
  o.chromium = args.value_or("chromium", "chromium");
  o.inputs.spec_file = args.value_or("spec", "");
  o.inputs.spectra_file = args.value_or("spectra", "");
  o.inputs.sets = args.values("set");
  o.inputs.log_file = args.value_or("log", "");
  o.inputs.calibration_file = args.value_or("calibration", "");
  o.inputs.laboratory = args.value_or("laboratory", "");
  o.inputs.command_line = command_line(argc, argv);
  const bool quiet = args.flag("quiet");
  if (!quiet) o.progress = [](const std::string& line) { std::cerr << "isu report: " << line << std::endl; };
  if (has_log(args)) {
    if (args.has("calibration")) o.calibration = raw_to_physical_from_calibration(args.value("calibration"), "--calibration");
    std::tie(o.log_start_s, o.log_end_s) = log_span_from_args(args);
    o.log = log_from_args(args);
  }
  const ReportOutcome r = write_report(o);
  if (!quiet) {
    std::cout << "isu report: " << r.charts << " charts, ";
    if (r.appendix == ReportAppendix::kVerification)
      std::cout << r.verified_records << " verified records in the appendix\n";
    else
      std::cout << "no appendix (--appendix verification adds the source's verification)\n";
    if (!r.charts_rendered)
      std::cout << "gnuplot not found: wrote the chart data (data/) and gnuplot scripts (charts/) without rendering them; "
                   "install gnuplot-nox, or run gnuplot charts/*.gp in " << r.dir << "\n";
    std::cout << "the page: " << r.index_html << "\n";
    if (o.pdf) std::cout << "the PDF: " << r.pdf << "\n";
  }
  return 0;
}

}  // namespace isu
