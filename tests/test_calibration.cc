// The calibration path: plan -> readings -> Ceres solve -> constants and covariance -> budget.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "budget/budget.h"
#include "calibration/calibration_simulation.h"
#include "calibration/calibration_solve.h"
#include "calibration/plan_information.h"
#include "calibration/reduced_equations.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/test_table.h"
#include "models/units.h"

namespace isu {
namespace {

std::string plan_path(const char* name) { return std::string(ISU_SOURCE_DIR) + "/cases/plans/" + name; }

CalibrationReadings simulate(const char* plan, NoiseModel noise, bool quantization, std::uint64_t seed,
                             const Eigen::VectorXd& truth = example_truth()) {
  SimulationOptions o;
  o.noise = noise;
  o.quantization = quantization;
  o.seed = seed;
  return simulate_readings(load_calibration_plan(plan_path(plan)), default_instrument_spec(), truth, o);
}

TEST(TestTable, KinematicsMatchTheirDefinition) {
  const Mat3 mount = Mat3::Identity();
  TableAngles a;
  a.rotary_rad = 0.3;
  // Turning the rotary axis with the trunnion at zero turns the body about up.
  EXPECT_LT((table_orientation(a, mount) - rotation_about(Vec3::UnitX(), 0.3)).norm(), 1e-15);
  a.trunnion_rad = 0.5;
  a.outer_rad = 0.2;
  a.inner_rad = -0.4;
  const Mat3 T = table_orientation(a, mount);
  EXPECT_LT((T * T.transpose() - Mat3::Identity()).norm(), 1e-14);
  // The rotary axis: up tilted by the trunnion about north, in body components.
  const Vec3 r_earth = rotation_about(Vec3::UnitZ(), 0.5) * Vec3::UnitX();
  EXPECT_LT((T * rotary_axis_body(a, mount) - r_earth).norm(), 1e-14);
}

// To round-off of the solve: the worst-conditioned coefficient (Q_IS, seen only through the
// product of two rates) comes back to about 1e-7 of its value, the others far closer.
TEST(Calibration, RecoversTheTruthFromExactReadingsToRoundOff) {
  const CalibrationReadings r = simulate("standard-24-with-rotations.json", NoiseModel::kNone, false, 1);
  SolveOptions o;
  o.quantization = false;
  const CalibrationResult res = calibrate(r, o);
  const Eigen::VectorXd truth = example_truth();
  for (int i = 0; i < kCoefficientCount; ++i) {
    EXPECT_FALSE(res.held[std::size_t(i)]) << coefficient_name(i);
    EXPECT_NEAR(res.estimate[i], truth[i], 1e-6 * std::abs(truth[i])) << coefficient_name(i);
  }
  for (const auto& e : res.residuals) EXPECT_LT(std::abs(e.residual_counts), 1e-6) << e.position << " " << e.sensor;
}

// The covariance (the QR of the whitened Jacobian at the fit) is the inverse of the information the
// plan design predicts independently (plan_information.h: Jets through the readout model, J^T J): at
// exact readings the fit is the truth, and with the truth as the nominal both linearise there.
TEST(Calibration, TheCovarianceIsTheInverseOfTheInformationAtTheFit) {
  InstrumentSpec at_truth = default_instrument_spec();
  at_truth.nominal = display_to_si(example_truth());
  const std::string path = plan_path("standard-24-with-rotations.json");
  SimulationOptions so;
  so.quantization = false;  // exact readings; the solve still whitens by the quantization
  const CalibrationReadings r = simulate_readings(load_calibration_plan(path), at_truth, example_truth(), so);
  const CalibrationResult res = calibrate(r, SolveOptions{});
  const Eigen::MatrixXd C = predicted_covariance(load_calibration_plan(path), at_truth, nullptr, true);
  for (int i = 0; i < kCoefficientCount; ++i)
    for (int j = 0; j < kCoefficientCount; ++j)
      EXPECT_NEAR(res.covariance(i, j), C(i, j), 1e-8 * std::sqrt(C(i, i) * C(j, j))) << coefficient_name(i) << ", " << coefficient_name(j);
}

// The normalised estimation error squared, e^t C^-1 e over the 60 coefficients, averaged over
// seeded datasets with the source's quantization and noise, is chi-square with 60 degrees of
// freedom per dataset if the Ceres covariance is right: its mean over 40 datasets lies within
// 60 +- 4 sigma, sigma = sqrt(2 x 60 / 40). A gyro count from a random phase errs with variance
// f (1 - f), f the fractional part of the true count; the whitening takes its mean 1/6, so each
// dataset draws its gyro and accelerometer biases afresh (within +-0.5 deg/h and +-1e-4 g,
// several resolution steps of every count), which makes f uniform.
TEST(Calibration, EstimationErrorIsConsistentWithTheCeresCovariance) {
  const int datasets = 40;
  double sum = 0.0;
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> shift(-0.5, 0.5);
  for (int d = 0; d < datasets; ++d) {
    Eigen::VectorXd truth = example_truth();
    for (int k = 0; k < 3; ++k) {
      truth[gyro_index(k, kGyroBias)] += shift(rng);
      truth[accel_index(k, kAccelBias)] += 2e-4 * shift(rng);
    }
    const CalibrationReadings r = simulate("standard-24-with-rotations.json", NoiseModel::kSource, true, 1000 + d, truth);
    const CalibrationResult res = calibrate(r, SolveOptions());
    const Eigen::VectorXd e = res.estimate - truth;
    // Scale to unit variances before inverting: the covariance spans many decades.
    const Eigen::VectorXd s = res.one_sigma;
    const Eigen::MatrixXd corr = s.cwiseInverse().asDiagonal() * res.covariance * s.cwiseInverse().asDiagonal();
    const Eigen::VectorXd z = e.cwiseQuotient(s);
    sum += z.dot(corr.ldlt().solve(z));
  }
  const double mean = sum / datasets, sigma = std::sqrt(2.0 * 60.0 / datasets);
  std::printf("normalised estimation error squared: mean %.2f over %d datasets (expected 60 +- %.2f)\n", mean, datasets, sigma);
  EXPECT_NEAR(mean, 60.0, 4.0 * sigma);
}

TEST(Calibration, ASolveThatDoesNotConvergeIsAnErrorNotACovariance) {
  const CalibrationReadings r = simulate("standard-24-with-rotations.json", NoiseModel::kSource, true, 5);
  SolveOptions one;
  one.max_iterations = 1;
  one.function_tolerance = one.parameter_tolerance = one.gradient_tolerance = 1e-300;  // beyond what one step can meet
  try {
    calibrate(r, one);
    FAIL() << "one iteration at these tolerances cannot converge";
  } catch (const NotConvergedError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("did not converge"), std::string::npos) << m;
    EXPECT_NE(m.find("SolveOptions.max_iterations (now 1)"), std::string::npos) << m;
  }
  // The default converges, and says so.
  const CalibrationResult ok = calibrate(r, SolveOptions());
  EXPECT_EQ(ok.termination, "convergence");
  EXPECT_GT(ok.iterations, 1);
}

TEST(Calibration, SolveOptionsValidateThemselvesNamingTheField) {
  std::string why;
  EXPECT_TRUE(SolveOptions().IsValid(&why)) << why;
  SolveOptions o;
  o.max_iterations = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("SolveOptions.max_iterations: 0"), std::string::npos) << why;
  o = SolveOptions();
  o.function_tolerance = 2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("function_tolerance"), std::string::npos) << why;
  o = SolveOptions();
  o.threads = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("threads"), std::string::npos) << why;
  const CalibrationReadings r = simulate("small-bias-scale-misalignment.json", NoiseModel::kNone, true, 1);
  EXPECT_THROW(calibrate(r, o), InputError);
}

TEST(Calibration, AnUnobservablePlanNamesTheCoefficientsOrHoldsThem) {
  const CalibrationReadings r = simulate("source-sections-2-1.json", NoiseModel::kNone, true, 2);
  try {
    calibrate(r, SolveOptions());
    FAIL() << "the source plan cannot observe every compliance cross term";
  } catch (const GeometryError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("does not observe"), std::string::npos) << m;
    EXPECT_NE(m.find("compliance"), std::string::npos) << m;
    // The engine names its own field; the command line says --hold-unobservable (Cli.CalibrationBadInput).
    EXPECT_NE(m.find("SolveOptions.hold_unobservable"), std::string::npos) << m;
    EXPECT_EQ(m.find("--"), std::string::npos) << "an engine message names a command-line option: " << m;
  }
  SolveOptions hold;
  hold.hold_unobservable = true;
  const CalibrationResult res = calibrate(r, hold);
  int held = 0;
  for (int i = 0; i < kCoefficientCount; ++i) held += res.held[std::size_t(i)];
  EXPECT_GT(held, 0);
  EXPECT_LT(held, 10);
}

TEST(Calibration, TheSmallPlanEstimatesItsGroupsAndHoldsTheRest) {
  // A truth with only bias, scale factor and misalignment: the small plan recovers it.
  Eigen::VectorXd truth = example_truth();
  for (int i = 0; i < kCoefficientCount; ++i) {
    const std::string g = coefficient_info(i).group;
    if (g != "bias" && g != "scale_factor" && g != "misalignment") truth[i] = 0.0;
    if (i >= kInstrumentsPerKind * kGyroTermCount && g == "bias") truth[i] = -0.1;  // the nominal D0
  }
  const CalibrationReadings r = simulate("small-bias-scale-misalignment.json", NoiseModel::kNone, false, 3, truth);
  SolveOptions o;
  o.quantization = false;
  const CalibrationResult res = calibrate(r, o);
  for (int i = 0; i < kCoefficientCount; ++i) {
    const std::string g = coefficient_info(i).group;
    const bool estimated = g == "bias" || g == "scale_factor" || g == "misalignment";
    EXPECT_EQ(res.held[std::size_t(i)], !estimated) << coefficient_name(i);
    if (estimated) {
      EXPECT_NEAR(res.estimate[i], truth[i], 1e-7 * std::abs(truth[i]) + 1e-12) << coefficient_name(i);
    }
  }
}

TEST(Calibration, ReducedEquationsAgreeWithTheFullSolve) {
  Eigen::VectorXd truth = example_truth();
  for (int i = 0; i < kCoefficientCount; ++i) {
    const std::string g = coefficient_info(i).group;
    if (g != "bias" && g != "scale_factor" && g != "misalignment") truth[i] = 0.0;
    if (i >= kInstrumentsPerKind * kGyroTermCount && g == "bias") truth[i] = -0.1;
  }
  // Exact readings: the reduced equations are exact to first order in the misalignments
  // (1e-4 rad), so they agree with the truth and the full solve to about 1e-4 of each value.
  const CalibrationReadings exact = simulate("small-bias-scale-misalignment.json", NoiseModel::kNone, false, 3, truth);
  const ReducedEstimates red = reduced_equation_estimates(exact);
  SolveOptions o;
  o.quantization = false;
  const CalibrationResult full = calibrate(exact, o);
  int n = 0;
  for (int i = 0; i < kCoefficientCount; ++i) {
    if (!red.estimated[std::size_t(i)]) continue;
    ++n;
    EXPECT_NEAR(red.estimate[i], truth[i], 2e-4 * std::abs(truth[i])) << coefficient_name(i);
    EXPECT_NEAR(red.estimate[i], full.estimate[i], 2e-4 * std::abs(truth[i])) << coefficient_name(i);
  }
  EXPECT_EQ(n, 3 * 4 + 3 * 4);  // bias, scale factor, two misalignments per instrument
  // Quantized, noisy readings: the two estimates differ by less than five of the reduced
  // estimator's own one-sigmas (it uses fewer readings than the full solve), each propagated
  // from the readings' one-sigmas by perturbing one reading at a time.
  CalibrationReadings noisy = simulate("small-bias-scale-misalignment.json", NoiseModel::kSource, true, 9, truth);
  const ReducedEstimates rn = reduced_equation_estimates(noisy);
  const CalibrationResult fn = calibrate(noisy, SolveOptions());
  Eigen::VectorXd var = Eigen::VectorXd::Zero(kCoefficientCount);
  for (std::size_t p = 0; p < noisy.positions.size(); ++p) {
    const double dt = noisy.positions[p].clock_counts / noisy.plan.clock_hz;
    const CaltimeSpectra src = source_spectra();
    const ReadingSigmas sig = reading_sigmas(noisy.plan, noisy.plan.positions[p], noisy.instrument, &src, true, dt);
    for (int k = 0; k < 3; ++k)
      for (int which = 0; which < 2; ++which) {
        CalibrationReadings bumped = noisy;
        if (which == 0) bumped.positions[p].gyro_pulses[std::size_t(k)] += sig.gyro[std::size_t(k)];
        else bumped.positions[p].accel_n2[std::size_t(k)] += sig.accel[std::size_t(k)];
        const Eigen::VectorXd d = reduced_equation_estimates(bumped).estimate - rn.estimate;
        var += d.cwiseProduct(d);
      }
  }
  for (int i = 0; i < kCoefficientCount; ++i)
    if (rn.estimated[std::size_t(i)]) {
      EXPECT_LT(std::abs(rn.estimate[i] - fn.estimate[i]), 5.0 * std::sqrt(var[i])) << coefficient_name(i);
    }
  // A plan without the pairs it needs is refused with the missing positions named.
  const CalibrationReadings other = simulate("large-96.json", NoiseModel::kNone, true, 1);
  try {
    reduced_equation_estimates(other);
    FAIL();
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("lacks"), std::string::npos) << e.what();
  }
}

TEST(Calibration, TheCalibratedSpecFeedsTheBudget) {
  const CalibrationReadings r = simulate("standard-24-with-rotations.json", NoiseModel::kSource, true, 5);
  const CalibrationResult res = calibrate(r, SolveOptions());
  const InstrumentSpec spec = parse_instrument_spec(calibrated_spec_json(r, res), "calibrated spec");
  for (int i = 0; i < kCoefficientCount; ++i)
    EXPECT_NEAR(spec.one_sigma[i], res.one_sigma[i] * coefficient_info(i).display_unit_si,
                1e-6 * res.one_sigma[i] * coefficient_info(i).display_unit_si + 1e-30);
  BudgetRequest req;
  req.spec = spec;
  const BudgetResult b = run_budget_case(req, nominal_case(1, req.earth.latitude_rad), Method::kGyrocompass);
  // The budget's component one-sigmas are the spec's covariance pushed through the Chart 6-2
  // sensitivities, J Sigma J^t, exactly; and the spec's covariance is the solve's with the
  // correlations below |rho| = 1e-3 dropped, which moves a variance by at most
  // 1e-3 (sum_a |J_a sigma_a|)^2 (every dropped pair contributes 2 J_a J_b sigma_a sigma_b rho_ab).
  const Eigen::VectorXd u = Eigen::VectorXd::NullaryExpr(kCoefficientCount, [](Eigen::Index i) { return coefficient_info(int(i)).display_unit_si; });
  const Eigen::MatrixXd cov_si = u.asDiagonal() * res.covariance * u.asDiagonal();
  const auto& J = b.components.J_x_dcoef;
  const Eigen::VectorXd var_solve = (J * cov_si * J.transpose()).diagonal();
  const Eigen::VectorXd var_spec = (J * spec.coefficient_covariance() * J.transpose()).diagonal();
  const Eigen::VectorXd sigma_si = cov_si.diagonal().cwiseSqrt();
  for (int k = 0; k < 6; ++k) {
    const double got = k < 3 ? b.one_sigma_components.g[k] : b.one_sigma_components.w[k - 3];
    EXPECT_NEAR(got, std::sqrt(var_spec[k]), 1e-9 * std::sqrt(var_spec[k])) << "component " << k;
    const double bound = 1e-3 * std::pow(J.row(k).cwiseAbs().dot(sigma_si), 2);
    EXPECT_LE(std::abs(var_spec[k] - var_solve[k]), bound) << "component " << k;
  }
}

TEST(Calibration, ABadReadingStandsOutInTheResidualsAndTheRobustLossIgnoresIt) {
  const CalibrationReadings clean = simulate("standard-24-with-rotations.json", NoiseModel::kSource, true, 11);
  CalibrationReadings bad = clean;
  bad.positions[5].gyro_pulses[1] += 40.0;  // a miscounted gyro 2 reading
  const CalibrationResult c = calibrate(clean, SolveOptions()), b = calibrate(bad, SolveOptions());
  SolveOptions robust;
  robust.robust = true;
  const CalibrationResult r = calibrate(bad, robust);
  const auto worst = std::max_element(r.residuals.begin(), r.residuals.end(), [](const ResidualEntry& x, const ResidualEntry& y) {
    return std::abs(x.normalized) < std::abs(y.normalized);
  });
  EXPECT_EQ(worst->position, bad.positions[5].name);
  EXPECT_EQ(worst->sensor, "gyro2");
  EXPECT_GT(std::abs(worst->normalized), 20.0);
  const int bias = gyro_index(1, kGyroBias);
  EXPECT_GT(std::abs(b.estimate[bias] - c.estimate[bias]), 2.0 * c.one_sigma[bias]);   // least squares is pulled away
  EXPECT_LT(std::abs(r.estimate[bias] - c.estimate[bias]), 0.5 * c.one_sigma[bias]);   // the Huber loss is not
}

TEST(Calibration, MalformedReadingsAreRejectedClearly) {
  nlohmann::json j = readings_to_json(simulate("small-bias-scale-misalignment.json", NoiseModel::kNone, true, 4));
  const std::string path = ::testing::TempDir() + "/isu_readings.json";
  auto message = [&](const nlohmann::json& jj) {
    std::ofstream(path) << jj.dump();
    try {
      load_readings(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  nlohmann::json a = j;
  a["positions"].erase(0);
  EXPECT_NE(message(a).find("one reading per plan position"), std::string::npos);
  nlohmann::json b = j;
  b["positions"][0]["clock_counts"] = -5;
  EXPECT_NE(message(b).find("clock_counts"), std::string::npos);
  nlohmann::json c = j;
  c["positions"][1].erase("gyro_pulses");
  EXPECT_NE(message(c).find("gyro_pulses: missing"), std::string::npos);
  nlohmann::json d = j;
  d["positions"][1]["gyro_puls"] = 1;
  EXPECT_NE(message(d).find("did you mean \"gyro_pulses\""), std::string::npos);
  nlohmann::json e = j;
  e["truth"]["parameters"][0]["unit"] = "rad/s";
  EXPECT_NE(message(e).find("is given in deg/h"), std::string::npos);
}

}  // namespace
}  // namespace isu
