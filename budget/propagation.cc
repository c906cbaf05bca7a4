#include "budget/propagation.h"

#include <algorithm>
#include <cmath>

namespace isu {
namespace {

using Vec18 = Eigen::Matrix<double, 18, 1>;

// Row indices in the 18-vector of the dT T^t elements (0-based (i, j)).
constexpr int r(int i, int j) { return 9 + 3 * i + j; }

void fill_matrices(const Vec18& v, ErrorBlock& b) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      b.dT(i, j) = v[3 * i + j];
      b.dTTt(i, j) = v[9 + 3 * i + j];
    }
  b.cone = cone_angles(b.dTTt);
  b.total = total_rotation(b.dTTt);
}

double ratio(double a, double b) { return b > 0.0 ? a / b : 0.0; }

// Shares from per-input "power" p (variance contribution, or bound contribution squared
// where the measure is a root-sum-square of elements).
void add_shares(ErrorBlock& b, const std::vector<PropagationInput>& inputs, const std::vector<Vec18>& p, const Vec18& total_p) {
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Vec18& q = p[i];
    ContributorShare s;
    s.name = inputs[i].name;
    s.display = inputs[i].display;
    s.dTTt_12 = ratio(q[r(0, 1)], total_p[r(0, 1)]);
    s.dTTt_13 = ratio(q[r(0, 2)], total_p[r(0, 2)]);
    s.dTTt_23 = ratio(q[r(1, 2)], total_p[r(1, 2)]);
    s.up = ratio(q[r(0, 1)] + q[r(0, 2)], total_p[r(0, 1)] + total_p[r(0, 2)]);
    s.east = ratio(q[r(1, 0)] + q[r(1, 2)], total_p[r(1, 0)] + total_p[r(1, 2)]);
    s.north = ratio(q[r(2, 0)] + q[r(2, 1)], total_p[r(2, 0)] + total_p[r(2, 1)]);
    s.total = ratio(q[r(0, 1)] + q[r(0, 2)] + q[r(1, 2)], total_p[r(0, 1)] + total_p[r(0, 2)] + total_p[r(1, 2)]);
    if (s.dTTt_12 + s.dTTt_13 + s.dTTt_23 + s.up + s.east + s.north + s.total > 0.0) b.contributors.push_back(s);
  }
  std::stable_sort(b.contributors.begin(), b.contributors.end(),
                   [](const ContributorShare& x, const ContributorShare& y) { return x.total > y.total; });
}

}  // namespace

ErrorBlock propagate_one_sigma(const std::vector<PropagationInput>& inputs, const Eigen::MatrixXd& covariance) {
  const int n = int(inputs.size());
  Eigen::Matrix<double, 18, Eigen::Dynamic> J(18, n);
  for (int i = 0; i < n; ++i) J.col(i) = inputs[std::size_t(i)].J;
  Eigen::MatrixXd cov;
  if (covariance.size() == 0) {
    cov = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) cov(i, i) = inputs[std::size_t(i)].size * inputs[std::size_t(i)].size;
  } else {
    cov = covariance;
  }
  const Eigen::MatrixXd out_cov = J * cov * J.transpose();
  Vec18 var = out_cov.diagonal();
  var = var.cwiseMax(0.0);
  ErrorBlock b;
  fill_matrices(var.cwiseSqrt(), b);
  // Diagonal (independent) contributions; with correlations their sum differs from the
  // total and the difference is reported as the correlation share.
  std::vector<Vec18> p;
  p.reserve(std::size_t(n));
  Vec18 sum_p = Vec18::Zero();
  for (int i = 0; i < n; ++i) {
    p.push_back(J.col(i).array().square().matrix() * cov(i, i));
    sum_p += p.back();
  }
  add_shares(b, inputs, p, var);
  const double tot = var[r(0, 1)] + var[r(0, 2)] + var[r(1, 2)];
  b.correlation_share_total = ratio(tot - (sum_p[r(0, 1)] + sum_p[r(0, 2)] + sum_p[r(1, 2)]), tot);
  return b;
}

ErrorBlock propagate_worst_case(const std::vector<PropagationInput>& inputs) {
  Vec18 bound = Vec18::Zero();
  std::vector<Vec18> c;
  c.reserve(inputs.size());
  for (const auto& in : inputs) {
    c.push_back(in.J.cwiseAbs() * in.size);
    bound += c.back();
  }
  ErrorBlock b;
  fill_matrices(bound, b);
  // A measure that is a root-sum-square of elements is apportioned by each input's share of
  // each element's bound, weighted by that element's squared bound: (c / bound) bound^2 = c bound.
  std::vector<Vec18> p;
  for (const auto& ci : c) p.push_back(ci.cwiseProduct(bound));
  add_shares(b, inputs, p, bound.array().square().matrix());
  return b;
}

}  // namespace isu
