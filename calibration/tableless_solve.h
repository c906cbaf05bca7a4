#pragma once
// The table-less calibration's fits (tableless_calibration.h documents them); the entry points
// there validate the options and check the log's plausibility, then call these.
#include <array>
#include <vector>

#include "calibration/gyro_direction_fit.h"  // DirectionMotion
#include "calibration/tableless_calibration.h"

namespace isu::tableless {

TablelessResult calibrate_without_table(const ImuLog& log, const TablelessOptions& options);
TablelessResult calibrate_from_intervals(const ImuLog& log, StaticDetection detection, const TablelessOptions& options);

// Two of calibrate_from_intervals' steps, declared for their tests:
// The gyro fit's start [g_yz, g_zy, g_xz, g_zx, g_xy, g_yx, k_x, k_y, k_z]: no misalignment, and unit
// scales for a log in units; for counts, the scale that turns the raw increments of the motions into
// the angles between their gravity directions (their upper fifth, then the best of a few about it).
std::array<double, 9> gyro_fit_start(const ImuLog& log, const std::vector<DirectionMotion>& motions, const Eigen::Vector3d& bias);
// The hand's jitter at the start (or end) of an interval, rad^2 per axis: the rotation the gyros see
// in the second at that end (Mg (raw - bias) integrated), detrended, less what their own white noise
// of per-sample covariance Q_rate (samples sample_time_s apart) gives there (a Brownian path detrended over T scatters T/15 of its
// diffusion); zero at least. How far the orientation where a motion's integration starts may stand
// from the interval's mean orientation, which its gravity direction stands for.
double end_jitter_variance(const ImuLog& log, const StaticInterval& interval, bool at_end, const Eigen::Matrix3d& Mg,
                           const Eigen::Vector3d& bias, const Eigen::Matrix3d& Q_rate, double sample_time_s);

}  // namespace isu::tableless
