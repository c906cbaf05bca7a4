#include "cli/log_options.h"

#include "models/input_error.h"

namespace isu {

bool has_log(const Args& args) { return args.has("log") || args.has("log-gyro") || args.has("log-accel"); }

ImuLog log_from_args(const Args& args) {
  const LogFormat format = args.has("log-format") ? parse_log_format(args.value("log-format"), "--log-format") : LogFormat{};
  if (args.has("log") && (args.has("log-gyro") || args.has("log-accel")))
    throw InputError("--log", "given with --log-gyro/--log-accel; allowed: one file (--log) or two (--log-gyro and --log-accel)");
  if (args.has("log")) return read_imu_log(args.value("log"), format);
  if (!args.has("log-gyro") || !args.has("log-accel"))
    throw InputError(args.has("log-gyro") ? "--log-accel" : "--log-gyro", "missing; allowed: --log-gyro FILE with --log-accel FILE, or --log FILE");
  return read_imu_log_pair(args.value("log-gyro"), args.value("log-accel"), format);
}

std::pair<std::optional<double>, std::optional<double>> log_span_from_args(const Args& args) {
  std::optional<double> start, end;
  if (args.has("start")) start = parse_number(args.value("start"), "--start");
  if (args.has("end")) end = parse_number(args.value("end"), "--end");
  return {start, end};
}

StaticOptions static_options_from_args(const Args& args) {
  StaticOptions o;
  if (args.has("initial-static")) o.initial_static_s = parse_number(args.value("initial-static"), "--initial-static");
  if (args.has("static-window")) o.window_s = parse_number(args.value("static-window"), "--static-window");
  if (args.has("min-interval")) o.min_interval_s = parse_number(args.value("min-interval"), "--min-interval");
  if (args.has("static-threshold")) o.threshold_multiple = parse_number(args.value("static-threshold"), "--static-threshold");
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  return o;
}

}  // namespace isu
