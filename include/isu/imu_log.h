#pragma once
/// \file
/// \brief Raw IMU logs: reading them, their still intervals, and their Allan analysis.
///
/// - isu::read_imu_log reads a text log (one file, or gyro and accelerometer files) in any units
///   (isu::LogFormat: SI, counts, time units), never memory-mapped, within isu::max_log_bytes().
/// - isu::analyse_allan: the overlapping, modified, Hadamard and total deviations per channel, the
///   noise type identified at each tau, Greenhall's edf and chi-square intervals, and the IEEE Std 952
///   fit (quantization, random walk, bias instability, rate random walk, rate ramp) weighted by
///   them; isu::allan_noise_spec turns it into an instrument spec, isu::allan_kalibr_yaml into the
///   imu.yaml Kalibr reads. A log that moves is refused, naming its still part.
///
/// Units: times in s; a log in counts stays in counts unless a calibration (isu::RawToPhysical)
/// turns it into rad/s and m/s².
///
/// Errors: isu::InputError naming the file and line, or the option.
#include "imu_log/allan_analysis.h"
#include "imu_log/allan_deviations.h"
#include "imu_log/calibrated_log.h"
#include "imu_log/imu_log.h"
#include "imu_log/static_intervals.h"
