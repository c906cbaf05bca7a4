#pragma once
// A rate-table calibration from a raw log (docs/lab-data.md, "With a rate table"): the log's static
// intervals and steady turns matched to an isu.plan/1's positions in order (each checked by the
// gravity direction it measures), summed over each position's data time into the per-position
// readings the Chart 6-1 solve takes (calibration_solve.h), with each reading's noise measured from
// its samples. And the inverse, for tests and what-ifs: a log of samples simulated from a plan
// (isu simulate-calibration --log-out), increments in pulses.
#include <cstdint>
#include <ostream>

#include "calibration/calibration_data.h"
#include "imu_log/imu_log.h"
#include "imu_log/static_intervals.h"

namespace isu {

struct LogSimulationOptions {
  double sample_rate_hz = 100.0;
  double margin_s = 5.0;      // still (or turning) time before and after each position's data time
  double transition_s = 6.0;  // the turn from one position to the next
  NoiseModel noise = NoiseModel::kSource;
  std::optional<CaltimeSpectra> spectra;  // the model's (none: default_noise_spectra)
  std::uint64_t seed = 1;
  // A sample rate of 1 to 10000 Hz, margins of at least 1 s (twice the detector's half-window),
  // transitions of 1 to 600 s.
  bool IsValid(std::string* why) const;
};

// The samples of every plan position in order, each held for margin + data time + margin, with
// transitions between them; gyro and accelerometer increments in pulses (white noise per sample
// whose sum over a position has the noise model's one-sigma), from the truth coefficients.
ImuLog simulate_log(const CalibrationPlan& plan, const InstrumentSpec& instrument, const Eigen::VectorXd& truth_display,
                    const LogSimulationOptions& options);

// "t gx gy gz ax ay az" with a header, increments per sample (the reader's increment:counts).
void write_imu_log(const ImuLog& log, std::ostream& out);

struct LogReadings {
  CalibrationReadings readings;
  StaticDetection detection;
  std::vector<std::pair<double, double>> windows_s;  // each position's data window, in log time
};

// The readings of each plan position from the log (in counts: pulses; in units: through the spec's
// pulse weights). A position whose interval is missing, too short, or measures gravity more than
// 10 deg from the plan's up is an InputError naming it.
LogReadings readings_from_log(const ImuLog& log, const CalibrationPlan& plan, const InstrumentSpec& instrument,
                              const StaticOptions& detection);

}  // namespace isu
