// isu allan --log FILE | --log-gyro FILE --log-accel FILE: the overlapping Allan deviation of each
// channel of a static log and its IEEE Std 952 terms, as isu.allan/1, an instrument spec and a
// spectra file (imu_log/allan_analysis.h).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "budget/budget_json.h"
#include "cli/command_options.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/output_format.h"
#include "cli/log_options.h"
#include "models/output_file.h"
#include "cli/text_table.h"
#include "imu_log/allan_analysis.h"
#include "imu_log/allan_term_text.h"
#include "reports/chart.h"
#include "reports/external_programs.h"
#include "reports/report_charts.h"
#include "models/datasheet_noise.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

}  // namespace

int allan_command(int argc, char** argv) {
  const CommandSpec& spec = command_spec("allan");
  const Args args(argc, argv, spec);
  check_command_outputs(args, spec);
  const OutputFormat format = output_format(args);
  if (!has_log(args)) throw InputError("--log", "missing; allowed: --log FILE, or --log-gyro FILE with --log-accel FILE");
  const ImuLog log = log_from_args(args);
  std::optional<RawToPhysical> cal;
  if (args.has("calibration")) cal = raw_to_physical_from_calibration(args.value("calibration"), "--calibration");
  const auto [start, end] = log_span_from_args(args);
  const auto channels = args.has("channels") ? split_commas(args.value("channels")) : std::vector<std::string>{};
  AllanOptions options;
  options.refuse_motion = !args.flag("allow-motion");
  if (args.has("deviation")) options.deviations = parse_deviations(args.value("deviation"), "--deviation");
  if (args.has("taus")) options.taus = parse_tau_set(args.value("taus"), "--taus");
  if (args.has("confidence")) {
    // 0.95 or 95%.
    std::string c = args.value("confidence");
    const bool percent = !c.empty() && c.back() == '%';
    if (percent) c.pop_back();
    options.confidence = parse_number(c, "--confidence") / (percent ? 100.0 : 1.0);
    if (std::string why; !options.IsValid(&why)) throw InputError("--confidence", "\"" + excerpt(args.value("confidence")) + "\"; allowed: a probability above 0 and below 1, e.g. 0.683 or 95%");
  }
  const AllanAnalysis a = analyse_allan(log, channels, cal, start, end, options);
  nlohmann::json j = allan_to_json(a);
  require_finite(j);
  std::vector<OutputItem> outputs;
  if (args.has("out")) outputs.push_back({args.value("out"), output_text(j, format, 1), "--out"});
  if (args.has("spec-out")) outputs.push_back({args.value("spec-out"), spec_to_json(allan_noise_spec(a)).dump(2) + "\n", "--spec-out"});
  if (args.has("spectra-out")) outputs.push_back({args.value("spectra-out"), allan_spectra_json(a).dump(2) + "\n", "--spectra-out"});
  if (args.has("yaml-out")) outputs.push_back({args.value("yaml-out"), allan_kalibr_yaml(a), "--yaml-out"});
  if (args.has("plot")) outputs.push_back({args.value("plot"), render_gnuplot_svg(gnuplot_svg_script(allan_charts(a)), "--plot"), "--plot"});
  const bool table = !args.flag("quiet") && !(args.has("out") && args.value("out") == "-");
  if (table) {
    std::cout << "isu allan: " << a.source << ", " << format_cell("%.1f s", a.duration_s) << " at " << format_cell("%.4g s", a.tau0_s) << "\n";
    for (std::size_t k = 0; k < options.deviations.size(); ++k) {
      // Each deviation: the value, and its interval's half-widths at the confidence asked for, with
      // the noise type identified at that tau (alpha: S_y ~ f^alpha).
      std::cout << "\n" << deviation_name(options.deviations[k]) << " (" << tau_set_name(options.taus) << " tau; "
                << format_number(100.0 * options.confidence, 4) << " % interval, Greenhall's edf for the noise type alpha identified at each tau):\n";
      std::vector<std::vector<std::string>> rows = {{"tau"}};
      for (const auto& c : a.channels) rows[0].push_back(c.name + " (" + c.unit + ")"), rows[0].push_back("interval"), rows[0].push_back("alpha");
      const auto& first = a.channels.front().deviations[k].second;
      for (std::size_t i = 0; i < first.size(); ++i) {
        std::vector<std::string> row = {format_cell("%.4g s", first[i].tau_s)};
        for (const auto& c : a.channels) {
          const AllanPoint& p = c.deviations[k].second[i];
          row.push_back(format_cell("%.4g", p.deviation));
          row.push_back(std::string("-").append(format_cell("%.2g", p.deviation - p.low)).append(" +").append(format_cell("%.2g", p.high - p.deviation)));
          row.push_back(std::to_string(p.alpha));
        }
        rows.push_back(row);
      }
      print_columns(std::cout, rows, 0);
    }
    std::cout << "\nfitted IEEE Std 952 terms (one-sigma; - not in the fit):\n";
    std::vector<std::vector<std::string>> terms = {{"channel", "quantization", "random walk", "bias instability", "rate random walk", "rate ramp"}};
    for (const auto& c : a.channels) {
      std::vector<std::string> row = {c.name};
      for (const auto& t : c.fit.terms) row.push_back(allan_term_text(c, t, a.tau0_s));
      terms.push_back(row);
    }
    print_columns(std::cout, terms, 1);
    for (const auto& c : a.channels)
      for (const auto& t : c.fit.terms)
        if (t.fitted && !t.resolved) std::cout << "  " << c.name << " " << t.name << ": " << t.note << "\n";
    if (!a.physical) std::cout << "(in counts: give --calibration CAL.json, from isu calibrate --log, for units, a spec and a spectra file)\n";
    std::cout << "(a rate ramp has no isu noise term: it is left out of the spec and the spectra file)\n";
  }
  write_outputs(outputs);
  if (table)
    for (const auto& o : outputs) std::cout << "wrote " << o.path << "\n";
  return 0;
}

}  // namespace isu
