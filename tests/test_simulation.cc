// The Monte Carlo alignment simulation of Section 5: its pieces against independent
// references (fine stepping, closed forms, Monte Carlo of the linear-Gaussian model), its
// determinism, and the source's qualitative findings.
#include <atomic>
#include <chrono>
#include <thread>
#include <cmath>

#include <Eigen/Eigenvalues>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/json_writer.h"

#include "budget/budget.h"
#include "models/input_error.h"
#include "models/units.h"
#include "budget/component_estimate.h"
#include "simulate/ar1_sums.h"
#include "simulate/calibration_errors.h"
#include "simulate/estimator_bank.h"
#include "simulate/gauss_markov.h"
#include "simulate/lab_motion.h"
#include "simulate/posterior_model.h"
#include "verify/published_simulation.h"
#include "simulate/simulate_json.h"
#include "simulate/parallel_for.h"
#include "simulate/simulation.h"
#include "simulate/word_length.h"

namespace isu {
namespace {

std::string preset(const std::string& name) { return std::string(ISU_SOURCE_DIR) + "/cases/simulate/" + name + ".json"; }

double rms_of(const SimOutput& out, Estimator e, double dt_s, int bits = 0, double accel_q_ft_s = -1.0, int step = 0) {
  for (const auto& r : out.results)
    if (r.estimator == e && std::abs(r.window.dt_s - dt_s) < 1e-9 && r.word_bits == bits && r.step == step &&
        (accel_q_ft_s < 0 || std::abs(r.quantization.accel_quantum_m_s / unit::kFoot - accel_q_ft_s) < 1e-12)) {
      double s = 0;
      for (double x : r.per_trial_rad) s += x * x;
      return std::sqrt(s / double(r.per_trial_rad.size())) / unit::kArcsec;
    }
  ADD_FAILURE() << "no such result";
  return 0.0;
}

TEST(GaussMarkov, ExactIntervalSamplingHasTheStationaryIntegralCovariance) {
  const GaussMarkov p{2.0, 5.0};
  const double D = 3.0;
  const GaussMarkovInterval gm(p, D);
  double var = 0, cov1 = 0;
  const int n = 200000;
  RandomStream rng(7, 0);
  double x = p.stationary_draw(rng), prev = gm.step(x, rng);
  for (int i = 0; i < n; ++i) {
    const double I = gm.step(x, rng);
    var += I * I;
    cov1 += I * prev;
    prev = I;
  }
  var /= n;
  cov1 /= n;
  EXPECT_NEAR(var / gm.integral_covariance(0), 1.0, 0.02);
  EXPECT_NEAR(cov1, gm.integral_covariance(1), 0.03 * gm.integral_covariance(0));
}

TEST(GaussMarkov, SeriesAndClosedFormAgreeWhereTheyMeet) {
  // The Taylor branch (x <= 0.1) and the closed form (x > 0.1) of the same variance.
  const GaussMarkov p{1.0, 1.0};
  const GaussMarkovInterval below(p, 0.1 * (1 - 1e-12)), above(p, 0.1 * (1 + 1e-12));
  EXPECT_NEAR(below.integral_covariance(0) / above.integral_covariance(0), 1.0, 1e-9);
  // Gyro noise: D / tau ~ 4e-3, where the closed form loses digits; the series keeps D^2 sigma^2.
  const GaussMarkov gyro{1.0, 7958.0};
  EXPECT_NEAR(GaussMarkovInterval(gyro, 30.0).integral_covariance(0) / (30.0 * 30.0), 1.0, 3e-3);
}

TEST(GaussMarkov, ExactIntervalSamplingMatchesFineStepping) {
  // An independent reference: the integral as a fine Riemann sum of the exact AR(1) sequence.
  const GaussMarkov p{1.0, 2.0};
  const double D = 4.0;
  const int fine = 400, n = 20000;
  const double h = D / fine, a = std::exp(-h / p.tau_s);
  RandomStream rng(3, 1);
  double s2 = 0;
  for (int t = 0; t < n; ++t) {
    double x = p.stationary_draw(rng), I = 0;
    for (int i = 0; i < fine; ++i) {
      I += h * x;
      x = a * x + std::sqrt(1 - a * a) * rng.normal();
    }
    s2 += I * I;
  }
  EXPECT_NEAR(s2 / n / GaussMarkovInterval(p, D).integral_covariance(0), 1.0, 0.03);
}

TEST(Ar1Runs, JumpingOverARunMatchesSteppingThroughIt) {
  const double a = 0.94, sigma = 1.5, s = sigma * std::sqrt(1 - a * a);
  const int m = 37, n = 60000;
  const Ar1Runs runs(a, sigma);
  RandomStream r1(21, 0), r2(22, 0);
  double s1 = 0, s1s = 0, x1s = 0, c1 = 0, s2 = 0, s2s = 0, x2s = 0, c2 = 0;
  for (int t = 0; t < n; ++t) {
    double x = 0.7, sum = 0;  // from a fixed start: conditional moments
    runs.run(m, x, sum, r1);
    s1 += sum; s1s += sum * sum; x1s += x * x; c1 += sum * x;
    double y = 0.7, ysum = 0;
    for (int i = 0; i < m; ++i) { ysum += y; y = a * y + s * r2.normal(); }
    s2 += ysum; s2s += ysum * ysum; x2s += y * y; c2 += ysum * y;
  }
  EXPECT_NEAR(s1 / n, s2 / n, 0.05 * std::abs(s2 / n) + 0.1);
  EXPECT_NEAR(s1s / n / (s2s / n), 1.0, 0.03);
  EXPECT_NEAR(x1s / n / (x2s / n), 1.0, 0.03);
  EXPECT_NEAR(c1 / n / (c2 / n), 1.0, 0.04);
}

TEST(TrialData, NonGaussianHfIntegralsMatchBruteForceStepping) {
  // Case I, HF noise only: the east accelerometer reads -g times the integral of the tilt about
  // north. Its mean (the replaced values' 1.6 arcsec) and variance against stepping every
  // value of the filter with the source's replacement rule.
  SimConfig c = default_sim_config();
  c.lab.motion.harmonics.clear();
  c.prior.motion.clear();
  c.sensors.gyro_noise.sigma = 0.0;
  const double D = 20.0;
  const ScenarioSetup setup = make_scenario(c, nominal_case(1, c.earth.latitude_rad).T_earth_from_body, {4, D}, 1, {0.0, 0.0},
                                            HfNoiseKind::kNonGaussian);
  double m1 = 0, v1 = 0;
  int n1 = 0;
  for (int t = 0; t < 6000; ++t) {
    RandomStream rng(4, std::uint64_t(t));
    const TrialData d = simulate_trial(setup, rng);
    for (int k = 0; k < 4; ++k) {
      const double I = -d.accel[3 * k] / c.earth.gravity_m_s2;
      m1 += I;
      v1 += I * I;
      ++n1;
    }
  }
  m1 /= n1;
  v1 = v1 / n1 - m1 * m1;
  const auto& ng = c.lab.nongaussian;
  const double h = ng.step_s, a = std::exp(-h / c.lab.hf.tau_s), sd = c.lab.hf.sigma * std::sqrt(1 - a * a);
  RandomStream rng(99, 0);
  double x = c.lab.hf.sigma * rng.normal(), m2 = 0, v2 = 0;
  const int n2 = 24000, steps = int(std::lround(D / h));
  for (int t = 0; t < n2; ++t) {
    double I = 0;
    for (int i = 0; i < steps; ++i) {
      I += h * (rng.uniform() < ng.probability ? ng.mean_rad + ng.sd_rad * rng.normal() : x);
      x = a * x + sd * rng.normal();
    }
    m2 += I;
    v2 += I * I;
  }
  m2 /= n2;
  v2 = v2 / n2 - m2 * m2;
  EXPECT_NEAR(m1 / (ng.probability * ng.mean_rad * D), 1.0, 0.05);
  EXPECT_NEAR(m1 / m2, 1.0, 0.07);
  EXPECT_NEAR(v1 / v2, 1.0, 0.06);
}

TEST(LabMotion, IntervalIntegralsAgreeWithFineTrapezoidAndSmallAngleClosedForm) {
  LabMotion m;
  m.harmonics.push_back({1.0 * unit::kArcmin, 2 * unit::kPi / 3600.0, 0.3, Vec3(0, std::sqrt(0.5), std::sqrt(0.5))});
  const double a = -250.0, b = 350.0;
  const IntervalMotionIntegrals I = integrate_interval(m, a, b);
  Mat3 trap = Mat3::Zero();
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    const double t = a + (b - a) * i / n;
    trap += (i == 0 || i == n ? 0.5 : 1.0) * (b - a) / n * m.level_to_earth(t).transpose();
  }
  EXPECT_LT((I.RLt - trap).cwiseAbs().maxCoeff(), 1e-9);
  // Small angle: int R^t dt = (b - a) I - [int phi dt]x + O(phi^2).
  const auto& h = m.harmonics[0];
  const double int_theta = h.amplitude_rad / h.omega_rad_s * (std::cos(h.omega_rad_s * a + h.phase_rad) - std::cos(h.omega_rad_s * b + h.phase_rad));
  const Vec3 g(1, 0, 0);
  const Vec3 expected = (b - a) * g - (int_theta * h.axis_earth).cross(g);
  EXPECT_LT((I.RLt * g - expected).norm(), 1e-6 * (b - a) * 1e-1);
}

TEST(WordLength, TruncationAndRoundingKeepTheirBounds) {
  const double range = 16.0;
  for (const int bits : {15, 24, 27}) {
    const double lsb = std::ldexp(range, 1 - bits);
    for (const double x : {9.80665, -3.3e-4, 1.234567e-3, -12.5}) {
      const double t = reduce_to_word(x, range, bits, WordRounding::kTruncate);
      const double r = reduce_to_word(x, range, bits, WordRounding::kRound);
      EXPECT_LE(std::abs(t), std::abs(x));  // toward zero
      EXPECT_LT(std::abs(x - t), lsb);
      EXPECT_LE(std::abs(x - r), 0.5 * lsb);
    }
  }
  EXPECT_EQ(power_of_two_range(9.9), 16.0);
  EXPECT_EQ(power_of_two_range(0.5), 0.5);
}

// A small configuration for the property tests.
SimConfig quick_config(const std::string& name, int trials) {
  SimConfig c = load_sim_config(preset(name));
  c.trials = trials;
  return c;
}

TEST(PosteriorModel, PosteriorMeanHasThePredictedErrorCovarianceAndIsOptimal) {
  // Monte Carlo of the linear-Gaussian model itself (e ~ prior, X = H e + n): the error of
  // y = M X + b has covariance C (P - G H P) C^t, and any other M does worse.
  SimConfig c = default_sim_config();
  c.prior.motion = {{40 * unit::kArcsec, 2 * unit::kPi / 1800.0, 0.3, Vec3(0, 0.6, 0.8)}};
  const Window w{4, 60.0};
  const Quantization q{1.27e-2 * unit::kFoot, 1.22e-4};
  const PosteriorModel model(c, nominal_case(2, c.earth.latitude_rad).T_earth_from_body, w, q);
  const Eigen::MatrixXd H = model.H(MeasurementSet::kAccel), R = model.R(MeasurementSet::kAccel);
  const Eigen::MatrixXd Cm = model.C(Target::kInstantaneous, false), P = model.prior_covariance();
  const LinearEstimate est = model.posterior_mean(MeasurementSet::kAccel, Target::kInstantaneous, false);
  const Eigen::MatrixXd S = H * P * H.transpose() + R;
  const Eigen::MatrixXd predicted = Cm * (P - P * H.transpose() * S.ldlt().solve(H * P)) * Cm.transpose();
  // P is only semidefinite (the static part has rank 3 + magnitudes; the pure-harmonic
  // noise blocks vanish), so sample through its symmetric square root.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P);
  const Eigen::MatrixXd Lp = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  const Eigen::LLT<Eigen::MatrixXd> Lr(R);
  RandomStream rng(11, 0);
  Eigen::MatrixXd mse = Eigen::MatrixXd::Zero(3, 3);
  double worse = 0.0;
  const Eigen::MatrixXd M2 = est.M * 1.05;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd z1(P.rows()), z2(R.rows());
    for (auto& v : z1) v = rng.normal();
    for (auto& v : z2) v = rng.normal();
    const Eigen::VectorXd e = model.prior_mean() + Lp * z1;
    const Eigen::VectorXd X = H * e + Eigen::MatrixXd(Lr.matrixL()) * z2;
    const Eigen::VectorXd err = est.M * X + est.b - Cm * e;
    mse += err * err.transpose() / n;
    worse += (M2 * X + est.b - Cm * e).squaredNorm() / n;
  }
  EXPECT_NEAR(mse.trace() / predicted.trace(), 1.0, 0.04);
  EXPECT_GT(worse, mse.trace());
}

TEST(Simulation, WithoutNoiseThePosteriorMeansRecoverTheMovingTruth) {
  // The estimators' linear model against the exact simulated data: with no noise and no
  // quantization, and a prior that knows the harmonic (not its phase), C predicts the
  // moving frame to first order in the 1 arcmin tilt, while the simple average cannot.
  SimConfig c = quick_config("table5-1", 5);
  c.lab.hf.sigma = 0.0;
  c.sensors.gyro_noise.sigma = 0.0;
  c.runs[0].quantizations = {{0.0, 0.0}};
  c.runs[0].windows = {{5, 120.0}};
  c.runs[0].estimators = {Estimator::kA, Estimator::kC, Estimator::kD, Estimator::kE, Estimator::kCD};
  for (int cs : {1, 2}) {
    c.runs[0].orientations = {nominal_case(cs, c.earth.latitude_rad)};
    const SimOutput out = run_simulation(c, 0, c.trials, 1);
    EXPECT_GT(rms_of(out, Estimator::kA, 120.0), 25.0);
    EXPECT_LT(rms_of(out, Estimator::kC, 120.0), 0.05) << cs;
    EXPECT_GT(rms_of(out, Estimator::kD, 120.0), 25.0);
    // Instantaneous g with the average earth rate: better than D, but the averaged earth
    // rate still lags the moving frame (the source: it is not reduced as much as level).
    EXPECT_LT(rms_of(out, Estimator::kCD, 120.0), 0.9 * rms_of(out, Estimator::kD, 120.0)) << cs;
  }
}

TEST(Simulation, CalibrationErrorsAloneGiveTheBudgetEnginesOneSigma) {
  // Two engines, one question: with only the Chart 6-10 calibration errors (no motion, noise or
  // quantization), the Monte Carlo rms of the simple averages is the budget's one-sigma total
  // rotation, J Sigma J^t (level 3.5 arcsec, gyrocompass 3500 arcsec).
  SimConfig c = quick_config("table5-1", 3000);
  c.lab.motion.harmonics.clear();
  c.prior.motion.clear();
  c.lab.hf.sigma = 0.0;
  c.sensors.gyro_noise.sigma = 0.0;
  c.sensors.calibration_errors = default_instrument_spec();
  c.runs[0].quantizations = {{0.0, 0.0}};
  c.runs[0].windows = {{1, 60.0}};
  c.runs[0].estimators = {Estimator::kA, Estimator::kD};
  BudgetRequest request;
  for (int cs : {1, 2}) {
    const Orientation o = nominal_case(cs, c.earth.latitude_rad);
    c.runs[0].orientations = {o};
    const SimOutput out = run_simulation(c, 0, c.trials, 2);
    const double level = run_budget_case(request, o, Method::kLevel).one_sigma.total / unit::kArcsec;
    const double gyro = run_budget_case(request, o, Method::kGyrocompass).one_sigma.total / unit::kArcsec;
    EXPECT_NEAR(rms_of(out, Estimator::kA, 60.0), level, 0.05 * level) << cs;
    EXPECT_NEAR(rms_of(out, Estimator::kD, 60.0), gyro, 0.05 * gyro) << cs;
  }
}

TEST(Simulation, DegenerateGeometryIsRefusedBeforeSimulating) {
  SimConfig c = quick_config("table5-1", 2);
  c.earth.latitude_rad = 90.0 * unit::kDeg;  // gyrocompass at the pole
  c.runs[0].orientations = {nominal_case(1, c.earth.latitude_rad)};
  EXPECT_THROW(run_simulation(c, 0, c.trials, 1), GeometryError);
  SimConfig v = quick_config("table5-1", 2);
  v.mirror1_body = Vec3::UnitZ();  // case 1: B3 is up, a vertical mirror gives no azimuth
  v.runs[0].orientations = {nominal_case(1, v.earth.latitude_rad)};
  EXPECT_THROW(run_simulation(v, 0, v.trials, 1), GeometryError);
}

TEST(Simulation, SimpleAverageErrorIsTheLfPredictionErrorClosedForm) {
  // Case I, data centred on the LF zero phase: the level error of the simple average is the
  // tilt at the prediction time, A sin(w (K dt / 2 + 1 s)) (the average tilt is zero).
  SimConfig c = quick_config("table5-1", 20);
  const SimOutput out = run_simulation(c, 0, c.trials, 2);
  const double A = 60.0, w = 2 * unit::kPi / 3600.0;
  for (const double dt : {600.0, 120.0, 300.0}) {
    const double T = dt == 600.0 ? 600.0 : 5 * dt;
    const double expected = A * std::sin(w * (T / 2 + 1.0));
    for (const auto& r : out.results)
      if (r.estimator == Estimator::kA && r.orientation == "case1" && r.window.dt_s == dt) {
        double s = 0;
        for (double x : r.per_trial_rad) s += x * x;
        EXPECT_NEAR(std::sqrt(s / double(r.per_trial_rad.size())) / unit::kArcsec, expected, 0.1) << dt;
      }
  }
}

// The streamed text is the tree's compact dump, byte for byte, with and without every trial's
// error, for two presets (fig5-13 has the east gyro's count errors too); a NaN in a trial's error is refused with its pointer.
TEST(Simulation, TheStreamedTextIsTheTreesDump) {
  for (const char* name : {"fig5-13", "table5-2"}) {
    SimConfig c = quick_config(name, 7);
    const SimOutput out = run_simulation(c, 0, 7, 1);
    bool east = false;
    for (const auto& r : out.results) east = east || !r.per_trial_east_gyro_quanta.empty();
    if (std::string(name) == "fig5-13") {
      EXPECT_TRUE(east);
    }
    for (bool per_trial : {true, false}) {
      const std::string text = simulation_json_text(simulation_summary_json(c, name, out, "", per_trial), out);
      EXPECT_TRUE(text == simulation_to_json(c, name, out, "", per_trial).dump()) << name << " per_trial " << per_trial;
      EXPECT_EQ(nlohmann::json::parse(text)["results"][0].contains("per_trial_arcsec"), per_trial);
    }
    SimOutput bad = out;
    bad.results[1].per_trial_rad[3] = std::nan("");
    try {
      simulation_json_text(simulation_summary_json(c, name, bad, "", true), bad);
      ADD_FAILURE() << "a NaN was written";
    } catch (const std::runtime_error& e) {
      // The summaries come before the per-trial array in key order: the first non-finite number is
      // the rms the NaN makes; require_finite on the tree names the same.
      std::string where;
      ASSERT_TRUE(find_non_finite(simulation_to_json(c, name, bad, "", true), where));
      EXPECT_EQ(std::string(e.what()), "refusing to write a non-finite number at " + where);
      EXPECT_NE(where.find("/results/1/"), std::string::npos) << where;
    }
  }
}

TEST(Simulation, ResultsDoNotDependOnThreadsAndShardsMergeIntoTheSingleRun) {
  SimConfig c = quick_config("table5-2", 12);
  const auto one = simulation_to_json(c, "table5-2", run_simulation(c, 0, 12, 1), "");
  const auto two = simulation_to_json(c, "table5-2", run_simulation(c, 0, 12, 2), "");
  EXPECT_EQ(one, two);
  std::vector<nlohmann::json> parts;
  std::vector<std::string> names;
  for (int i = 3; i >= 1; --i) {  // out of order on purpose
    const auto [b, e] = shard_range(12, i, 3);
    parts.push_back(simulation_to_json(c, "table5-2", run_simulation(c, b, e, 2), std::to_string(i) + "/3"));
    names.push_back("shard" + std::to_string(i));
  }
  EXPECT_EQ(merge_simulations(parts, names), one);
  parts.pop_back();
  EXPECT_THROW(merge_simulations(parts, {"a", "b"}), InputError);
}

TEST(Simulation, FirstIterativeWindowIsTheNonIterativeEstimate) {
  SimConfig c = quick_config("fig5-6", 3);
  const SimOutput out = run_simulation(c, 0, c.trials, 1);
  std::vector<double> C, Cit, Cas2, Cas;
  for (const auto& r : out.results) {
    if (r.step != 0) continue;
    if (r.estimator == Estimator::kC) C = r.per_trial_rad;
    if (r.estimator == Estimator::kCIterative) Cit = r.per_trial_rad;
    if (r.estimator == Estimator::kCAsymptotic) Cas = r.per_trial_rad;
  }
  ASSERT_EQ(C.size(), 3u);
  for (std::size_t i = 0; i < C.size(); ++i) {
    EXPECT_NEAR(Cit[i], C[i], 1e-9 * unit::kArcsec);
    EXPECT_NEAR(Cas[i], C[i], 1e-9 * unit::kArcsec);
  }
  // Later windows use the carried posterior: the iterative estimate beats the simple average.
  EXPECT_LT(rms_of(out, Estimator::kCIterative, 30.0, 0, -1, 10), rms_of(out, Estimator::kA, 30.0, 0, -1, 10));
}

TEST(Findings, InstantaneousEstimateBeatsSimpleAverageForDtOfThirtySecondsAndMore) {
  SimConfig c = quick_config("table5-3", 40);
  const SimOutput out = run_simulation(c, 0, c.trials, 2);
  for (const double dt : {30.0, 300.0})
    for (const double q : {1.27e-3, 1.27e-2})
      EXPECT_LT(rms_of(out, Estimator::kC, dt, 0, q), 0.5 * rms_of(out, Estimator::kA, dt, 0, q)) << dt << " " << q;
}

TEST(Findings, GyrocompassErrorIsDominatedByEastGyroQuantization) {
  // Case II: every gyro reads earth rate; its quantization sets the azimuth. Without gyro
  // quantization the gyrocompass error falls to the level error.
  // Each sample rounded alone (the source's description of LABSIM). With pulse counters of a
  // random phase (the presets' mode) the quantization part is smaller at this window: see
  // GyrocompassQuantizationWithPulseCounters.
  SimConfig c = quick_config("table5-1", 60);
  c.sensors.quantization_mode = QuantizationMode::kPerInterval;
  c.runs[0].orientations = {nominal_case(2, c.earth.latitude_rad)};
  c.runs[0].windows = {{5, 300.0}};
  c.runs[0].estimators = {Estimator::kA, Estimator::kD};
  const double with_q = rms_of(run_simulation(c, 0, c.trials, 2), Estimator::kD, 300.0);
  const double level = rms_of(run_simulation(c, 0, c.trials, 2), Estimator::kA, 300.0);
  c.runs[0].quantizations = {{1.27e-2 * unit::kFoot, 0.0}};
  const double without_q = rms_of(run_simulation(c, 0, c.trials, 2), Estimator::kD, 300.0, 0, 1.27e-2);
  EXPECT_GT(with_q, 2.0 * level);
  // Without gyro quantization what is left is the level error and the gyro noise, by the
  // textbook closed form: azimuth error = east gyro error / (Omega cos(latitude)), with the
  // east gyro error the rms of the noise averaged over the window.
  const double T = 1500.0;
  const double east_error = std::sqrt(GaussMarkovInterval(c.sensors.gyro_noise, T).integral_covariance(0)) / T;
  const double azimuth = east_error / (c.earth.earth_rate_rad_s * std::cos(c.earth.latitude_rad)) / unit::kArcsec;
  EXPECT_NEAR(without_q, std::hypot(level, azimuth), 0.15 * std::hypot(level, azimuth));
  EXPECT_LT(without_q, 0.7 * with_q);
  // Closed form: azimuth error ~ east gyro error / (Omega cos(latitude) T): one quantum
  // over the 1500 s window is 325 arcsec, so the rms lies below it.
  const double one_quantum = 1.22e-4 / (1500.0 * c.earth.earth_rate_rad_s * std::cos(c.earth.latitude_rad)) / unit::kArcsec;
  EXPECT_LT(with_q, one_quantum);
}

TEST(Findings, GyrocompassQuantizationWithPulseCounters) {
  // Case II, K = 5, dt = 5 min, counters of a random phase: the gyrocompass error is still more
  // than twice the level error and below one quantum's azimuth (325 arcsec); the gyro quantum
  // adds about as much as the level error and the gyro noise together (measured: 171 with it,
  // 122 without, over 60 trials).
  SimConfig c = quick_config("table5-1", 60);
  ASSERT_EQ(c.sensors.quantization_mode, QuantizationMode::kCounter);
  c.runs[0].orientations = {nominal_case(2, c.earth.latitude_rad)};
  c.runs[0].windows = {{5, 300.0}};
  c.runs[0].estimators = {Estimator::kA, Estimator::kD};
  const SimOutput out = run_simulation(c, 0, c.trials, 2);
  const double with_q = rms_of(out, Estimator::kD, 300.0), level = rms_of(out, Estimator::kA, 300.0);
  c.runs[0].quantizations = {{1.27e-2 * unit::kFoot, 0.0}};
  const double without_q = rms_of(run_simulation(c, 0, c.trials, 2), Estimator::kD, 300.0, 0, 1.27e-2);
  EXPECT_GT(with_q, 2.0 * level);
  EXPECT_GT(with_q * with_q - without_q * without_q, 0.5 * without_q * without_q);
  const double one_quantum = 1.22e-4 / (1500.0 * c.earth.earth_rate_rad_s * std::cos(c.earth.latitude_rad)) / unit::kArcsec;
  EXPECT_LT(with_q, one_quantum);
}

TEST(Findings, FifteenBitWordsDegradeAndTwentyFourAndTwentySevenDoNot) {
  SimConfig c = quick_config("table5-4", 40);
  c.runs[0].word_bits = {0, 27, 24, 15};
  const SimOutput out = run_simulation(c, 0, c.trials, 2);
  const double free = rms_of(out, Estimator::kC, 30.0, 0);
  // C extrapolates, so it magnifies the last bits a little (the source: 3.2 at 27 bits, 3.5 at 24).
  EXPECT_NEAR(rms_of(out, Estimator::kC, 30.0, 27), free, 0.1 * free);
  EXPECT_NEAR(rms_of(out, Estimator::kC, 30.0, 24), free, 0.2 * free);
  EXPECT_GT(rms_of(out, Estimator::kC, 30.0, 15), 3.0 * free);
  // Rounding instead of truncation does no worse.
  c.word_rounding = WordRounding::kRound;
  EXPECT_LE(rms_of(run_simulation(c, 0, c.trials, 2), Estimator::kC, 30.0, 15), rms_of(out, Estimator::kC, 30.0, 15) + 1e-9);
}

TEST(Findings, InstantaneousEstimateIsInsensitiveToTheNoiseDistribution) {
  SimConfig g = quick_config("table5-1", 30), ng = quick_config("table5-2", 30);
  const double cg = rms_of(run_simulation(g, 0, g.trials, 2), Estimator::kC, 300.0);
  const double cng = rms_of(run_simulation(ng, 0, ng.trials, 2), Estimator::kC, 300.0);
  EXPECT_LT(std::abs(cg - cng), 0.5 * std::max(cg, cng) + 0.5);
}

TEST(Verification, TenTrialRangeCoversItsOwnGroups) {
  std::vector<double> e;
  RandomStream rng(5, 0);
  for (int i = 0; i < 2000; ++i) e.push_back(std::abs(rng.normal()));
  const auto [lo, hi] = resampled_rms_range(e, 10, 0.99, kVerifyGroups);
  EXPECT_LT(lo, 1.0);
  EXPECT_GT(hi, 1.0);
  // A 10-sample rms of |N(0,1)|: its 99 % range is roughly [0.5, 1.5].
  EXPECT_GT(lo, 0.35);
  EXPECT_LT(hi, 1.7);
}

TEST(Summary, RmsAndItsIntervalOnAKnownDistribution) {
  std::vector<double> e;
  RandomStream rng(9, 0);
  for (int i = 0; i < 40000; ++i) e.push_back(2.0 * rng.normal());
  const RmsSummary s = summarize(e);
  EXPECT_NEAR(s.rms, 2.0, 0.03);
  EXPECT_LT(s.ci_low, s.rms);
  EXPECT_GT(s.ci_high, s.rms);
  EXPECT_LT(s.ci_low, 2.0 + 0.03);
  EXPECT_GT(s.ci_high, 2.0 - 0.03);
}

TEST(CalibrationErrors, TheExactJacobianAgreesWithCentralDifferencesOfThePreprocessing) {
  // The simulation's calibration-error Jacobian is the budget engine's autodiff sensitivity; an
  // independent reference is the central difference of the nonlinear Chart 6-1 preprocessing.
  const InstrumentSpec spec = default_instrument_spec();
  const Earth earth = Earth::source_default();
  for (int c = 1; c <= 4; ++c) {
    const Mat3 T0 = nominal_case(c, earth.latitude_rad).T_earth_from_body;
    const auto J = component_error_jacobian(spec, T0, earth);
    const Vec3 a = T0.transpose() * earth.gravity_earth(), w = T0.transpose() * earth.earth_rate_earth();
    const TrueReadouts truth = true_readouts(spec, a, w);
    const Eigen::VectorXd zero_readout = Eigen::VectorXd::Zero(6);
    Eigen::Matrix<double, 6, 1> scale;
    scale << Vec3::Constant(earth.gravity_m_s2), Vec3::Constant(earth.earth_rate_rad_s);
    for (int k = 0; k < kCoefficientCount; ++k) {
      const double h = std::max(1e-9, 1e-3 * spec.one_sigma[k]);
      Eigen::VectorXd plus = Eigen::VectorXd::Zero(kCoefficientCount), minus = plus;
      plus[k] = h;
      minus[k] = -h;
      const Eigen::Matrix<double, 6, 1> fd =
          ((component_errors_from_calibration<double>(spec, truth, a, w, earth, plus, zero_readout) -
            component_errors_from_calibration<double>(spec, truth, a, w, earth, minus, zero_readout)) / (2 * h))
              .cwiseProduct(scale);
      for (int r = 0; r < 6; ++r)
        EXPECT_NEAR(J(r, k), fd[r], 1e-6 * std::max(1.0, std::abs(fd[r])) * (r < 3 ? earth.gravity_m_s2 : earth.earth_rate_rad_s))
            << "case " << c << ", coefficient " << coefficient_name(k) << ", row " << r;
    }
  }
}

TEST(ParallelFor, EveryIndexRunsOnceOnAnyThreadCount) {
  for (int threads : {1, 2, 7}) {
    std::vector<std::atomic<int>> hits(1000);
    parallel_for(1000, threads, [&](int i) { hits[std::size_t(i)]++; });
    for (const auto& h : hits) EXPECT_EQ(h.load(), 1) << threads << " threads";
  }
}

TEST(ParallelFor, ConcurrentAndNestedCallsShareTheWorkersWithoutWaitingForEachOther) {
  // Three callers at once (the report runs the verification beside the plan designs), each body
  // calling parallel_for again: a nested call runs on its worker, and every index runs once.
  std::vector<std::atomic<int>> hits(3 * 200 * 10);
  std::vector<std::thread> callers;
  for (int c = 0; c < 3; ++c)
    callers.emplace_back([&, c] {
      parallel_for(200, 2, [&](int i) { parallel_for(10, 3, [&](int k) { hits[std::size_t((c * 200 + i) * 10 + k)]++; }); });
    });
  for (auto& t : callers) t.join();
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
}

TEST(ParallelFor, AnExceptionInAWorkerThreadReachesTheCaller) {
  // Index 1 fails on whichever thread takes it: a worker's exception must not end the process.
  for (int threads : {1, 2, 4}) {
    std::atomic<int> done{0};
    try {
      parallel_for(100000, threads, [&](int i) {
        if (i == 1) throw InputError("trial", "index 1 failed");
        // Each other index takes 20 us, so that running them all (2 s a thread) is far slower than
        // throwing and catching, even in the sanitizer build: the check below does not hang on a race.
        std::this_thread::sleep_for(std::chrono::microseconds(20));
        ++done;
      });
      ADD_FAILURE() << "no exception reached the caller";
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(), "trial: index 1 failed");
    }
    EXPECT_LT(done.load(), 100000 - 1) << "the others did not stop taking indices";
  }
}

}  // namespace
}  // namespace isu
