// isu simulate: the Monte Carlo alignment simulation of Section 5 (docs/simulation.md).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "budget/budget_json.h"
#include "cli/args.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/text_table.h"
#include "models/units.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "simulate/simulate_json.h"
#include "simulate/simulation.h"

namespace isu {
namespace {

int parse_count(const std::string& text, const std::string& option, int lo, int hi) {
  const double x = parse_number(text, option);
  if (x != std::floor(x) || x < lo || x > hi)
    throw InputError(option, "\"" + excerpt(text) + "\" is not allowed; allowed: a whole number from " + std::to_string(lo) + " to " +
                                 std::to_string(hi));
  return int(x);
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw InputError("--shard", "\"" + excerpt(text) + "\"; expected i/n with 1 <= i <= n, e.g. 2/4");
  const int n = parse_count(text.substr(slash + 1), "--shard", 1, 1000000);
  const int i = parse_count(text.substr(0, slash), "--shard", 1, n);
  return {i, n};
}

// Every quantity with its unit: the window (K intervals of dt), the quanta (accelerometer velocity in
// ft/s, as the source gives them, and gyro angle in arcsec), the word length in bits and the rms
// alignment error with its 95 % interval in arcsec; for gyrocompass results, the trials whose
// east gyro's count over the window is off by half a quantum or more.
void print_table(const nlohmann::json& j) {
  std::vector<std::vector<std::string>> rows = {{"method", "estimator", "orientation", "K", "dt", "accel. quantum", "gyro quantum",
                                                 "word length", "noise", "trials", "rms error", "95% interval",
                                                 "east-gyro events"}};
  for (const auto& r : j["results"]) {
    const std::string bits = r["word_bits"].is_null() ? "-" : std::to_string(r["word_bits"].get<int>()) + " bits";
    std::string est = r["estimator"].get<std::string>();
    if (r["steps"].get<int>() > 1) est += " #" + std::to_string(r["step"].get<int>() + 1);
    const double qa = r["quantization"]["accelerometer_ft_s"].get<double>(), qg = r["quantization"]["gyro_rad"].get<double>();
    rows.push_back({r["method"].get<std::string>(), est, r["orientation"].get<std::string>(), std::to_string(r["K"].get<int>()),
                    format_cell("%.4g s", r["dt_s"].get<double>()), qa > 0.0 ? format_cell("%.3g ft/s", qa) : "none",
                    qg > 0.0 ? format_cell("%.3g arcsec", qg / unit::kArcsec) : "none", bits, r["noise"].get<std::string>(),
                    std::to_string(r["trials"].get<int>()), format_cell("%.3f arcsec", r["rms_arcsec"].get<double>()),
                    format_cell("[%.3f, ", r["rms_ci95_arcsec"][0].get<double>()) +
                        format_cell("%.3f] arcsec", r["rms_ci95_arcsec"][1].get<double>()),
                    r.contains("east_gyro_quantum_events") ? std::to_string(r["east_gyro_quantum_events"].get<int>()) + " trials" : "-"});
  }
  print_columns(std::cout, rows, 3);
}

int merge_command(int argc, char** argv) {
  std::vector<std::string> files;
  std::string out = "-";
  bool quiet = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--merge") continue;
    if (a == "--help" || a == "-h") {
      std::fputs(command_help(command_spec("simulate")).c_str(), stdout);
      throw HelpShown{};
    }
    if (a == "--out") {
      if (i + 1 >= argc) throw InputError("--out", "needs a value (a file name, or - for standard output)");
      out = argv[++i];
    } else if (a.rfind("--out=", 0) == 0) {
      out = a.substr(6);
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a.rfind("--", 0) == 0) {
      throw InputError(a, "is not allowed with --merge; allowed: --merge FILE... --out FILE [--quiet]");
    } else {
      files.push_back(a);
    }
  }
  check_output_path(out, "--out");
  std::vector<NamedPath> inputs;
  for (const auto& f : files) inputs.push_back({"--merge", f});
  check_distinct_paths({{"--out", out}}, inputs);
  std::vector<nlohmann::json> parts;
  for (const auto& f : files) parts.push_back(read_json_file(f, "--merge"));
  const nlohmann::json merged = merge_simulations(parts, files);
  require_finite(merged);
  write_output(out, merged.dump() + "\n", "--out");  // compact, as isu simulate writes
  if (!quiet && out != "-") {
    print_table(merged);
    std::cout << "merged " << files.size() << " files into " << out << "\n";
  }
  return 0;
}

}  // namespace

int simulate_command(int argc, char** argv) {
  for (int i = 2; i < argc; ++i)
    if (!std::strcmp(argv[i], "--merge") || !std::strncmp(argv[i], "--merge=", 8)) return merge_command(argc, argv);
  const Args args(argc, argv, command_spec("simulate"));
  if (args.flag("list-presets")) {
    for (const auto& n : preset_names()) std::cout << n << "\n";
    return 0;
  }
  check_command_outputs(args, command_spec("simulate"));
  if (args.has("config") && args.has("preset")) throw InputError("--config", "give --config FILE or --preset NAME, not both");
  std::string preset = args.value_or("preset", args.has("config") ? "" : "table5-1");
  const std::string file = args.has("config") ? args.value("config") : preset_path(preset, "", "--preset");
  // A preset's errors name --preset: the user gave no --config.
  const nlohmann::json config_as_read = read_json_file(file, args.has("config") ? "--config" : "--preset");
  SimConfig config = parse_sim_config(config_as_read, file);
  if (args.has("trials")) config.trials = parse_count(args.value("trials"), "--trials", 1, 100000000);
  if (args.has("seed")) {
    const double s = parse_number(args.value("seed"), "--seed");
    if (s < 0 || s != double((unsigned long long)s) || s > 9.0e15)
      throw InputError("--seed", "\"" + excerpt(args.value("seed")) + "\" is not allowed; allowed: a whole number from 0 to 9e15");
    config.seed = (unsigned long long)s;
  }
  if (args.has("quantization-mode"))
    config.sensors.quantization_mode = parse_quantization_mode(args.value("quantization-mode"), "--quantization-mode");
  const int threads = args.has("threads") ? parse_count(args.value("threads"), "--threads", 1, 1024) : 0;
  int begin = 0, end = config.trials;
  std::string shard;
  if (args.has("shard")) {
    const auto [i, n] = parse_shard(args.value("shard"));
    if (n > config.trials)
      throw InputError("--shard", "\"" + excerpt(args.value("shard")) + "\": " + std::to_string(n) + " shards of " +
                                      std::to_string(config.trials) + " trials; allowed: at most one shard per trial");
    std::tie(begin, end) = shard_range(config.trials, i, n);
    shard = std::to_string(i) + "/" + std::to_string(n);
  }
  const SimOutput output = run_simulation(config, begin, end, threads);
  // Every trial's error is part of the output's contract (per_trial_arcsec); --summary-only leaves
  // them out (10^5 trials' errors are most of the file and of the time to write it). A shard
  // keeps them: a merge needs them.
  if (args.flag("summary-only") && !shard.empty())
    throw InputError("--summary-only", "is not allowed with --shard; allowed: a shard carries every trial's error, which --merge needs");
  // The text (streamed, compact) is checked before anything is written or printed: never a NaN
  // written as if it were a result. The table reads the summaries.
  const std::string out = args.value_or("out", "");
  const nlohmann::json j = simulation_summary_json(config, preset, output, shard, !args.flag("summary-only"), config_as_read);
  std::string text = simulation_json_text(j, output);
  text += '\n';
  if (!out.empty()) write_output(out, std::move(text), "--out");
  if (!args.flag("quiet") && out != "-") {
    std::cout << config.name << (config.description.empty() ? "" : ": " + config.description) << "\n";
    print_table(j);
    if (!out.empty()) std::cout << "wrote " << out << "\n";
  }
  return 0;
}

}  // namespace isu
