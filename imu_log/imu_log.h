#pragma once
/// \file
/// A raw IMU log: time and three gyro and three accelerometer channels, sample by sample, as a
/// laboratory records it today (docs/lab-data.md). Read from one file (time and six channels) or two
/// (the gyros and the accelerometers apart, each time and three channels), whitespace- or
/// comma-separated, an optional header naming the columns, '#' comments.
///
/// The format (LogFormat) says what the channels are: gyro rates or angle increments, accelerometer
/// accelerations or velocity increments, in a physical unit (converted to SI at reading) or as raw
/// counts; and the time unit. Increments are turned into rates by dividing by each sample's interval,
/// so that every reader downstream sees rates: rad/s or counts/s for gyros, m/s^2 or counts/s for
/// accelerometers ("counts" for a rate channel in counts).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace isu {

/// gyro: rate or angle increment; accelerometer: acceleration or velocity increment
enum class ChannelKind { kRate, kIncrement };

/// What one kind's channels hold, and in what unit.
struct ChannelFormat {
  ChannelKind kind = ChannelKind::kRate;  ///< Rate or increment.
  bool counts = false;    ///< raw counts (no unit): calibration finds the scale
  double unit_si = 1.0;   ///< SI value of one unit (rad/s, rad, m/s^2, m/s) when not counts
  std::string unit_text;  ///< as given, for outputs
};

/// What a log's columns are (isu.log-format/1).
struct LogFormat {
  double time_unit_s = 1.0;  ///< s, ms, us
  ///@{
  /// The gyro and the accelerometer channels' formats.
  ChannelFormat gyro, accel{ChannelKind::kRate, false, 1.0, "m/s^2"};
  ///@}
  /// The columns of a single-file log, in order: t, gx, gy, gz, ax, ay, az, or "-" for a column to
  /// skip. Empty: the header's names, or else t gx gy gz ax ay az. Two-file logs: t x y z.
  std::vector<std::string> columns;
  LogFormat();

  /// Units of the right dimension, a positive time unit, columns naming t and each channel once.
  bool IsValid(std::string* why) const;
};

/// A format from a JSON file (isu.log-format/1, docs/lab-data.md) or inline:
/// "time=s,gyro=rate:counts,accelerometer=acceleration:counts,columns=t:gx:gy:gz:ax:ay:az"
/// (gyro=increment:rad, accelerometer=increment:m/s, gyro=rate:deg/s, ...). InputError naming `field`.
LogFormat parse_log_format(const std::string& text_or_path, const std::string& field);

/// A raw IMU log, the channels as rates.
struct ImuLog {
  std::vector<double> t_s;  ///< strictly increasing
  ///@{
  /// rates: SI, or counts per second / counts (see units)
  Eigen::Matrix<double, Eigen::Dynamic, 3> gyro, accel;
  ///@}
  ///@{
  /// "rad/s", "m/s^2", "counts" (rate channels in counts) or "counts/s" (increments in counts)
  std::string gyro_unit, accel_unit;
  ///@}
  ///@{
  /// Whether the gyro / accelerometer channels are in counts.
  bool gyro_counts = false, accel_counts = false;
  ///@}
  std::string source;  ///< the file(s), for messages
  /// The number of samples.
  std::size_t size() const { return t_s.size(); }
  double sample_time_s() const;  ///< the median interval
};

/// The default limit on a log file: 2 GiB (ISU_MAX_LOG_MB overrides, 1 to 65536).
std::size_t max_log_bytes();

/// One file, time and six channels. Malformed rows (a field that is not a decimal number, the wrong
/// number of fields, a time that does not increase) are InputErrors naming the file and the line.
ImuLog read_imu_log(const std::string& path, const LogFormat& format);
/// Two files, each time and three channels, the same times row by row (within half a sample).
ImuLog read_imu_log_pair(const std::string& gyro_path, const std::string& accel_path, const LogFormat& format);

}  // namespace isu
