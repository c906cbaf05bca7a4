#pragma once
/// \file
/// The Monte Carlo alignment simulation (Section 5): every run of a configuration expanded
/// into scenarios (orientation x window x quantization x HF noise), each trial's data
/// simulated once per scenario and given to every estimator and word length, trials in
/// parallel. Each trial's random stream depends only on the seed and the trial index, so the
/// result does not depend on the number of threads, and shards merge into the single run.
#include <string>
#include <vector>

#include "simulate/sim_config.h"

namespace isu {

/// One row of a simulation's output: a scenario, an estimator and word length, a window step, and each trial's error.
struct SimResult {
  Method method = Method::kLevel;  ///< The alignment method of the estimator.
  Estimator estimator = Estimator::kA;  ///< The estimator (Section 5.2).
  std::string orientation;  ///< The orientation's name.
  Window window;  ///< The sample window.
  Quantization quantization;  ///< The readout quantization.
  int word_bits = 0;  ///< The word length (0: double precision).
  HfNoiseKind noise = HfNoiseKind::kGaussian;  ///< The HF noise kind.
  ///@{
  /// The window step (0-based) and the run's steps.
  int step = 0, steps = 1;
  ///@}
  double t_end_s = 0.0;                 ///< end of this window's data (LF zero phase at t = 0)
  std::vector<double> per_trial_rad;    ///< trials [trial_begin, trial_end) of the output
  /// Gyrocompass results: per trial, the east gyro's count error over this window, in quanta
  /// (trial_data.h); a whole quantum is the source's "one quantum error" event.
  std::vector<double> per_trial_east_gyro_quanta;
};

/// A simulation's output: the rows, with each trial's error, for trials [trial_begin, trial_end).
struct SimOutput {
  int trials = 0;                        ///< the whole run's trial count
  ///@{
  /// the trials held here (a shard, or all)
  int trial_begin = 0, trial_end = 0;
  ///@}
  std::vector<SimResult> results;  ///< The rows, in the configuration's order.
};

/// Trials [begin, end) of the configuration. threads 0: the hardware's.
SimOutput run_simulation(const SimConfig& config, int trial_begin, int trial_end, int threads);

/// Shard i of n (1-based) of `trials`: a contiguous block of trial indices.
std::pair<int, int> shard_range(int trials, int shard_index, int shard_count);

/// The summary of one row's errors.
struct RmsSummary {
  ///@{
  /// rms, its 95 % interval, mean and largest magnitude (rad).
  double rms = 0.0, ci_low = 0.0, ci_high = 0.0, mean = 0.0, max = 0.0;
  ///@}
};
/// rms = sqrt(mean e^2); 95 % interval from the normal approximation of mean e^2
/// (standard error sd(e^2)/sqrt(N)), clamped at zero.
RmsSummary summarize(const std::vector<double>& errors);

}  // namespace isu
