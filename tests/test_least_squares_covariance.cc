// The covariances of a least-squares estimate (calibration/least_squares_covariance.h) against direct
// computations: the weighted solve's (J^T J)^-1 by pivoted QR, the table-less fit's prior sandwich and
// a-posteriori covariance, on columns whose scales differ by 10^8 as raw counts and SI do.
#include <random>

#include <Eigen/LU>

#include <gtest/gtest.h>

#include "calibration/least_squares_covariance.h"
#include "models/input_error.h"

namespace isu {
namespace {

// A random n x p Jacobian whose column k is scaled by 10^(8 k / (p - 1)) (a bias in counts beside a scale factor).
Eigen::MatrixXd badly_scaled_jacobian(int n, int p, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> z;
  Eigen::MatrixXd J(n, p);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < p; ++k) J(i, k) = z(rng) * std::pow(10.0, 8.0 * k / (p - 1));
  return J;
}

TEST(WhitenedInformationInverse, IsTheInverseOfTheInformationOnceTheColumnsAreEquilibrated) {
  const Eigen::MatrixXd J = badly_scaled_jacobian(40, 6, 3);
  // Columns 10^8 apart: R's extreme diagonals are too, and the rule judges it singular (the trap of
  // issue 28); the solve therefore equilibrates its unknowns first, as here.
  EXPECT_FALSE(whitened_information_inverse(J).has_value());
  const Eigen::VectorXd d = J.colwise().norm().transpose();
  const Eigen::MatrixXd Js = J * d.cwiseInverse().asDiagonal();
  const auto Cs = whitened_information_inverse(Js);
  ASSERT_TRUE(Cs.has_value());
  EXPECT_LT((*Cs * (Js.transpose() * Js) - Eigen::MatrixXd::Identity(6, 6)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((*Cs - Cs->transpose()).cwiseAbs().maxCoeff(), 1e-14);
  // Back in the parameters' units, D^-1 Cs D^-1 is (J^T J)^-1 of the unscaled problem.
  const Eigen::MatrixXd C = d.cwiseInverse().asDiagonal() * *Cs * d.cwiseInverse().asDiagonal();
  EXPECT_LT((C * (J.transpose() * J) - Eigen::MatrixXd::Identity(6, 6)).cwiseAbs().maxCoeff(), 1e-6);
  // For unit columns each variance is at least 1 (1 only for a column orthogonal to the rest), and a
  // random, well-conditioned J keeps them near it.
  EXPECT_GE(Cs->diagonal().minCoeff(), 1.0 - 1e-12);
  EXPECT_LT(Cs->diagonal().maxCoeff(), 3.0);
}

TEST(WhitenedInformationInverse, RefusesASingularOrShortJacobian) {
  Eigen::MatrixXd J = badly_scaled_jacobian(20, 4, 5);
  J.col(3) = 2.0 * J.col(1);  // one combination free
  EXPECT_FALSE(whitened_information_inverse(J).has_value());
  EXPECT_FALSE(whitened_information_inverse(badly_scaled_jacobian(3, 4, 7)).has_value());  // fewer rows than columns
  EXPECT_FALSE(whitened_information_inverse(Eigen::MatrixXd::Zero(5, 2)).has_value());
  // Nearly singular beyond the rule's 1e-7 ratio of R's extreme diagonals.
  Eigen::MatrixXd K = Eigen::MatrixXd::Identity(3, 3);
  K(2, 2) = 1e-8;
  EXPECT_FALSE(whitened_information_inverse(K).has_value());
  K(2, 2) = 1e-6;
  EXPECT_TRUE(whitened_information_inverse(K).has_value());
}

TEST(LeastSquaresCovariance, ThePriorAndTheFitAgreeWithTheTextbookFormulas) {
  const Eigen::MatrixXd J = badly_scaled_jacobian(30, 5, 11);
  std::mt19937 rng(2);
  std::normal_distribution<double> z;
  Eigen::VectorXd r(30);
  for (int i = 0; i < 30; ++i) r[i] = 0.3 * z(rng);
  const double s2 = 0.09;
  const Eigen::MatrixXd Sigma = s2 * Eigen::MatrixXd::Identity(30, 30);
  const LeastSquaresCovariance c = least_squares_covariance(J, r, Sigma, SigmaFrom::kPrior, {"a", "b", "c", "d", "e"}, "test");
  const Eigen::MatrixXd info_inv = (J.transpose() * J).inverse();
  const Eigen::VectorXd d = J.colwise().norm().transpose();  // compare in the columns' scale
  const auto scaled = [&](const Eigen::MatrixXd& M) { return Eigen::MatrixXd(d.asDiagonal() * M * d.asDiagonal()); };
  // White noise of variance s^2: the sandwich is s^2 (J^T J)^-1; the fit's is (J^T J)^-1 SSR / (n - p).
  EXPECT_LT((scaled(c.prior) - scaled(s2 * info_inv)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((scaled(c.fit) - scaled(info_inv * r.squaredNorm() / 25.0)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(c.rank, 5);
  EXPECT_NEAR(c.chi2_prior, r.squaredNorm() / s2, 1e-9 * c.chi2_prior);
  EXPECT_NEAR(c.chi2_expected, 25.0, 1e-9);  // n - p for white noise
}

TEST(LeastSquaresCovariance, ARankDeficientFitNamesTheParametersOfItsNullDirection) {
  Eigen::MatrixXd J = badly_scaled_jacobian(30, 4, 13);
  J.col(2) = -J.col(0) * 1e3;
  try {
    least_squares_covariance(J, Eigen::VectorXd::Zero(30), Eigen::MatrixXd::Identity(30, 30), SigmaFrom::kPrior,
                             {"b_x", "s_x", "a_yz", "b_z"}, "accelerometer");
    FAIL() << "a rank-deficient fit was accepted";
  } catch (const GeometryError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("b_x"), std::string::npos) << m;
    EXPECT_NE(m.find("a_yz"), std::string::npos) << m;
    EXPECT_EQ(m.find("s_x"), std::string::npos) << m;
  }
}

TEST(BestAddedObservation, TakesTheObservationThatSeesTheTargetedParameter) {
  const Eigen::MatrixXd C = Eigen::Vector3d(1.0, 4.0, 9.0).asDiagonal();
  std::vector<Eigen::MatrixXd> candidates = {Eigen::RowVector3d(1, 0, 0), Eigen::RowVector3d(0, 0, 1), Eigen::RowVector3d(0, 1, 0)};
  const BestObservation best = best_added_observation(C, candidates, 1.0, {2});
  EXPECT_EQ(best.index, 1);
  // var after = 9 - 81 / (9 + 1) = 0.9
  ASSERT_EQ(best.one_sigma_after.size(), 1);
  EXPECT_NEAR(best.one_sigma_after[0], std::sqrt(0.9), 1e-12);
}

}  // namespace
}  // namespace isu
