#pragma once
/// \file
/// A raw log turned into physical units by a table-less calibration's triads (isu apply-calibration):
/// w = M_g (raw - b_g), a = M_a (raw - b_a) in the calibrated body frame, sample by sample, and written
/// as text that every reader of logs takes (time in s, rad/s, m/s^2), as users of other calibration
/// tools expect.
#include <string>

#include "imu_log/allan_analysis.h"
#include "imu_log/imu_log.h"

namespace isu {

/// InputError naming `field` when the calibration was made from a log in other units than `log`'s
/// (it records them): the same --log-format must be given.
ImuLog apply_calibration(const ImuLog& log, const RawToPhysical& calibration, const std::string& field = "--calibration");

/// "# ..." comment lines (each of `comments`), the header "t gx gy gz ax ay az", then one row per
/// sample with 17 significant digits (the numbers read back exactly).
std::string imu_log_text(const ImuLog& log, const std::vector<std::string>& comments);

}  // namespace isu
