// The pulse counter with a random phase (simulate/pulse_counter.h) on its own, then in the
// simulation: the one-quantum east-gyro events of Section 5.3.2, and E against D (a
// generalized-least-squares estimate of what the simple average estimates can do no worse).
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

#include <gtest/gtest.h>

#include "models/orientation.h"
#include "models/random_stream.h"
#include "models/units.h"
#include "simulate/posterior_model.h"
#include "simulate/pulse_counter.h"
#include "simulate/simulation.h"
#include "simulate/trial_data.h"

namespace isu {
namespace {

// Kolmogorov-Smirnov distance of a sample from the uniform distribution on [0, 1).
double ks_uniform(std::vector<double> u) {
  std::sort(u.begin(), u.end());
  const double n = double(u.size());
  double d = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) d = std::max({d, std::abs(double(i + 1) / n - u[i]), std::abs(u[i] - double(i) / n)});
  return d;
}

TEST(PulseCounter, TheCountErrorIsTheChangeOfAResidualUniformOverOneQuantum) {
  // Inputs of every size against the quantum, positive and negative; the initial residual
  // uniform. After any number of samples the residual is still uniform over one quantum, and
  // the counted total is the true total plus (initial - final residual): within a quantum.
  const double q = 1.22e-4;
  RandomStream rng(3, 0);
  for (const double per_sample : {0.013 * q, 0.37 * q, -0.81 * q, 4.6 * q}) {
    std::vector<double> residual_in_quanta;
    const int n = 4000;
    for (int trial = 0; trial < n; ++trial) {
      const double r0 = q * rng.uniform();
      PulseCounter counter(q, r0);
      double counted = 0.0, truth = 0.0;
      for (int k = 0; k < 7; ++k) {
        const double x = per_sample * (1.0 + 0.2 * rng.normal());
        truth += x;
        const double c = counter.count(x);
        EXPECT_NEAR(c / q, std::round(c / q), 1e-9);  // whole pulses
        counted += c;
      }
      ASSERT_GE(counter.residual(), 0.0);
      ASSERT_LT(counter.residual(), q);
      EXPECT_NEAR(counted - truth, r0 - counter.residual(), 1e-12 * q);
      residual_in_quanta.push_back(counter.residual() / q);
    }
    // KS critical value at 99.9 %: 1.95 / sqrt(n).
    EXPECT_LT(ks_uniform(residual_in_quanta), 1.95 / std::sqrt(double(n))) << per_sample / q;
  }
}

TEST(PulseCounter, TheLongRunMeanOfTheCountedRateIsTheTrueRate) {
  // A rate of a tenth of a quantum per sample: rounding each sample alone reads zero for ever;
  // the counter reads one pulse about every tenth sample, so its mean rate is the true rate
  // to within one quantum over the whole span.
  const double q = 1.0, rate = 0.1 * q;
  const int samples = 100000;
  PulseCounter counter(q, 0.5 * q);
  double counted = 0.0, rounded = 0.0;
  for (int k = 0; k < samples; ++k) {
    counted += counter.count(rate);
    rounded += q * std::round(rate / q);
  }
  EXPECT_NEAR(counted / samples, rate, q / samples);
  EXPECT_EQ(rounded, 0.0);
  // Over trials with a random phase the count of a single sample is unbiased as well: one
  // pulse with probability rate / q.
  RandomStream rng(5, 0);
  double mean = 0.0;
  const int trials = 40000;
  for (int t = 0; t < trials; ++t) mean += PulseCounter(q, q * rng.uniform()).count(rate) / trials;
  EXPECT_NEAR(mean, rate, 4.0 * std::sqrt(rate * (1.0 - rate) / trials));
}

TEST(PulseCounter, NoQuantumPassesTheInputThrough) {
  PulseCounter counter(0.0, 0.0);
  EXPECT_EQ(counter.count(1.234e-7), 1.234e-7);
}

SimConfig table5_3_config(int trials, QuantizationMode mode) {
  SimConfig c = load_sim_config(std::string(ISU_SOURCE_DIR) + "/cases/simulate/table5-3.json");
  c.trials = trials;
  c.sensors.quantization_mode = mode;
  c.runs[0].estimators = {Estimator::kD};
  c.runs[0].windows = {{5, 30.0}};
  c.runs[0].quantizations = {{1.27e-2 * unit::kFoot, 1.22e-4}};
  return c;
}

TEST(PulseCounterInTheSimulation, TheEastGyroReadsOneQuantumInAFewTrialsAndIsUnbiased) {
  // Case I, K = 5, dt = 30 s, the nominal gyro quantum: the east gyro's input over the window
  // is a small fraction of a quantum. Rounded sample by sample it always reads zero; a counter
  // of random phase reads one whole quantum in a few trials, and on average the true input.
  const int trials = 20000;
  const SimOutput counter = run_simulation(table5_3_config(trials, QuantizationMode::kCounter), 0, trials, 2);
  const SimOutput rounded = run_simulation(table5_3_config(trials, QuantizationMode::kPerInterval), 0, trials, 2);
  ASSERT_EQ(counter.results.size(), 1u);
  const auto& east_counter = counter.results[0].per_trial_east_gyro_quanta;
  const auto& east_rounded = rounded.results[0].per_trial_east_gyro_quanta;
  ASSERT_EQ(east_counter.size(), std::size_t(trials));
  // The trials' inputs are the same in both modes (common random numbers). Rounded sample by
  // sample, each interval's small input reads zero, so the error is minus the input.
  int events = 0, rounded_events = 0;
  double p = 0.0, error_times_input = 0.0, input_squared = 0.0;
  for (int i = 0; i < trials; ++i) {
    const double c = east_counter[std::size_t(i)], input = -east_rounded[std::size_t(i)];
    EXPECT_LT(std::abs(c), 1.0 + 1e-9);
    events += std::abs(c) >= 0.5;
    rounded_events += std::abs(input) >= 0.5;
    p += std::abs(input) / trials;
    error_times_input += c * input;
    input_squared += input * input;
  }
  EXPECT_EQ(rounded_events, 0);
  // An event (one quantum) has probability |input| / quantum.
  EXPECT_GT(p, 0.005);
  EXPECT_LT(p, 0.2);
  EXPECT_NEAR(double(events) / trials, p, 4.0 * std::sqrt(p * (1.0 - p) / trials));
  // Unbiased given the input: the counter's error does not follow the input (regression slope
  // near 0), where the rounded error is exactly minus it (slope -1). The slope's standard
  // error: sqrt(sum x^2 var(e | x)) / sum x^2, with var(e | x) <= |x|.
  double se = 0.0;
  for (int i = 0; i < trials; ++i) {
    const double x = east_rounded[std::size_t(i)];
    se += x * x * std::abs(x);
  }
  se = std::sqrt(se) / input_squared;
  EXPECT_NEAR(error_times_input / input_squared, 0.0, 4.0 * se);
  EXPECT_LT(4.0 * se, 0.5);
  // The events carry the error: a trial with one is far worse than any trial without one
  // (one quantum over 150 s is about 3300 arcsec of azimuth, the level error about 8).
  double worst_without = 0.0, best_with = 1e9;
  for (int i = 0; i < trials; ++i) {
    const double e = counter.results[0].per_trial_rad[std::size_t(i)] / unit::kArcsec;
    if (std::abs(east_counter[std::size_t(i)]) >= 0.5) best_with = std::min(best_with, e);
    else worst_without = std::max(worst_without, e);
  }
  EXPECT_GT(best_with, 10.0 * worst_without);
}

TEST(EAgainstD, TheModelsGeneralizedLeastSquaresEstimateIsNoWorseThanTheSimpleAverage) {
  // E is the posterior mean of the window averages of g and w from accelerometers and gyros;
  // D, the simple average, is a linear unbiased estimate of the same quantity (A H = C). Its
  // error is A n with covariance A R A^t; E's is C (P - P H^t S^-1 H P) C^t, never larger.
  SimConfig c = load_sim_config(std::string(ISU_SOURCE_DIR) + "/cases/simulate/table5-1.json");
  for (const int case_number : {1, 2})
    for (const Window w : {Window{1, 600.0}, Window{5, 300.0}}) {
      const Quantization q{1.27e-2 * unit::kFoot, 1.22e-4};
      const PosteriorModel model(c, nominal_case(case_number, c.earth.latitude_rad).T_earth_from_body, w, q);
      const Eigen::MatrixXd H = model.H(MeasurementSet::kAccelAndGyro), R = model.R(MeasurementSet::kAccelAndGyro);
      const Eigen::MatrixXd C = model.C(Target::kAverage, true), P = model.prior_covariance();
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6 * w.K);
      for (int b = 0; b < 2; ++b)
        for (int k = 0; k < w.K; ++k) A.block<3, 3>(3 * b, 3 * w.K * b + 3 * k) = Eigen::Matrix3d::Identity() / (w.K * w.dt_s);
      EXPECT_LT((A * H - C).norm(), 1e-9 * C.norm()) << "D is unbiased for E's target";
      const Eigen::MatrixXd S = H * P * H.transpose() + R;
      const Eigen::MatrixXd posterior = C * (P - P * H.transpose() * S.ldlt().solve(H * P)) * C.transpose();
      const Eigen::MatrixXd average = A * R * A.transpose();
      // Compare in whitened units (accelerometer rows are m/s^2, gyro rows rad/s).
      const Eigen::VectorXd scale = average.diagonal().cwiseSqrt().cwiseInverse();
      const Eigen::MatrixXd difference = scale.asDiagonal() * (average - posterior) * scale.asDiagonal();
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (difference + difference.transpose()));
      EXPECT_GT(es.eigenvalues().minCoeff(), -1e-9) << "case " << case_number << " K " << w.K;
    }
}

TEST(EAgainstD, InTheSimulationEIsBelowD) {
  // The same in the simulated laboratory, scored as the source scores it (the rotation error at
  // the prediction time): with pulse counters of a random phase, case II, K = 5, dt = 5 min.
  SimConfig c = load_sim_config(std::string(ISU_SOURCE_DIR) + "/cases/simulate/table5-1.json");
  c.trials = 400;
  c.runs[0].estimators = {Estimator::kD, Estimator::kE};
  c.runs[0].orientations = {nominal_case(2, c.earth.latitude_rad)};
  c.runs[0].windows = {{5, 300.0}};
  ASSERT_EQ(c.sensors.quantization_mode, QuantizationMode::kCounter);
  const SimOutput out = run_simulation(c, 0, c.trials, 2);
  ASSERT_EQ(out.results.size(), 2u);
  auto rms = [](const std::vector<double>& e) {
    double s = 0.0;
    for (const double x : e) s += x * x;
    return std::sqrt(s / double(e.size()));
  };
  EXPECT_LT(rms(out.results[1].per_trial_rad), rms(out.results[0].per_trial_rad));
}

}  // namespace
}  // namespace isu
