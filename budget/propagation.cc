#include "budget/propagation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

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
  // Each share is the input's power over the block's, for the three dT T^t elements and the
  // four measures built from them: a multiplication by the block's reciprocal (one division per
  // block, not per input; the shares move by an ulp at most).
  const auto measures = [](const Vec18& q) {
    Eigen::Matrix<double, 7, 1> m;
    m << q[r(0, 1)], q[r(0, 2)], q[r(1, 2)], q[r(0, 1)] + q[r(0, 2)], q[r(1, 0)] + q[r(1, 2)], q[r(2, 0)] + q[r(2, 1)],
        q[r(0, 1)] + q[r(0, 2)] + q[r(1, 2)];
    return m;
  };
  const Eigen::Matrix<double, 7, 1> total = measures(total_p);
  const Eigen::Matrix<double, 7, 1> inverse = (total.array() > 0.0).select(total.cwiseInverse(), 0.0);
  // The shares first, then the order (a share equal to round-off to another keeps the inputs'
  // order: the sort key is the share to 12 decimals, so the order does not flip with the last bit
  // of the arithmetic), then the list in that order.
  std::vector<Eigen::Matrix<double, 7, 1>> shares;
  std::vector<std::pair<long long, std::size_t>> order;  // (-key, input): ascending is the order wanted
  shares.reserve(inputs.size());
  order.reserve(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    shares.push_back(measures(p[i]).cwiseProduct(inverse));
    if (shares.back().sum() > 0.0) order.emplace_back(-std::llround(shares.back()[6] * 1e12), i);
  }
  std::sort(order.begin(), order.end());
  b.contributors.reserve(order.size());
  for (const auto& [key, i] : order) {
    const auto& share = shares[i];
    b.contributors.push_back({inputs[i].name, inputs[i].display, share[0], share[1], share[2], share[3], share[4], share[5], share[6]});
  }
}

}  // namespace

std::string SizeDisplay::text() const {
  char buf[128];
  if (over_s > 0.0) std::snprintf(buf, sizeof buf, "%.4g %s in %.4g s%s", value, unit, over_s, suffix);
  else if (*unit == '\0') std::snprintf(buf, sizeof buf, "%.4g%s", value, suffix);
  else std::snprintf(buf, sizeof buf, "%.4g %s%s", value, unit, suffix);
  return buf;
}

ErrorBlock propagate_one_sigma(const std::vector<PropagationInput>& inputs, const Eigen::MatrixXd& covariance) {
  const int n = int(inputs.size());
  // Diagonal (independent) contributions; with correlations their sum differs from the
  // total and the difference is reported as the correlation share.
  std::vector<Vec18> p;
  p.reserve(std::size_t(n));
  Vec18 sum_p = Vec18::Zero();
  for (int i = 0; i < n; ++i) {
    const double var_i = covariance.size() == 0 ? inputs[std::size_t(i)].size * inputs[std::size_t(i)].size : covariance(i, i);
    p.push_back(inputs[std::size_t(i)].J.array().square().matrix() * var_i);
    sum_p += p.back();
  }
  // Independent inputs: the output variances are the sum of the contributions (the diagonal
  // of J diag(s^2) J^t) and no n x n product is needed. Correlated: the diagonal of J C J^t.
  Vec18 var = sum_p;
  if (covariance.size() != 0) {
    Eigen::Matrix<double, 18, Eigen::Dynamic> J(18, n);
    for (int i = 0; i < n; ++i) J.col(i) = inputs[std::size_t(i)].J;
    var = (J * covariance).cwiseProduct(J).rowwise().sum();
  }
  var = var.cwiseMax(0.0);
  ErrorBlock b;
  fill_matrices(var.cwiseSqrt(), b);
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

AttainableWorstCase attainable_worst_case(const std::vector<PropagationInput>& inputs) {
  const int n = int(inputs.size());
  if (n > kMaxAttainableInputs)
    throw std::invalid_argument("attainable_worst_case: " + std::to_string(n) + " inputs; at most " +
                                std::to_string(kMaxAttainableInputs));
  AttainableWorstCase w;
  w.total_signs.assign(std::size_t(n), 1);
  if (n == 0) return w;
  // Only the dT T^t elements enter the measures: the columns of the six off-diagonal ones.
  std::vector<Eigen::Matrix<double, 6, 1>> c(static_cast<std::size_t>(n));
  const int rows[6] = {r(0, 1), r(0, 2), r(1, 0), r(1, 2), r(2, 0), r(2, 1)};
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 6; ++k) c[std::size_t(i)][k] = inputs[std::size_t(i)].J[rows[k]] * inputs[std::size_t(i)].size;
  // Gray-code walk over the signs of inputs 1..n-1 (input 0 fixed at +): one column changes per step.
  Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
  for (const auto& ci : c) v += ci;
  std::vector<int> signs(std::size_t(n), 1);
  const std::uint64_t vertices = std::uint64_t(1) << (n - 1);
  for (std::uint64_t step = 0;; ++step) {
    const double up2 = v[0] * v[0] + v[1] * v[1], east2 = v[2] * v[2] + v[3] * v[3], north2 = v[4] * v[4] + v[5] * v[5];
    const double total2 = v[0] * v[0] + v[1] * v[1] + v[3] * v[3];
    w.cone.up = std::max(w.cone.up, std::sqrt(up2));
    w.cone.east = std::max(w.cone.east, std::sqrt(east2));
    w.cone.north = std::max(w.cone.north, std::sqrt(north2));
    w.azimuth = std::max(w.azimuth, std::abs(v[3]));
    if (std::sqrt(total2) > w.total) {
      w.total = std::sqrt(total2);
      w.total_signs = signs;
    }
    if (step + 1 == vertices) break;
    // The bit that changes from Gray code step to step + 1: the lowest set bit of step + 1.
    int bit = 0;
    while (!(((step + 1) >> bit) & 1)) ++bit;
    const std::size_t i = std::size_t(bit + 1);
    v -= 2.0 * signs[i] * c[i];
    signs[i] = -signs[i];
  }
  return w;
}

}  // namespace isu
