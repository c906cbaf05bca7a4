// isu simulate-calibration (plan and truth -> readings) and isu calibrate (readings ->
// constants, covariance and the instrument spec for isu budget).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <nlohmann/json.hpp>

#include "budget/budget_json.h"
#include "calibration/calibration_simulation.h"
#include "calibration/log_readings.h"
#include "calibration/calibration_solve.h"
#include "calibration/reduced_equations.h"
#include "cli/args.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/output_format.h"
#include "cli/noise_option.h"
#include "cli/log_options.h"
#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {

int simulate_calibration_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("simulate-calibration"));
  if (!args.has("plan")) throw InputError("--plan", "missing: give the calibration plan (e.g. cases/plans/standard-24-with-rotations.json)");
  if (!args.has("out") && !args.has("log-out"))
    throw InputError("--out", "missing: give the readings file to write (- for standard output), or --log-out for a raw log");
  if (args.has("out") && args.has("log-out")) throw InputError("--log-out", "given with --out; allowed: one of them");
  check_command_outputs(args, command_spec("simulate-calibration"));
  const std::string plan_path = args.value("plan");
  const CalibrationPlan plan = load_calibration_plan(plan_path, "--plan");
  const InstrumentSpec instrument = args.has("spec") ? load_instrument_spec(args.value("spec"), "--spec") : default_instrument_spec();
  Eigen::VectorXd truth = example_truth();
  if (args.has("truth")) {
    const nlohmann::json t = read_json_file(args.value("truth"), "--truth");
    const nlohmann::json& list = t.is_object() && t.contains("truth") ? t.at("truth") : t;
    truth = parameters_from_json(list, args.value("truth"));
  }
  SimulationOptions o;
  if (args.has("seed")) {
    const double s = parse_number(args.value("seed"), "--seed");
    // Whole numbers a double holds exactly: beyond 2^53 the seed would not be the one given.
    if (s < 0 || s != std::floor(s) || s > 9007199254740992.0)
      throw InputError("--seed", "\"" + excerpt(args.value("seed")) + "\"; allowed: a whole number from 0 to 2^53 (9007199254740992)");
    o.seed = std::uint64_t(s);
  }
  const NoiseOption noise_option = noise_option_from_args(args, instrument);
  o.noise = noise_option.model;
  o.spectra = noise_option_spectra(noise_option);
  o.laboratory = noise_option.laboratory.name;
  const std::string noise = noise_description(noise_option, instrument);
  const std::string q = args.value_or("quantization", "on");
  if (q != "on" && q != "off") throw InputError("--quantization", "\"" + excerpt(q) + "\"; allowed: on, off");
  o.quantization = q == "on";
  // Counts of an instrument without a pulse output are of isu's bookkeeping weight: rounding them
  // would invent a quantization the instrument does not have.
  const bool pulses = instrument.gyro_pulse_output && instrument.accel_pulse_output;
  if (o.quantization && !pulses) {
    o.quantization = false;
    std::fprintf(stderr, "isu simulate-calibration: the spec gives no pulse weight or resolution for its %s: the readings are not "
                         "quantized (as --quantization off)\n",
                 !instrument.gyro_pulse_output ? "gyros" : "accelerometers");
  }
  if (args.has("log-out")) {
    LogSimulationOptions lo;
    lo.seed = o.seed;
    lo.noise = o.noise;
    lo.spectra = o.spectra;
    if (args.has("log-rate")) lo.sample_rate_hz = parse_number_or_quantity(args.value("log-rate"), dim::kFrequency, 1.0, "--log-rate", "100, 100Hz, 1kHz");
    if (std::string why; !lo.IsValid(&why)) throw InputError("--log-rate", why);
    const ImuLog log = simulate_log(plan, instrument, truth, lo);
    std::ostringstream text;
    write_imu_log(log, text);
    write_output(args.value("log-out"), text.str(), "--log-out");
    if (!args.flag("quiet") && args.value("log-out") != "-")
      std::printf("isu simulate-calibration: %zu samples at %g Hz of \"%s\", seed %llu -> %s; noise: %s (read it with --log-format "
                  "time=s,gyro=increment:counts,accelerometer=increment:counts)\n",
                  log.size(), lo.sample_rate_hz, plan.name.c_str(), (unsigned long long)o.seed,
                  args.value("log-out").c_str(), noise.c_str());
    return 0;
  }
  const CalibrationReadings r = simulate_readings(plan, instrument, truth, o);
  nlohmann::json j = readings_to_json(r);
  j["seed"] = o.seed;
  require_finite(j);
  write_output(args.value("out"), j.dump(1) + "\n", "--out");
  if (!args.flag("quiet") && args.value("out") != "-")
    std::printf("isu simulate-calibration: %zu positions of \"%s\", quantization %s, seed %llu -> %s; noise: %s\n",
                r.positions.size(), r.plan.name.c_str(), o.quantization ? "on" : "off", (unsigned long long)o.seed,
                args.value("out").c_str(), noise.c_str());
  return 0;
}

int calibrate_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("calibrate"));
  check_command_outputs(args, command_spec("calibrate"));
  const OutputFormat format = output_format(args);
  if (has_log(args) && args.has("readings")) throw InputError("--readings", "given with a log; allowed: readings or a log, not both");
  if (has_log(args) && !args.has("plan")) return log_calibration(args);  // no rate table
  if (!has_log(args) && (args.has("plan") || args.has("spec")))
    throw InputError(args.has("plan") ? "--plan" : "--spec", "given without a log; allowed: with --log (the readings carry their plan and spec)");
  if (!has_log(args) && !args.has("readings"))
    throw InputError("--readings", "missing: give the readings file, or a log (--log, or --log-gyro and --log-accel)");
  std::optional<LogReadings> from_log;
  if (has_log(args)) {
    // A rate table's log: its positions summed into readings, each with its noise from the samples.
    const CalibrationPlan plan = load_calibration_plan(args.value("plan"), "--plan");
    const InstrumentSpec inst = args.has("spec") ? load_instrument_spec(args.value("spec"), "--spec") : default_instrument_spec();
    from_log = readings_from_log(log_from_args(args), plan, inst, static_options_from_args(args));
  }
  CalibrationReadings r = from_log ? from_log->readings : load_readings(args.value("readings"), "--readings");
  if (args.has("noise") || args.has("laboratory")) {
    // The solve's weights under another noise model than the readings carry (what-if, or readings
    // written by another tool): the readings' own noise is the default.
    if (from_log) throw InputError(args.has("noise") ? "--noise" : "--laboratory", "given with a log; allowed: with --readings (a log's readings carry the noise of their samples)");
    const NoiseOption n = noise_option_from_args(args, r.instrument);
    r.noise = n.model;
    r.laboratory = n.laboratory.name;
    r.spectra = noise_option_spectra(n);
  }
  SolveOptions o;
  o.hold_unobservable = args.flag("hold-unobservable");
  o.robust = args.flag("robust");
  o.quantization = r.quantized;
  std::optional<InstrumentSpec> prior;
  if (args.has("prior")) prior = load_instrument_spec(args.value("prior"), "--prior");
  const CalibrationResult res = calibrate(r, o);
  nlohmann::json j = calibration_to_json(r, res, prior ? &*prior : nullptr);
  if (from_log) {
    nlohmann::json windows = nlohmann::json::array();
    for (std::size_t i = 0; i < from_log->windows_s.size(); ++i)
      windows.push_back({{"position", r.plan.positions[i].name}, {"t_begin_s", from_log->windows_s[i].first},
                         {"t_end_s", from_log->windows_s[i].second}});
    j["log"] = {{"method", "with a rate table: the log's static intervals and steady turns matched to the plan's positions in order, "
                           "summed over each data time; each reading's noise from its samples"},
                {"threshold_multiple", from_log->detection.multiple},
                {"static_intervals_found", from_log->detection.intervals.size()},
                {"windows", windows}};
  }
  std::optional<ReducedEstimates> reduced;
  if (args.flag("reduced")) {
    reduced = reduced_equation_estimates(r);
    nlohmann::json list = nlohmann::json::array();
    for (int i = 0; i < kCoefficientCount; ++i) {
      if (!reduced->estimated[std::size_t(i)]) continue;
      const double diff = reduced->estimate[i] - res.estimate[i];
      list.push_back({{"name", coefficient_name(i)}, {"unit", coefficient_info(i).display_unit}, {"estimate", reduced->estimate[i]},
                      {"minus_full", diff}, {"minus_full_over_sigma", res.one_sigma[i] > 0 ? diff / res.one_sigma[i] : 0.0}});
    }
    j["reduced_equations"] = {{"method", "Section 2.1.1: pairs of positions, at most 2x2 solutions; other terms taken as zero"},
                              {"parameters", list}};
  }
  require_finite(j);
  const bool table = !args.flag("quiet") && !(args.has("out") && args.value("out") == "-");
  // A warning reaches the terminal even with --quiet or --out -: standard error is for it.
  if (!args.flag("quiet"))  // the warnings are in the JSON too
    for (const auto& w : res.warnings) std::fprintf(stderr, "isu calibrate: warning: %s\n", w.c_str());
  if (table) {
    std::printf("isu calibrate: %s (%zu positions, %d readings), chi2 %.1f, %s\n", r.plan.name.c_str(), r.positions.size(),
                res.residual_count, res.chi2, res.solver_report.c_str());
    std::printf("noise: %s; %s\n", j["noise"]["description"].get<std::string>().c_str(), j["noise"]["quantization"].get<std::string>().c_str());
    std::printf("%-32s %14s %12s %-10s%s\n", "parameter", "estimate", "one-sigma", "unit", r.truth ? "       truth   error/sigma" : "");
    for (int i = 0; i < kCoefficientCount; ++i) {
      std::printf("%-32s %14.6g %12.3g %-10s", coefficient_name(i).c_str(), res.estimate[i], res.one_sigma[i], coefficient_info(i).display_unit);
      if (res.held[std::size_t(i)])
        std::printf(" held (%s); the spec keeps its prior one-sigma %.3g", res.held_reason[std::size_t(i)].c_str(),
                    prior_one_sigma(r, i, prior ? &*prior : nullptr));
      else if (r.truth) std::printf(" %12.6g %8.2f", (*r.truth)[i], res.one_sigma[i] > 0 ? (res.estimate[i] - (*r.truth)[i]) / res.one_sigma[i] : 0.0);
      std::printf("\n");
    }
    double worst = 0;
    std::string where;
    for (const auto& e : res.residuals)
      if (std::abs(e.normalized) > worst) {
        worst = std::abs(e.normalized);
        where = e.position + ", " + e.sensor;
      }
    std::printf("largest normalised residual: %.2f (%s)\n", worst, where.c_str());
    if (reduced) {
      double worst_reduced = 0;
      std::string name;
      for (int i = 0; i < kCoefficientCount; ++i)
        if (reduced->estimated[std::size_t(i)] && res.one_sigma[i] > 0) {
          const double z = std::abs(reduced->estimate[i] - res.estimate[i]) / res.one_sigma[i];
          if (z > worst_reduced) {
            worst_reduced = z;
            name = coefficient_name(i);
          }
        }
      std::printf("reduced-equation estimates: largest difference from the full solve %.2f sigma (%s)\n", worst_reduced, name.c_str());
    }
  }
  // Both outputs, or neither: a --spec-out that cannot be written leaves --out as it was.
  std::vector<OutputItem> outputs;
  if (args.has("out")) outputs.push_back({args.value("out"), output_text(j, format, 1), "--out"});
  if (args.has("spec-out")) outputs.push_back({args.value("spec-out"), j["spec"].dump(2) + "\n", "--spec-out"});
  write_outputs(outputs);
  if (table && args.has("out")) std::printf("wrote %s\n", args.value("out").c_str());
  if (table && args.has("spec-out")) std::printf("wrote the instrument spec for isu budget: %s\n", args.value("spec-out").c_str());
  return 0;
}

}  // namespace isu
