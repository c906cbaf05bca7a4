#include <cmath>

#include <gtest/gtest.h>

#include "budget/propagation.h"

namespace isu {
namespace {

PropagationInput input(const char* name, double j12, double j13, double j23, double size) {
  PropagationInput p;
  p.name = name;
  p.J.setZero();
  p.J[9 + 1] = j12;   // (dTTt)(0,1)
  p.J[9 + 3] = -j12;  // antisymmetric partner
  p.J[9 + 2] = j13;
  p.J[9 + 6] = -j13;
  p.J[9 + 5] = j23;
  p.J[9 + 7] = -j23;
  p.size = size;
  return p;
}

TEST(Propagation, OneSigmaIsRootSumSquareAndSharesSumToOne) {
  const std::vector<PropagationInput> in = {input("a", 1.0, 0.0, 2.0, 3.0), input("b", 0.5, 1.0, 0.0, 4.0)};
  const ErrorBlock b = propagate_one_sigma(in, {});
  EXPECT_NEAR(b.dTTt(0, 1), std::hypot(3.0, 2.0), 1e-12);
  EXPECT_NEAR(b.dTTt(0, 2), 4.0, 1e-12);
  EXPECT_NEAR(b.dTTt(1, 2), 6.0, 1e-12);
  EXPECT_NEAR(b.cone.up, std::sqrt(13.0 + 16.0), 1e-12);
  EXPECT_NEAR(b.total, std::sqrt(13.0 + 16.0 + 36.0), 1e-12);
  double total_share = 0.0;
  for (const auto& c : b.contributors) total_share += c.total;
  EXPECT_NEAR(total_share, 1.0, 1e-12);
  EXPECT_EQ(b.contributors.front().name, "a");  // 9 + 36 of 65
  EXPECT_NEAR(b.contributors.front().total, 45.0 / 65.0, 1e-12);
}

TEST(Propagation, CorrelationIsPropagatedAndReportedAsSuch) {
  const std::vector<PropagationInput> in = {input("a", 1.0, 0.0, 0.0, 1.0), input("b", 1.0, 0.0, 0.0, 1.0)};
  Eigen::MatrixXd cov(2, 2);
  cov << 1.0, -1.0, -1.0, 1.0;  // perfectly anti-correlated: they cancel
  const ErrorBlock b = propagate_one_sigma(in, cov);
  EXPECT_NEAR(b.dTTt(0, 1), 0.0, 1e-12);
  cov << 1.0, 0.5, 0.5, 1.0;
  const ErrorBlock c = propagate_one_sigma(in, cov);
  EXPECT_NEAR(c.dTTt(0, 1), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(c.correlation_share_total, 1.0 / 3.0, 1e-12);
}

TEST(Propagation, WorstCaseSumsAbsoluteContributions) {
  const std::vector<PropagationInput> in = {input("a", 1.0, -2.0, 0.0, 3.0), input("b", -0.5, 1.0, 0.0, 4.0)};
  const ErrorBlock b = propagate_worst_case(in);
  EXPECT_NEAR(b.dTTt(0, 1), 3.0 + 2.0, 1e-12);
  EXPECT_NEAR(b.dTTt(0, 2), 6.0 + 4.0, 1e-12);
  EXPECT_NEAR(b.cone.up, std::hypot(5.0, 10.0), 1e-12);
  // The worst case bounds the one-sigma of the same sizes.
  const ErrorBlock s = propagate_one_sigma(in, {});
  EXPECT_GE(b.total, s.total);
}

}  // namespace
}  // namespace isu
