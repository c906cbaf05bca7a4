#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "budget/budget.h"
#include "budget/propagation.h"
#include "models/units.h"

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

// The measures of one sign pattern, through the public Chart 4-3 functions (an independent path
// from the Gray-code walk: the full 18-vector, every pattern and its negative).
void measures_at(const std::vector<PropagationInput>& in, unsigned pattern, ConeAngles& cone, double& total, double& azimuth) {
  Eigen::Matrix<double, 18, 1> v = Eigen::Matrix<double, 18, 1>::Zero();
  for (std::size_t i = 0; i < in.size(); ++i) v += ((pattern >> i) & 1u ? -1.0 : 1.0) * in[i].size * in[i].J;
  Mat3 dTTt;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) dTTt(i, j) = v[9 + 3 * i + j];
  cone = cone_angles(dTTt);
  total = total_rotation(dTTt);
  azimuth = std::abs(dTTt(1, 2));
}

TEST(Propagation, TheAttainableWorstCaseIsTheLargestVertexAndNoInteriorPointExceedsIt) {
  std::mt19937_64 gen(7);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> ud(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<PropagationInput> in;
    const int n = 1 + trial % 7;
    for (int i = 0; i < n; ++i) {
      PropagationInput p;
      p.name = std::string("x").append(std::to_string(i));
      for (int k = 0; k < 18; ++k) p.J[k] = nd(gen);
      p.size = 0.1 + std::abs(nd(gen));
      in.push_back(p);
    }
    const AttainableWorstCase w = attainable_worst_case(in);
    ConeAngles best;
    double best_total = 0.0, best_azimuth = 0.0;
    for (unsigned pattern = 0; pattern < (1u << n); ++pattern) {
      ConeAngles c;
      double t = 0.0, a = 0.0;
      measures_at(in, pattern, c, t, a);
      best.up = std::max(best.up, c.up);
      best.east = std::max(best.east, c.east);
      best.north = std::max(best.north, c.north);
      best_total = std::max(best_total, t);
      best_azimuth = std::max(best_azimuth, a);
    }
    EXPECT_NEAR(w.cone.up, best.up, 1e-12 * best.up);
    EXPECT_NEAR(w.cone.east, best.east, 1e-12 * best.east);
    EXPECT_NEAR(w.cone.north, best.north, 1e-12 * best.north);
    EXPECT_NEAR(w.total, best_total, 1e-12 * best_total);
    EXPECT_NEAR(w.azimuth, best_azimuth, 1e-12 * best_azimuth);
    // The signs reported give the total.
    unsigned pattern = 0;
    for (int i = 0; i < n; ++i) pattern |= (w.total_signs[std::size_t(i)] < 0 ? 1u : 0u) << i;
    ConeAngles c;
    double t = 0.0, a = 0.0;
    measures_at(in, pattern, c, t, a);
    EXPECT_NEAR(t, w.total, 1e-12 * w.total);
    // Never above the per-element bound; the azimuth (one element, linear) equals it.
    const ErrorBlock bound = propagate_worst_case(in);
    EXPECT_LE(w.cone.up, bound.cone.up * (1 + 1e-12));
    EXPECT_LE(w.total, bound.total * (1 + 1e-12));
    EXPECT_NEAR(w.azimuth, bound.dTTt(1, 2), 1e-12 * bound.dTTt(1, 2));
    // Points inside the box stay at or below the vertices' maximum (convexity).
    for (int k = 0; k < 200; ++k) {
      std::vector<PropagationInput> inner = in;
      for (auto& p : inner) p.size *= ud(gen);
      measures_at(inner, 0u, c, t, a);
      EXPECT_LE(t, w.total * (1 + 1e-12));
      EXPECT_LE(c.up, w.cone.up * (1 + 1e-12));
    }
  }
}

TEST(Propagation, TheAttainableQuantizationWorstCaseOfTheFourCases) {
  // Case 1 and 3: each level component is read by one accelerometer, so the per-element bound
  // is attained. Cases 2 and 4: every accelerometer feeds every element, and the bound on the
  // up cone runs about a third above what any set of readout errors produces (measured at one
  // minute: case 2 58.5 against 44.2 arcsec, case 4 58.4 against 45.6).
  BudgetRequest req;
  req.orientations = {nominal_case(1, req.earth.latitude_rad), nominal_case(2, req.earth.latitude_rad),
                      nominal_case(3, req.earth.latitude_rad), nominal_case(4, req.earth.latitude_rad)};
  req.methods = {Method::kLevel};
  req.dt_s = 60.0;
  const auto results = run_budget(req);
  ASSERT_EQ(results.size(), 4u);
  for (const auto& r : results) {
    ASSERT_TRUE(r.quantization && r.quantization_attainable);
    const double ratio = r.quantization->cone.up / r.quantization_attainable->cone.up;
    if (r.orientation.name == "case1" || r.orientation.name == "case3") {
      EXPECT_NEAR(ratio, 1.0, 1e-12) << r.orientation.name;
    } else {
      EXPECT_GT(ratio, 1.25) << r.orientation.name;
      EXPECT_LT(ratio, 1.35) << r.orientation.name;
    }
    // Case 1: two pulses of each level accelerometer over a minute, both at their bound:
    // sqrt(2) x 2 / (254 x 60) = 1.856e-4 rad = 38.3 arcsec.
    if (r.orientation.name == "case1") {
      EXPECT_NEAR(r.quantization_attainable->cone.up / unit::kArcsec, std::sqrt(2.0) * 2.0 / (254.0 * 60.0) / unit::kArcsec, 0.05);
    }
  }
}

}  // namespace
}  // namespace isu
