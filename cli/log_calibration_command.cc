// isu calibrate --log FILE | --log-gyro FILE --log-accel FILE: the calibration of a raw IMU log
// without a rate table (calibration/tableless_calibration.h), as isu.calibration/1 and a table.
#include <cstdio>
#include <iostream>

#include "budget/budget_json.h"
#include "calibration/tableless_json.h"
#include "cli/log_options.h"
#include "cli/output_file.h"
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
  std::vector<std::vector<std::string>> rows = {{"triad", "parameter", "estimate", "one-sigma", "unit"}};
  for (const auto* t : {&r.accel, &r.gyro})
    for (std::size_t i = 0; i < t->names.size(); ++i)
      rows.push_back({t == &r.accel ? "accelerometer" : "gyro", t->names[i], format_cell("%.8g", t->estimate[Eigen::Index(i)]),
                      format_cell("%.3g", t->one_sigma[Eigen::Index(i)]), t->units[i]});
  print_columns(std::cout, rows, 2);
  std::printf("gravity magnitude |a| - g over the intervals: rms %.4g m/s^2 before (the initial guess), %.4g m/s^2 after; "
              "per-sample noise %.4g m/s^2\n",
              r.gravity_rms_before, r.gravity_rms_after, r.sample_noise_m_s2);
  std::printf("gravity-direction residual of the gyros over the %zu motions: rms %.4g rad\n", d.intervals.size() - 1, r.gyro.residual_rms);
}

}  // namespace

int log_calibration(const Args& args) {
  const ImuLog log = log_from_args(args);
  TablelessOptions o;
  o.detection = static_options_from_args(args);
  if (args.has("gravity")) o.gravity_m_s2 = parse_quantity(args.value("gravity"), dim::kAcceleration, "--gravity", "9.81744 m/s^2, 1 g");
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  const TablelessResult r = calibrate_without_table(log, o);
  nlohmann::json j = tableless_to_json(log, o, r);
  require_finite(j);
  const bool table = !args.flag("quiet") && !(args.has("out") && args.value("out") == "-");
  for (const auto& w : r.warnings) std::fprintf(stderr, "isu calibrate: warning: %s\n", w.c_str());
  if (table) print_result(log, r);
  if (args.has("spec-out"))
    throw InputError("--spec-out", "a calibration without a rate table gives the triads, not the Chart 6-1 spec; allowed: --out");
  if (args.has("out")) {
    write_output(args.value("out"), j.dump(1) + "\n", "--out");
    if (table) std::printf("wrote %s\n", args.value("out").c_str());
  }
  return 0;
}

}  // namespace isu
