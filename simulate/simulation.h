#pragma once
// The Monte Carlo alignment simulation (Section 5): every run of a configuration expanded
// into scenarios (orientation x window x quantization x HF noise), each trial's data
// simulated once per scenario and given to every estimator and word length, trials in
// parallel. Each trial's random stream depends only on the seed and the trial index, so the
// result does not depend on the number of threads, and shards merge into the single run.
#include <string>
#include <vector>

#include "simulate/sim_config.h"

namespace isu {

struct SimResult {
  Method method = Method::kLevel;
  Estimator estimator = Estimator::kA;
  std::string orientation;
  Window window;
  Quantization quantization;
  int word_bits = 0;
  HfNoiseKind noise = HfNoiseKind::kGaussian;
  int step = 0, steps = 1;
  double t_end_s = 0.0;                 // end of this window's data (LF zero phase at t = 0)
  std::vector<double> per_trial_rad;    // trials [trial_begin, trial_end) of the output
  // Gyrocompass results: per trial, the east gyro's count error over this window, in quanta
  // (trial_data.h); a whole quantum is the source's "one quantum error" event.
  std::vector<double> per_trial_east_gyro_quanta;
};

struct SimOutput {
  int trials = 0;                        // the whole run's trial count
  int trial_begin = 0, trial_end = 0;    // the trials held here (a shard, or all)
  std::vector<SimResult> results;
};

// Trials [begin, end) of the configuration. threads 0: the hardware's.
SimOutput run_simulation(const SimConfig& config, int trial_begin, int trial_end, int threads);

// Shard i of n (1-based) of `trials`: a contiguous block of trial indices.
std::pair<int, int> shard_range(int trials, int shard_index, int shard_count);

struct RmsSummary {
  double rms = 0.0, ci_low = 0.0, ci_high = 0.0, mean = 0.0, max = 0.0;
};
// rms = sqrt(mean e^2); 95 % interval from the normal approximation of mean e^2
// (standard error sd(e^2)/sqrt(N)), clamped at zero.
RmsSummary summarize(const std::vector<double>& errors);

}  // namespace isu
