#pragma once
/// \file
/// The independent check of isu navigate's covariance (issue 33): a Monte Carlo of a full strapdown
/// mechanisation, aligned by the same method from its own simulated still data.
///
/// Each run draws the calibration errors from the spec's covariance (its correlations), turns them into
/// the sensors' constant errors at rest (the budget's component sensitivities), draws the instruments'
/// white noise (angle and velocity random walk), and then
/// - simulates the still data of the alignment (`NavigateOptions::budget.dt_s`, 10 min when not given)
///   sample by sample, averages it and computes the alignment exactly (the budget's nonlinear level or
///   gyrocompass equations, computed_alignment), with the autocollimator's drawn error for level
///   alignment;
/// - navigates: the attitude matrix by the exact rotation of each sample's angle increment and of the
///   navigation frame's rate (earth rate and transport rate at the computed position), the velocity in
///   north-east-down with Coriolis and gravity at the computed position, latitude and longitude on the
///   WGS-84 ellipsoid's radii, at `rate_hz`.
/// The position error is the computed latitude and longitude against the true ones, in metres.
///
/// Limits: the vertical channel left out (VerticalChannel::kNone), the initial attitude the aligned
/// one (InitialAttitude::kAligned), white noise only among the noise terms (the Markov and random-walk
/// biases would correlate the alignment's noise with the navigation's, which the covariance leaves
/// out); the white noise is drawn per `noise_block_s` and spread over its samples. Other options are an
/// InputError naming the field.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "navigate/navigation.h"

namespace isu {

/// How the Monte Carlo runs.
struct StrapdownMonteCarloOptions {
  /// Independent runs (1 to 1e5).
  int runs = 500;
  /// The mechanisation's sample rate (Hz), 1 to 10000.
  double rate_hz = 100.0;
  /// The time over which one white-noise draw is spread (s), from one sample to the output interval.
  double noise_block_s = 1.0;
  /// The seed: each run's stream depends on it and the run's index only, not on the threads.
  std::uint64_t seed = 1;
  /// Threads (0: the hardware's).
  int threads = 0;
  /// Runs, rate, block and threads in range; `why` names the field (StrapdownMonteCarloOptions.runs, ...).
  bool IsValid(std::string* why) const;
};

/// The Monte Carlo's position errors at the navigation's output times.
struct StrapdownMonteCarloResult {
  /// The output times (s), those of run_navigation for the same options.
  std::vector<double> times_s;
  /// Per time, the root mean square over the runs of the north, east and down position errors (m).
  std::vector<Eigen::Vector3d> position_rms_m;
  /// Per time, the root mean square of the horizontal position error (m).
  std::vector<double> horizontal_rms_m;
  /// The runs.
  int runs = 0;
};

/// The Monte Carlo of `navigation`'s system. Throws InputError for options outside its limits.
StrapdownMonteCarloResult run_strapdown_monte_carlo(const NavigateOptions& navigation, const StrapdownMonteCarloOptions& options);

}  // namespace isu
