// isu calibrate --log FILE | --log-gyro FILE --log-accel FILE: the calibration of a raw IMU log
// without a rate table (calibration/tableless_calibration.h), as isu.calibration/1 and a table.
#include <cstdio>
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>

#include "budget/budget_json.h"
#include "calibration/tableless_json.h"
#include "calibration/tableless_spec.h"
#include "models/instrument_spec.h"
#include "cli/log_options.h"
#include "cli/output_format.h"
#include "models/output_file.h"
#include "cli/text_table.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

void print_result(const ImuLog& log, const TablelessResult& r) {
  const auto& d = r.detection;
  std::printf("isu calibrate: %s, %zu samples over %.1f s (%.4g s each), without a rate table\n", log.source.c_str(), log.size(),
              log.t_s.back() - log.t_s.front(), log.sample_time_s());
  std::printf("static intervals: %zu found (threshold %.3g x the initial rest's moving variance), %zu rejected\n", d.intervals.size(),
              d.multiple, d.rejected.size());
  for (const auto& x : d.rejected) std::printf("  rejected %.2f s to %.2f s: %s\n", x.t_begin_s, x.t_end_s, x.reason.c_str());
  for (const auto& n : r.notes) std::printf("%s\n", n.c_str());
  std::vector<std::vector<std::string>> rows = {{"triad", "parameter", "estimate", "one-sigma", "prior", "fit", "unit", ""}};
  for (const auto* t : {&r.accel, &r.gyro})
    for (std::size_t i = 0; i < t->names.size(); ++i) {
      bool weak = false, held = false;
      for (const auto& w : t->weakly_determined) weak = weak || w.name == t->names[i];
      for (const auto& h : t->held_at_prior) held = held || h.name == t->names[i];
      rows.push_back({t == &r.accel ? "accelerometer" : "gyro", t->names[i], format_cell("%.8g", t->estimate[Eigen::Index(i)]),
                      format_cell("%.3g", t->one_sigma[Eigen::Index(i)]), format_cell("%.3g", t->one_sigma_prior[Eigen::Index(i)]),
                      format_cell("%.3g", t->one_sigma_fit[Eigen::Index(i)]), t->units[i], held ? "held at prior" : weak ? "weakly determined" : ""});
    }
  print_columns(std::cout, rows, 2);
  for (const auto* t : {&r.accel, &r.gyro})
    std::printf("%s one-sigmas: %s (n - p = %d)\n", t == &r.accel ? "accelerometer" : "gyro", t->sigma_rule.c_str(), t->degrees_of_freedom);
  for (const auto* t : {&r.accel, &r.gyro})
    for (const auto& w : t->weakly_determined)
      std::printf("weakly determined: %s %s: %s; %s%s\n", t == &r.accel ? "accelerometer" : "gyro", w.name.c_str(), w.reason.c_str(),
                  w.remedy.empty() ? "no single position found that would help" : ("would be determined by " + w.remedy).c_str(),
                  w.design_target.empty() ? "" : ("; a rate table's plan: isu design-plan --target " + w.design_target).c_str());
  for (const auto* t : {&r.accel, &r.gyro})
    for (const auto& h : t->held_at_prior)
      std::printf("held at prior: %s %s: %s; %s%s\n", t == &r.accel ? "accelerometer" : "gyro", h.name.c_str(), h.reason.c_str(),
                  h.remedy.empty() ? "no single position found that would help" : ("would be determined by " + h.remedy).c_str(),
                  h.design_target.empty() ? "" : ("; a rate table's plan: isu design-plan --target " + h.design_target).c_str());
  std::printf("gravity magnitude |a| - g over the intervals: rms %.4g m/s^2 before (the initial guess), %.4g m/s^2 after; "
              "per-sample noise %.4g m/s^2\n",
              r.gravity_rms_before, r.gravity_rms_after, r.sample_noise_m_s2);
  std::printf("gravity-direction residual of the gyros over the %zu motions: rms %.4g rad\n", d.intervals.size() - 1, r.gyro.residual_rms);
}

}  // namespace

int log_calibration(const Args& args) {
  const OutputFormat format = output_format(args);
  const ImuLog log = log_from_args(args);
  TablelessOptions o;
  o.detection = static_options_from_args(args);
  o.automatic_window = !args.has("static-window");
  o.automatic_initial_rest = !args.has("initial-static");
  o.automatic_min_interval = !args.has("min-interval");
  if (args.has("sigma-from")) {
    const std::string v = args.value("sigma-from");
    if (v == "prior") o.sigma_from = SigmaFrom::kPrior;
    else if (v == "fit") o.sigma_from = SigmaFrom::kFit;
    else if (v == "larger") o.sigma_from = SigmaFrom::kLarger;
    else throw InputError("--sigma-from", "\"" + excerpt(v) + "\"; allowed: prior, fit, larger");
  }
  if (args.has("gravity")) o.gravity_m_s2 = parse_quantity(args.value("gravity"), dim::kAcceleration, "--gravity", "9.81744 m/s^2, 1 g");
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  // Every input of the outputs is read before the solve: the prior spec of the terms the log cannot see.
  const bool prior_given = args.has("spec");
  const InstrumentSpec prior = prior_given ? load_instrument_spec(args.value("spec"), "--spec") : default_instrument_spec();
  if (args.has("spec-out")) check_calibrated_frame_mounting(prior.mounting, "--spec");
  // What the log cannot see is held at the given spec's one-sigmas (the source's Chart 6-10 is no
  // prior for an instrument the log is of, so without --spec it is refused).
  if (prior_given) o.prior = tableless_prior(prior, "--spec " + args.value("spec"));
  TablelessResult r = calibrate_without_table(log, o);
  // Each weak or held parameter's coefficient and a target that isu design-plan --weak-from takes.
  if (along_calibrated_axes(prior.mounting)) name_design_targets(r, prior.mounting);
  nlohmann::json j = tableless_to_json(log, o, r);
  std::optional<InstrumentSpec> spec;
  if (args.has("spec-out")) {
    spec = tableless_calibrated_spec(r, prior, log.source, prior_given);
    j["spec"] = spec_to_json(*spec);
    j["spec_prior"] = prior_given ? args.value("spec") : "the source's Chart 6-10 (no --spec given)";
  }
  require_finite(j);
  const bool table = !args.flag("quiet") && !(args.has("out") && args.value("out") == "-");
  if (!args.flag("quiet"))  // the warnings are in the JSON too
    for (const auto& w : r.warnings) std::fprintf(stderr, "isu calibrate: warning: %s\n", w.c_str());
  if (table) print_result(log, r);
  // Both outputs, or neither.
  std::vector<OutputItem> outputs;
  if (args.has("out")) outputs.push_back({args.value("out"), output_text(j, format, 1), "--out"});
  if (args.has("spec-out")) outputs.push_back({args.value("spec-out"), j["spec"].dump(2) + "\n", "--spec-out"});
  write_outputs(outputs);
  if (table && args.has("out")) std::printf("wrote %s\n", args.value("out").c_str());
  if (table && args.has("spec-out"))
    std::printf("wrote the instrument spec for isu budget: %s (bias, scale factor and misalignment from the log; the other terms "
                "held at %s)\n",
                args.value("spec-out").c_str(), prior_given ? ("--spec " + args.value("spec") + "'s").c_str() : "the source's Chart 6-10");
  return 0;
}

}  // namespace isu
