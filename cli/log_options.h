#pragma once
// The options that read a raw IMU log (--log, --log-gyro with --log-accel, --log-format) and set the
// static detector (--initial-static, --static-window, --static-threshold, --min-interval); shared by
// isu calibrate and isu allan.
#include <optional>
#include <utility>

#include "cli/args.h"
#include "imu_log/imu_log.h"
#include "imu_log/static_intervals.h"

namespace isu {

// Whether a log is given (then --readings may not be).
bool has_log(const Args& args);
ImuLog log_from_args(const Args& args);
StaticOptions static_options_from_args(const Args& args);
// --start and --end (seconds of the log), when given.
std::pair<std::optional<double>, std::optional<double>> log_span_from_args(const Args& args);

// isu calibrate with a log (cli/log_calibration_command.cc).
int log_calibration(const Args& args);

}  // namespace isu
