#pragma once
// Refusals before a table-less solve, of logs whose numbers cannot be what their format says: a gyro
// that reads thousands of rad/s at rest, an accelerometer whose static magnitude is far from g in the
// stated unit (raw counts read as SI, a wrong unit), gyro and accelerometer files swapped.
#include "imu_log/imu_log.h"
#include "imu_log/static_intervals.h"

namespace isu {

// On the log's first seconds (its initial rest): physical channels must read a plausible rest.
// InputError naming --log-format (or --log-gyro/--log-accel for a swap) with the fix.
void check_log_plausible(const ImuLog& log, double gravity_m_s2);

// On the static intervals: the accelerometers' means must differ between positions (they point each
// axis up and down) far more than the gyros' do (a bias that moves a little). Otherwise the files or
// columns are swapped.
void check_triads_not_swapped(const StaticDetection& d);

}  // namespace isu
