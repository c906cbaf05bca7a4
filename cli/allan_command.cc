// isu allan --log FILE | --log-gyro FILE --log-accel FILE: the overlapping Allan deviation of each
// channel of a static log and its IEEE Std 952 terms, as isu.allan/1, an instrument spec and a
// spectra file (imu_log/allan_analysis.h).
#include <cmath>
#include <iostream>

#include "budget/budget_json.h"
#include "cli/command_options.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/log_options.h"
#include "cli/output_file.h"
#include "cli/text_table.h"
#include "imu_log/allan_analysis.h"
#include "models/datasheet_noise.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

// A term in the datasheet's units where the channel has units, else in the channel's own.
std::string term_text(const ChannelAllan& c, const AllanTerm& t, double tau0) {
  if (!t.fitted) return "-";
  if (c.unit == "rad/s" || c.unit == "m/s^2") {
    DatasheetNoise one;
    const std::string name = t.name;
    if (name == "random_walk") one.random_walk = t.value;
    else if (name == "bias_instability") one.bias_instability = t.value;
    else if (name == "rate_random_walk") one.rate_random_walk = t.value;
    else if (name == "quantization") one.quantization = t.value, one.sample_time_s = tau0;
    if (name != "rate_ramp") {
      const auto j = datasheet_noise_to_json(one, c.gyro);
      for (const auto& [k, v] : j.items())
        if (k != "sample_time" && k != "bias_instability_corner" && k != "bias_instability_low_corner")
          return v.get<std::string>() + format_cell(" +- %.3g", 100.0 * t.one_sigma / t.value) + "%";
    }
  }
  return format_cell("%.4g", t.value) + format_cell(" +- %.2g ", t.one_sigma) + c.unit;
}

}  // namespace

int allan_command(int argc, char** argv) {
  const CommandSpec& spec = command_spec("allan");
  const Args args(argc, argv, spec);
  check_command_outputs(args, spec);
  if (!has_log(args)) throw InputError("--log", "missing; allowed: --log FILE, or --log-gyro FILE with --log-accel FILE");
  const ImuLog log = log_from_args(args);
  std::optional<RawToPhysical> cal;
  if (args.has("calibration")) cal = raw_to_physical_from_calibration(args.value("calibration"), "--calibration");
  const auto [start, end] = log_span_from_args(args);
  const auto channels = args.has("channels") ? split_commas(args.value("channels")) : std::vector<std::string>{};
  const AllanAnalysis a = analyse_allan(log, channels, cal, start, end);
  nlohmann::json j = allan_to_json(a);
  require_finite(j);
  std::vector<OutputItem> outputs;
  if (args.has("out")) outputs.push_back({args.value("out"), j.dump(1) + "\n", "--out"});
  if (args.has("spec-out")) outputs.push_back({args.value("spec-out"), spec_to_json(allan_noise_spec(a)).dump(2) + "\n", "--spec-out"});
  if (args.has("spectra-out")) outputs.push_back({args.value("spectra-out"), allan_spectra_json(a).dump(2) + "\n", "--spectra-out"});
  const bool table = !args.flag("quiet") && !(args.has("out") && args.value("out") == "-");
  if (table) {
    std::cout << "isu allan: " << a.source << ", " << format_cell("%.1f s", a.duration_s) << " at " << format_cell("%.4g s", a.tau0_s)
              << " (overlapping Allan deviation, 68.3 % interval)\n";
    std::vector<std::vector<std::string>> rows = {{"tau"}};
    for (const auto& c : a.channels) rows[0].push_back(c.name + " (" + c.unit + ")");
    for (std::size_t i = 0; i < a.channels.front().points.size(); ++i) {
      std::vector<std::string> row = {format_cell("%.4g s", a.channels.front().points[i].tau_s)};
      for (const auto& c : a.channels) row.push_back(format_cell("%.4g", c.points[i].deviation));
      rows.push_back(row);
    }
    print_columns(std::cout, rows, 0);
    std::cout << "\nfitted IEEE Std 952 terms (one-sigma; - not in the fit):\n";
    std::vector<std::vector<std::string>> terms = {{"channel", "quantization", "random walk", "bias instability", "rate random walk", "rate ramp"}};
    for (const auto& c : a.channels) {
      std::vector<std::string> row = {c.name};
      for (const auto& t : c.fit.terms) row.push_back(term_text(c, t, a.tau0_s));
      terms.push_back(row);
    }
    print_columns(std::cout, terms, 1);
    if (!a.physical) std::cout << "(in counts: give --calibration CAL.json, from isu calibrate --log, for units, a spec and a spectra file)\n";
    std::cout << "(a rate ramp has no isu noise term: it is left out of the spec and the spectra file)\n";
  }
  write_outputs(outputs);
  if (table)
    for (const auto& o : outputs) std::cout << "wrote " << o.path << "\n";
  return 0;
}

}  // namespace isu
