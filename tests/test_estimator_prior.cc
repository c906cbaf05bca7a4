// The estimators' prior centre (estimation.prior_centre, issue 32): a laboratory's nominal orientation
// is not its true one. Drawn (the default), each trial's prior is centred off the truth by a rotation
// drawn from the prior's own widths: the offsets' covariance is the prior's static covariance; the
// draws change no other trial data (A and D are the same trial by trial); and E, which with the prior
// centred on the truth knew it to 0.1 deg, loses that advantage but stays below D.
#include <cmath>

#include <gtest/gtest.h>

#include "models/input_error.h"
#include "models/orientation.h"
#include "models/random_stream.h"
#include "models/units.h"
#include "simulate/posterior_model.h"
#include "simulate/sim_config.h"
#include "simulate/simulation.h"
#include "simulate/trial_data.h"

namespace isu {
namespace {

SimConfig table5_1() { return load_sim_config(std::string(ISU_SOURCE_DIR) + "/cases/simulate/table5-1.json"); }

TEST(EstimatorPrior, TheDrawnCentresCovarianceIsThePriorsOwn) {
  SimConfig c = table5_1();
  c.prior.gravity_sigma_m_s2 = c.prior.earth_rate_sigma_rad_s = 0.0;  // the static block is then J Sigma J^t alone
  c.prior.azimuth_sigma_rad = 0.3 * unit::kDeg;                        // unequal widths: each axis its own
  ASSERT_EQ(c.prior.centre, EstimatorPrior::Centre::kDrawn);
  const Mat3 T0 = nominal_case(2, c.earth.latitude_rad).T_earth_from_body;
  const Window w{1, 600.0};
  const Quantization q{1.27e-2 * unit::kFoot, 1.22e-4};
  const ScenarioSetup s = make_scenario(c, T0, w, 1, q, HfNoiseKind::kGaussian);
  const int n = 4000;
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  TrialData d;
  for (int i = 0; i < n; ++i) {
    RandomStream rng(7, std::uint64_t(i));
    simulate_trial(s, rng, d);
    cov += d.prior_centre_offset * d.prior_centre_offset.transpose();
  }
  cov /= n;
  const Eigen::MatrixXd P0 = PosteriorModel(c, T0, w, q).prior_covariance().topLeftCorner(6, 6);
  // Second order in the 0.1 deg rotation: 1e-3 relative; the sampling error of a variance from 4000
  // draws: 2.2 %, so 10 % is over four standard deviations.
  int compared = 0;
  for (int k = 0; k < 6; ++k) {
    // g (m/s^2) and w (rad/s) differ by 1e5: each against its own block's largest.
    const double block_max = P0.diagonal().segment(k < 3 ? 0 : 3, 3).maxCoeff();
    if (P0(k, k) < 1e-6 * block_max) continue;
    EXPECT_NEAR(cov(k, k), P0(k, k), 0.1 * P0(k, k)) << "component " << k;
    ++compared;
  }
  EXPECT_GE(compared, 4);  // the g components a tilt or a turn moves, and the earth rate's
}

TEST(EstimatorPrior, TheDrawsChangeNoOtherTrialDataAndEStaysBelowD) {
  SimConfig c = table5_1();
  c.trials = 400;
  c.runs[0].orientations = {nominal_case(1, c.earth.latitude_rad)};
  c.runs[0].windows = {{1, 600.0}};
  SimConfig nominal = c;
  nominal.prior.centre = EstimatorPrior::Centre::kNominal;
  const SimOutput drawn_out = run_simulation(c, 0, c.trials, 2), nominal_out = run_simulation(nominal, 0, nominal.trials, 2);
  ASSERT_EQ(drawn_out.results.size(), nominal_out.results.size());
  auto rms = [](const std::vector<double>& e) {
    double s = 0.0;
    for (const double x : e) s += x * x;
    return std::sqrt(s / double(e.size()));
  };
  double d_rms = 0.0, e_drawn = 0.0, e_nominal = 0.0;
  for (std::size_t r = 0; r < drawn_out.results.size(); ++r) {
    const SimResult& a = drawn_out.results[r];
    const SimResult& b = nominal_out.results[r];
    if (a.estimator == Estimator::kA || a.estimator == Estimator::kD) {
      EXPECT_EQ(a.per_trial_rad, b.per_trial_rad) << estimator_code(a.estimator);
    }
    if (a.estimator == Estimator::kD) d_rms = rms(a.per_trial_rad);
    if (a.estimator == Estimator::kE) {
      e_drawn = rms(a.per_trial_rad);
      e_nominal = rms(b.per_trial_rad);
    }
  }
  ASSERT_GT(d_rms, 0.0);
  EXPECT_LT(e_nominal, e_drawn) << "a prior centred on the truth knows more than a laboratory does";
  EXPECT_LT(e_drawn, d_rms) << "a prior as wide as the laboratory's uncertainty still helps";
}

TEST(EstimatorPrior, TheCentreIsReadAndABadOneNamesTheField) {
  const std::string dir = ::testing::TempDir();
  auto load = [&](const std::string& centre) {
    const std::string path = dir + "/prior-centre.json";
    FILE* f = std::fopen(path.c_str(), "w");
    std::fprintf(f, R"({"schema": "isu.simulate-config/1", "estimation": {"prior_centre": "%s"},
                       "runs": [{"estimators": ["E"], "orientations": ["case1"], "windows": [{"K": 1, "dt": "10 min"}]}]})",
                 centre.c_str());
    std::fclose(f);
    return load_sim_config(path);
  };
  EXPECT_EQ(load("nominal").prior.centre, EstimatorPrior::Centre::kNominal);
  EXPECT_EQ(load("drawn").prior.centre, EstimatorPrior::Centre::kDrawn);
  try {
    load("truth");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("estimation.prior_centre"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace isu
