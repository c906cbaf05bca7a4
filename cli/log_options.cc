#include "cli/log_options.h"

#include <sys/stat.h>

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
  // One file given for both: the same path, or two names of one file.
  struct stat g {}, a {};
  if (args.value("log-gyro") == args.value("log-accel") ||
      (::stat(args.value("log-gyro").c_str(), &g) == 0 && ::stat(args.value("log-accel").c_str(), &a) == 0 && g.st_dev == a.st_dev &&
       g.st_ino == a.st_ino && S_ISREG(g.st_mode)))
    throw InputError("--log-accel", "\"" + excerpt(args.value("log-accel")) + "\" is the same file as --log-gyro; allowed: the gyros' and the "
                                    "accelerometers' logs, two files (or --log for one file of both)");
  return read_imu_log_pair(args.value("log-gyro"), args.value("log-accel"), format);
}

std::pair<std::optional<double>, std::optional<double>> log_span_from_args(const Args& args) {
  std::optional<double> start, end;
  if (args.has("start")) start = parse_number_or_quantity(args.value("start"), dim::kTime, 1.0, "--start", "30, 30s, 0.5min");
  if (args.has("end")) end = parse_number_or_quantity(args.value("end"), dim::kTime, 1.0, "--end", "30, 30s, 0.5min");
  return {start, end};
}

StaticOptions static_options_from_args(const Args& args) {
  StaticOptions o;
  if (args.has("initial-static")) o.initial_static_s = parse_number_or_quantity(args.value("initial-static"), dim::kTime, 1.0, "--initial-static", "30, 30s, 0.5min");
  if (args.has("static-window")) o.window_s = parse_number_or_quantity(args.value("static-window"), dim::kTime, 1.0, "--static-window", "30, 30s, 0.5min");
  if (args.has("min-interval")) o.min_interval_s = parse_number_or_quantity(args.value("min-interval"), dim::kTime, 1.0, "--min-interval", "30, 30s, 0.5min");
  if (args.has("static-threshold")) o.threshold_multiple = parse_number(args.value("static-threshold"), "--static-threshold");
  if (std::string why; !o.IsValid(&why)) throw InputError("", why);
  return o;
}

}  // namespace isu
