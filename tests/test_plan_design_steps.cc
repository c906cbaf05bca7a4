// The steps of design_plan() (calibration/plan_design_parts.h), each against an independent
// computation: the information of the design points, the targets' evaluation, the descent direction
// against finite differences, the relaxation's certificate, and the rounding's whole plan.
#include <algorithm>
#include <numeric>
#include <random>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "calibration/plan_design.h"
#include "calibration/plan_design_parts.h"

namespace isu::design {
namespace {

// One small design problem shared by the tests: bias targets on every gyro and accelerometer.
struct Problem {
  DesignOptions o;
  std::vector<DesignPoint> pts;
  DesignMatrix dm;
  PointOuterProducts outer;
  std::vector<DesignTarget> targets;
  TargetColumns tc;
  std::array<Eigen::VectorXd, 6> column_scale;
};
const Problem& problem() {
  static const Problem p = [] {
    Problem q;
    for (auto& t : parse_coefficient_targets("gyro.bias=0.005deg/h", "--target")) q.o.targets.push_back(t);
    for (auto& t : parse_coefficient_targets("accelerometer.bias=20ug", "--target")) q.o.targets.push_back(t);
    CalibrationPlan frame;
    frame.earth = q.o.earth;
    frame.clock_hz = q.o.clock_hz;
    q.pts = design_points(q.o, frame, candidate_positions(q.o));
    q.dm = design_matrix(q.pts);
    q.outer = outer_products(q.dm);
    q.targets = q.o.targets;
    q.tc = target_columns(q.targets);
    for (int b = 0; b < 6; ++b)
      q.column_scale[std::size_t(b)] = q.dm.R[std::size_t(b)].colwise().norm().transpose().cwiseMax(1e-300).cwiseInverse();
    return q;
  }();
  return p;
}

// The 60 x 60 information of whole repetitions n, summed point by point from the rows.
Eigen::MatrixXd full_information(const Problem& p, const std::vector<double>& n) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(kCoefficientCount, kCoefficientCount);
  for (std::size_t d = 0; d < p.pts.size(); ++d)
    for (int b = 0; b < 6; ++b) {
      const Block& bl = blocks()[std::size_t(b)];
      const Eigen::VectorXd& r = p.pts[d].rows[std::size_t(b)];
      M.block(bl.first, bl.first, bl.size, bl.size) += n[d] * r * r.transpose();
    }
  return M;
}

std::vector<double> ones(const Problem& p) { return std::vector<double>(p.pts.size(), 1.0); }

TEST(PlanDesignSteps, TheInformationIsTheSumOfEachPointsRows) {
  const Problem& p = problem();
  ASSERT_GT(p.pts.size(), 20u);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  std::vector<double> n(p.pts.size()), w(p.pts.size());
  for (auto& v : n) v = std::floor(u(rng));
  for (std::size_t d = 0; d < w.size(); ++d) w[d] = u(rng) / double(w.size());
  const Eigen::MatrixXd ref = full_information(p, n);
  const auto counts = information_counts(p.outer, n);
  const auto as_counts = information(p.dm, n, false);
  // Per second: w_d / cost_d repetitions of each point.
  std::vector<double> per_second_n(w.size());
  for (std::size_t d = 0; d < w.size(); ++d) per_second_n[d] = w[d] / p.pts[d].cost_s;
  const Eigen::MatrixXd ref_ps = full_information(p, per_second_n);
  const auto per_second = information(p.dm, w, true);
  for (int b = 0; b < 6; ++b) {
    const Block& bl = blocks()[std::size_t(b)];
    const Eigen::MatrixXd R = ref.block(bl.first, bl.first, bl.size, bl.size);
    EXPECT_LT((counts[std::size_t(b)] - R).norm(), 1e-12 * R.norm()) << b;
    EXPECT_LT((as_counts[std::size_t(b)] - R).norm(), 1e-12 * R.norm()) << b;
    const Eigen::MatrixXd Rp = ref_ps.block(bl.first, bl.first, bl.size, bl.size);
    EXPECT_LT((per_second[std::size_t(b)] - Rp).norm(), 1e-12 * Rp.norm()) << b;
  }
  // The information is block diagonal: nothing joins two instruments' terms.
  for (int b = 0; b < 6; ++b)
    for (int c = 0; c < 6; ++c)
      if (b != c) {
        const Block &x = blocks()[std::size_t(b)], &y = blocks()[std::size_t(c)];
        EXPECT_EQ(ref.block(x.first, y.first, x.size, y.size).norm(), 0.0);
      }
}

TEST(PlanDesignSteps, EachTargetsRatioIsItsVarianceOverItsOneSigmaSquared) {
  const Problem& p = problem();
  const std::vector<double> n = ones(p);
  const Evaluation e = evaluate(information_counts(p.outer, n), p.targets, p.tc);
  ASSERT_TRUE(e.ok);
  const Eigen::MatrixXd C = full_information(p, n).inverse();
  ASSERT_EQ(e.h.size(), p.targets.size());
  for (std::size_t k = 0; k < p.targets.size(); ++k) {
    const auto& t = p.targets[k];
    const double ref = (t.W.transpose() * C * t.W).trace() / (t.sigma * t.sigma);
    EXPECT_NEAR(e.h[k] / ref, 1.0, 1e-9) << t.name;
  }
  // A plan that leaves a block singular is not ok.
  std::vector<double> one(p.pts.size(), 0.0);
  one[0] = 1.0;
  EXPECT_FALSE(evaluate(information_counts(p.outer, one), p.targets, p.tc).ok);
}

TEST(PlanDesignSteps, TheDescentIsTheFallOfTheRatiosPerRepetition) {
  const Problem& p = problem();
  const std::vector<double> n = ones(p);
  const Evaluation e = evaluate(information_counts(p.outer, n), p.targets, p.tc);
  ASSERT_TRUE(e.ok);
  std::vector<double> lambda(p.targets.size());
  for (std::size_t k = 0; k < lambda.size(); ++k) lambda[k] = 1.0 + double(k % 3);
  const std::vector<double> g = descent(p.dm, e, lambda, p.targets, p.tc, false);
  const std::vector<double> g_per_second = descent(p.dm, e, lambda, p.targets, p.tc, true);
  const auto weighted = [&](const std::vector<double>& m) {
    const Evaluation f = evaluate(information_counts(p.outer, m), p.targets, p.tc);
    double s = 0.0;
    for (std::size_t k = 0; k < f.h.size(); ++k) s += lambda[k] * f.h[k];
    return s;
  };
  const double now = weighted(n);
  for (std::size_t d = 0; d < p.pts.size(); d += 7) {
    const double eps = 1e-4;
    std::vector<double> up = n, down = n;
    up[d] += eps, down[d] -= eps;
    const double fd = -(weighted(up) - weighted(down)) / (2.0 * eps);
    EXPECT_NEAR(g[d], fd, 1e-6 * now) << d;
    EXPECT_NEAR(g_per_second[d] * p.pts[d].cost_s, g[d], 1e-12 * std::abs(g[d]) + 1e-300) << d;
  }
}

TEST(PlanDesignSteps, TheRelaxationsBoundIsBelowItsDesignWhoseTimeItReports) {
  const Problem& p = problem();
  const Relaxation r = relax(p.dm, p.targets, p.tc, false, 1000);
  ASSERT_EQ(r.w.size(), p.pts.size());
  EXPECT_NEAR(std::accumulate(r.w.begin(), r.w.end(), 0.0), 1.0, 1e-9);
  EXPECT_GE(*std::min_element(r.w.begin(), r.w.end()), 0.0);
  // The design's time: the worst target's, with the information per second of its fractions.
  const Evaluation e = evaluate(information(p.dm, r.w, true), p.targets, p.tc);
  ASSERT_TRUE(e.ok);
  EXPECT_NEAR(*std::max_element(e.h.begin(), e.h.end()) / r.best_time, 1.0, 1e-12);
  EXPECT_LE(r.lower_bound, r.best_time);
  EXPECT_GT(r.lower_bound, 0.5 * r.best_time) << "a bias-only design is easy: its bound is close";
  // Spreading the same table time evenly over every point is no better than the relaxation.
  const Evaluation even = evaluate(information(p.dm, std::vector<double>(p.pts.size(), 1.0 / double(p.pts.size())), true), p.targets, p.tc);
  EXPECT_GE(*std::max_element(even.h.begin(), even.h.end()), r.best_time * (1.0 - 1e-12));
}

TEST(PlanDesignSteps, TheRoundedPlanMeetsTheTargetsWithinTheLimitsAndNoRepetitionCanGo) {
  const Problem& p = problem();
  const Relaxation r = relax(p.dm, p.targets, p.tc, false, 1000);
  const std::vector<double> n =
      round_design({p.o, p.pts, p.dm, p.outer, p.column_scale, p.targets, p.tc, false, r.best_time, r.w});
  ASSERT_EQ(n.size(), p.pts.size());
  double positions = 0.0, time = 0.0;
  for (std::size_t d = 0; d < n.size(); ++d) {
    EXPECT_EQ(n[d], std::floor(n[d])) << "whole repetitions";
    EXPECT_GE(n[d], 0.0);
    positions += n[d];
    time += n[d] * p.pts[d].cost_s;
  }
  EXPECT_LE(positions, double(p.o.max_positions));
  EXPECT_GE(time, r.lower_bound) << "no plan of these points needs less than the certified bound";
  const auto meets = [&](const std::vector<double>& m) {
    const Evaluation e = evaluate(information_counts(p.outer, m), p.targets, p.tc, p.o.min_conditioning);
    return e.ok && e.well_conditioned() && *std::max_element(e.h.begin(), e.h.end()) <= 1.0;
  };
  EXPECT_TRUE(meets(n));
  for (std::size_t d = 0; d < n.size(); ++d) {
    if (n[d] == 0) continue;
    std::vector<double> m = n;
    m[d] -= 1.0;
    EXPECT_FALSE(meets(m)) << "the descent left a repetition of point " << d << " that the targets do not need";
  }
}

TEST(PlanDesignSteps, AFixedTimeIsSpentWithinItAboveTheBoundAndBeatsTheEvenSpread) {
  const Problem& p = problem();
  const double T = 2.0 * 3600.0;
  const Relaxation r = relax(p.dm, p.targets, p.tc, true, 1000);
  const std::vector<double> n = round_design({p.o, p.pts, p.dm, p.outer, p.column_scale, p.targets, p.tc, true, T, r.w});
  double time = 0.0;
  for (std::size_t d = 0; d < n.size(); ++d) time += n[d] * p.pts[d].cost_s;
  EXPECT_LE(time, T * (1.0 + 1e-9));
  const Evaluation e = evaluate(information_counts(p.outer, n), p.targets, p.tc);
  ASSERT_TRUE(e.ok);
  // A whole plan of cost T has T times the information per second of some fractions, so its sum of
  // ratios is at least the relaxation's certified bound on that sum over T; and it beats spreading
  // one repetition over every point, scaled to the time.
  const double sum = std::accumulate(e.h.begin(), e.h.end(), 0.0);
  EXPECT_GE(sum, r.lower_bound / T * (1.0 - 1e-9));
  EXPECT_LE(r.lower_bound, r.best_time);
  const Evaluation even = evaluate(information(p.dm, std::vector<double>(p.pts.size(), 1.0 / double(p.pts.size())), true), p.targets, p.tc);
  EXPECT_LT(sum, std::accumulate(even.h.begin(), even.h.end(), 0.0) / T);
}

}  // namespace
}  // namespace isu::design
