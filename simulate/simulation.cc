#include "simulate/simulation.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "budget/alignment_geometry.h"
#include "models/input_error.h"
#include "simulate/estimator_bank.h"
#include "simulate/parallel_for.h"
#include "models/random_stream.h"
#include "simulate/trial_data.h"

namespace isu {

std::pair<int, int> shard_range(int trials, int shard_index, int shard_count) {
  const long long begin = (long long)trials * (shard_index - 1) / shard_count;
  const long long end = (long long)trials * shard_index / shard_count;
  return {int(begin), int(end)};
}

RmsSummary summarize(const std::vector<double>& e) {
  RmsSummary s;
  if (e.empty()) return s;
  const double n = double(e.size());
  double sum2 = 0.0, sum4 = 0.0, sum = 0.0;
  for (const double x : e) {
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    s.max = std::max(s.max, x);
  }
  const double ms = sum2 / n;
  const double var2 = e.size() > 1 ? std::max(0.0, (sum4 - n * ms * ms) / (n - 1.0)) : 0.0;
  const double se = std::sqrt(var2 / n);
  s.rms = std::sqrt(ms);
  s.mean = sum / n;
  s.ci_low = std::sqrt(std::max(0.0, ms - 1.96 * se));
  s.ci_high = std::sqrt(ms + 1.96 * se);
  return s;
}

SimOutput run_simulation(const SimConfig& config, int trial_begin, int trial_end, int threads) {
  if (std::string why; !config.IsValid(&why)) throw InputError("", why);
  if (trial_begin < 0 || trial_begin > trial_end || trial_end > config.trials)
    throw InputError("trials", "block [" + std::to_string(trial_begin) + ", " + std::to_string(trial_end) + ") of " +
                                   std::to_string(config.trials) + " trials; allowed: 0 <= begin <= end <= trials");
  if (const std::string over = simulation_over_limits(config, trial_end - trial_begin); !over.empty()) throw InputError("", over);
  SimOutput out;
  out.trials = config.trials;
  out.trial_begin = trial_begin;
  out.trial_end = trial_end;
  const int count = trial_end - trial_begin;
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min(threads, count));

  // Refuse degenerate geometry before simulating (a vertical level-alignment mirror,
  // gyrocompass at a pole), with the budget engine's messages (exit status 3).
  for (const Run& run : config.runs)
    for (const Orientation& orientation : run.orientations)
      for (const Estimator e : run.estimators)
        make_alignment_geometry(estimator_method(e),
                                orientation.T_earth_from_body, config.earth, AlignmentAids(), config.mirror1_body,
                                Vec3::UnitY());

  for (const Run& run : config.runs)
    for (const Orientation& orientation : run.orientations)
      for (const Window& window : run.windows)
        for (const Quantization& q : run.quantizations)
          for (const HfNoiseKind noise : run.noises) {
            const ScenarioSetup setup = make_scenario(config, orientation.T_earth_from_body, window, run.steps, q, noise);
            const EstimatorBank bank(setup, run.estimators);
            const std::size_t first = out.results.size();
            for (const Estimator e : run.estimators)
              for (const int bits : run.word_bits)
                for (int j = 0; j < run.steps; ++j) {
                  SimResult r;
                  r.method = estimator_method(e);
                  r.estimator = e;
                  r.orientation = orientation.name;
                  r.window = window;
                  r.quantization = q;
                  r.word_bits = bits;
                  r.noise = noise;
                  r.step = j;
                  r.steps = run.steps;
                  r.t_end_s = setup.window_end_s(j);
                  r.per_trial_rad.assign(std::size_t(count), 0.0);
                  if (r.method == Method::kGyrocompass) r.per_trial_east_gyro_quanta.assign(std::size_t(count), 0.0);
                  out.results.push_back(std::move(r));
                }
            parallel_for(count, threads, [&](int i) {
              // Each thread's trial and errors reuse their storage from trial to trial: the
              // allocations were a tenth of a trial, and contended between the threads.
              thread_local TrialData data;
              thread_local std::vector<double> errs;
              RandomStream rng(config.seed, std::uint64_t(trial_begin + i));
              simulate_trial(setup, rng, data);
              std::size_t r = first;
              for (const Estimator e : run.estimators)
                for (const int bits : run.word_bits) {
                  bank.errors(data, e, bits, config.word_rounding, errs);
                  for (int j = 0; j < run.steps; ++j, ++r) {
                    out.results[r].per_trial_rad[std::size_t(i)] = errs[std::size_t(j)];
                    if (!out.results[r].per_trial_east_gyro_quanta.empty())
                      out.results[r].per_trial_east_gyro_quanta[std::size_t(i)] = data.east_gyro_quanta[std::size_t(j)];
                  }
                }
            });
          }
  for (const auto& r : out.results)
    for (const double e : r.per_trial_rad)
      if (!std::isfinite(e))
        throw GeometryError("the simulation produced a non-finite alignment error (estimator " +
                            estimator_code(r.estimator) + ", orientation " + r.orientation +
                            "): the geometry or the estimator is degenerate for this configuration");
  return out;
}

}  // namespace isu
