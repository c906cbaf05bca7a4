#pragma once
/// \file
/// Static-interval detection in a raw IMU log (Tedaldi, Pretto and Menegatti, "A robust and easy to
/// implement method for IMU calibration without external equipments", ICRA 2014, Section IV-A): the
/// moving variance of each accelerometer channel over a window t_w, its norm
///   s(t) = || (var_x, var_y, var_z) ||,
/// against a threshold k s_init, s_init the same norm over the log's initial static interval T_init.
/// A sample is still when the whole window centred on it is: runs of still samples of at least
/// min_interval_s are the static intervals. Runs too short, and runs whose mean gyro output departs
/// from the initial rest's by more than 3 times the rest's per-sample scatter and 10 times the median
/// departure of the runs (a steady turn about the vertical, which the accelerometers do not see,
/// stands out from the positions' own g-dependent drifts), are reported as rejected with the reason. The
/// first interval is the initial rest (the gyro bias comes from it): a log whose rest is not found
/// still is refused.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "imu_log/imu_log.h"

namespace isu {

/// The static-interval detector's settings (Tedaldi IV-A), in s.
struct StaticOptions {
  double window_s = 2.0;          ///< t_w
  double initial_static_s = 30.0; ///< T_init: the log begins at rest this long
  double min_interval_s = 2.0;    ///< shorter still runs are rejected
  /// k; empty: chosen by the calibration (the multiple whose intervals fit gravity best, Tedaldi IV-A).
  std::optional<double> threshold_multiple;

  /// Windows and durations above 0 and finite, the window within T_init, k above 0.
  bool IsValid(std::string* why) const;
};

/// One static interval of a log.
struct StaticInterval {
  ///@{
  /// samples [begin, end)
  std::size_t begin = 0, end = 0;
  ///@}
  ///@{
  /// Its start and end (s).
  double t_begin_s = 0.0, t_end_s = 0.0;
  ///@}
  ///@{
  /// The mean accelerometer and gyro outputs over the interval (log units).
  Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero(), gyro_mean = Eigen::Vector3d::Zero();
  ///@}
  ///@{
  /// per sample
  Eigen::Vector3d accel_variance = Eigen::Vector3d::Zero(), gyro_variance = Eigen::Vector3d::Zero();
  ///@}
  /// The samples in the interval.
  std::size_t samples() const { return end - begin; }
};

/// A still run the detector rejected, and why.
struct RejectedRun {
  ///@{
  /// samples [begin, end)
  std::size_t begin = 0, end = 0;
  ///@}
  ///@{
  /// Its start and end (s).
  double t_begin_s = 0.0, t_end_s = 0.0;
  ///@}
  std::string reason;  ///< "too short (0.8 s < 2 s)", "not still enough (...: a steady turn)"
};

/// What the detector found: the intervals, the runs it rejected and its threshold.
struct StaticDetection {
  double multiple = 0.0;        ///< k used
  double initial_norm = 0.0;    ///< s_init
  double threshold = 0.0;       ///< k s_init
  std::size_t window_samples = 0;  ///< The moving-variance window in samples.
  std::vector<StaticInterval> intervals;  ///< The static intervals, in time order (the first is the initial rest).
  std::vector<RejectedRun> rejected;  ///< The still runs rejected.
};

/// Throws InputError when T_init does not fit in the log or is not still (its own variance is the
/// reference, so a log that starts moving cannot be calibrated this way).
StaticDetection detect_static_intervals(const ImuLog& log, const StaticOptions& options, double multiple);
/// The same with the log's sample time (log.sample_time_s(), a median over the log) and the
/// accelerometers' moving variance norm over the options' window (moving_variance_norm of log.accel
/// over static_window_samples) already formed: a search over thresholds forms them once.
StaticDetection detect_static_intervals(const ImuLog& log, const StaticOptions& options, double multiple, double sample_time_s,
                                        const std::vector<double>& accel_variance_norm);
/// The window in samples that detect_static_intervals uses for `window_s` (odd, at least 3).
std::size_t static_window_samples(double sample_time_s, double window_s);

/// The log's initial rest found from the data: the time from the first sample to where the moving
/// variance norm (over `window_s`) first exceeds 10 times its median over the log's first 5 s (or
/// first fifth, if shorter), less half a window. InputError when that is under 2 windows (the log
/// does not begin at rest).
double find_initial_rest_s(const ImuLog& log, double window_s);

/// The moving variance norm s(t) of a 3-channel signal over a centred window of w samples (odd),
/// O(N) with running sums; the first and last w/2 samples take the nearest full window. A window longer
/// than the signal is shortened to fit it (a signal of one sample gives 0).
std::vector<double> moving_variance_norm(const Eigen::Matrix<double, Eigen::Dynamic, 3>& x, std::size_t w);

}  // namespace isu
