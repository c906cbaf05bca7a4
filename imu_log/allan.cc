#include "imu_log/allan.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <boost/math/distributions/chi_squared.hpp>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr int kTerms = 5;

// The basis of the Allan variance in the squares of (Q, N, B, K, R).
Eigen::Matrix<double, 1, kTerms> basis(double tau) {
  Eigen::Matrix<double, 1, kTerms> b;
  b << 3.0 / (tau * tau), 1.0 / tau, 2.0 * std::log(2.0) / unit::kPi, tau / 3.0, tau * tau / 2.0;
  return b;
}

}  // namespace

std::vector<AllanPoint> overlapping_allan(const Eigen::VectorXd& y, double tau0, double confidence) {
  const std::size_t n = std::size_t(y.size());
  if (n < 4) throw InputError("allan", std::to_string(n) + " samples; allowed: at least 4");
  if (!(tau0 > 0.0)) throw InputError("allan", "sample time " + format_number(tau0) + " s; allowed: above 0");
  // Phase (integrated rate) of the mean-removed samples: the deviation does not see a constant.
  const double mean = y.mean();
  std::vector<double> theta(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) theta[i + 1] = theta[i] + (y[Eigen::Index(i)] - mean) * tau0;
  std::vector<AllanPoint> out;
  const double M = double(n + 1);
  for (std::size_t m = 1; 4 * m <= n; m *= 2) {
    const std::size_t terms = n + 1 - 2 * m;
    double s = 0.0;
    for (std::size_t k = 0; k < terms; ++k) {
      const double d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
      s += d * d;
    }
    const double tau = double(m) * tau0;
    const double var = s / (2.0 * tau * tau * double(terms));
    AllanPoint p;
    p.m = m;
    p.tau_s = tau;
    p.deviation = std::sqrt(var);
    const double md = double(m);
    p.edf = std::max(1.0, (3.0 * (M - 1.0) / (2.0 * md) - 2.0 * (M - 2.0) / M) * 4.0 * md * md / (4.0 * md * md + 5.0));
    const boost::math::chi_squared chi(p.edf);
    const double a = 0.5 * (1.0 - confidence);
    p.low = std::sqrt(var * p.edf / boost::math::quantile(chi, 1.0 - a));
    p.high = std::sqrt(var * p.edf / boost::math::quantile(chi, a));
    out.push_back(p);
  }
  return out;
}

double overlapping_allan_direct(const Eigen::VectorXd& y, double tau0, std::size_t m) {
  const std::size_t n = std::size_t(y.size());
  const std::size_t count = n + 1 - 2 * m;
  double s = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    double a = 0.0, b = 0.0;
    for (std::size_t j = 0; j < m; ++j) {
      a += y[Eigen::Index(k + j)];
      b += y[Eigen::Index(k + m + j)];
    }
    const double d = (b - a) / double(m);
    s += d * d;
  }
  (void)tau0;  // the averages' difference does not depend on the sample time
  return std::sqrt(s / (2.0 * double(count)));
}

double AllanFit::fitted_variance(double tau) const {
  const auto b = basis(tau);
  double v = 0.0;
  for (int i = 0; i < kTerms; ++i) v += b[i] * terms[std::size_t(i)].value * terms[std::size_t(i)].value;
  return v;
}

AllanFit fit_allan_terms(const std::vector<AllanPoint>& pts) {
  const int n = int(pts.size());
  if (n < 2) throw InputError("allan", std::to_string(n) + " Allan points; allowed: at least 2 for a fit (a longer log)");
  Eigen::MatrixXd A(n, kTerms);
  Eigen::VectorXd y(n), w(n);
  for (int i = 0; i < n; ++i) {
    const double v = pts[std::size_t(i)].deviation * pts[std::size_t(i)].deviation;
    A.row(i) = basis(pts[std::size_t(i)].tau_s);
    y[i] = v;
    w[i] = v > 0.0 ? pts[std::size_t(i)].edf / (2.0 * v * v) : 0.0;  // var(sigma^2 estimate) = 2 sigma^4 / edf
  }
  AllanFit best;
  best.chi2 = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;
  Eigen::MatrixXd best_cov;
  int best_mask = 0;
  for (int mask = 1; mask < (1 << kTerms); ++mask) {
    std::vector<int> cols;
    for (int k = 0; k < kTerms; ++k)
      if (mask >> k & 1) cols.push_back(k);
    const int p = int(cols.size());
    if (p > n) continue;
    Eigen::MatrixXd As(n, p);
    for (int c = 0; c < p; ++c) As.col(c) = A.col(cols[std::size_t(c)]);
    const Eigen::MatrixXd AtW = As.transpose() * w.asDiagonal();
    const Eigen::MatrixXd N = AtW * As;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(N);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-14)) continue;
    const Eigen::VectorXd x = ldlt.solve(AtW * y);
    if ((x.array() < 0.0).any()) continue;
    const Eigen::VectorXd r = As * x - y;
    const double chi2 = r.dot(w.asDiagonal() * r);
    if (chi2 < best.chi2 * (1.0 - 1e-12)) {
      best.chi2 = chi2;
      best.dof = n - p;
      best_x = x;
      best_cov = ldlt.solve(Eigen::MatrixXd::Identity(p, p));
      best_mask = mask;
    }
  }
  const char* names[kTerms] = {"quantization", "random_walk", "bias_instability", "rate_random_walk", "rate_ramp"};
  for (int k = 0; k < kTerms; ++k) best.terms.push_back({names[k], 0.0, 0.0, false});
  if (!best_x.size()) return best;
  // The scatter beyond the weights' own, when the model fits worse than they say.
  const double scale = best.dof > 0 ? std::max(1.0, best.chi2 / best.dof) : 1.0;
  int c = 0;
  for (int k = 0; k < kTerms; ++k) {
    if (!(best_mask >> k & 1)) continue;
    AllanTerm& t = best.terms[std::size_t(k)];
    t.fitted = true;
    t.value = std::sqrt(best_x[c]);
    const double var_sq = best_cov(c, c) * scale;  // of the square
    t.one_sigma = t.value > 0.0 ? std::sqrt(var_sq) / (2.0 * t.value) : std::sqrt(std::sqrt(var_sq));
    ++c;
  }
  return best;
}

}  // namespace isu
