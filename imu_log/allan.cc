#include "imu_log/allan.h"

#include <cmath>
#include <limits>
#include <optional>
#include <tuple>

#include <Eigen/Cholesky>

#include "imu_log/allan_edf.h"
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
  return allan_deviation(y, tau0, Deviation::kOverlappingAllan, TauSet::kOctave, confidence);
}

std::vector<AllanPoint> allan_deviation(const Eigen::VectorXd& y, double tau0, Deviation dev, TauSet taus, double confidence) {
  const std::size_t n = std::size_t(y.size());
  if (n < 4) throw InputError("allan", std::to_string(n) + " samples; allowed: at least 4");
  if (!(tau0 > 0.0)) throw InputError("allan", "sample time " + format_number(tau0) + " s; allowed: above 0");
  if (!(confidence > 0.0 && confidence < 1.0)) throw InputError("allan", "confidence " + format_number(confidence) + "; allowed: above 0, below 1");
  const std::vector<double> x = phase_of_rate(y, tau0);
  const int d = dev == Deviation::kOverlappingHadamard ? 3 : 2;
  std::vector<AllanPoint> out;
  for (const std::size_t m : averaging_factors(n, taus, dev)) {
    AllanPoint p;
    p.m = m;
    p.tau_s = double(m) * tau0;
    const double var = deviation_variance(x, m, tau0, dev);
    p.deviation = std::sqrt(std::max(var, 0.0));
    // The Allan variance R(n) needs is this one, for the overlapping Allan deviation (at tau0 = 1).
    const NoiseType nt = identify_noise(y, x, m, d, dev == Deviation::kOverlappingAllan ? std::optional<double>(var * tau0 * tau0) : std::nullopt);
    p.alpha = nt.alpha;
    p.noise_method = nt.method;
    p.edf = std::max(1.0, deviation_edf(dev, nt.alpha, m, n + 1));
    std::tie(p.low, p.high) = chi2_interval(p.deviation, p.edf, confidence);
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
  for (int k = 0; k < kTerms; ++k) best.terms.push_back({names[k], 0.0, 0.0, false, false, {}});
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
  // Which terms the log resolves: a term must dominate the fitted variance (half of it or more) at
  // a measured tau and be known better than to 100 %.
  const double tau_min = pts.front().tau_s, tau_max = pts.back().tau_s;
  auto share = [&](int k, double tau, double value) {
    AllanFit trial = best;
    trial.terms[std::size_t(k)].value = value;
    const double total = trial.fitted_variance(tau);
    return total > 0.0 ? basis(tau)[k] * value * value / total : 0.0;
  };
  for (int k = 0; k < kTerms; ++k) {
    AllanTerm& t = best.terms[std::size_t(k)];
    double top = 0.0;
    if (t.fitted && t.value > 0.0)
      for (const auto& p : pts) top = std::max(top, share(k, p.tau_s, t.value));
    t.resolved = t.fitted && t.value > 0.0 && top >= 0.5 && t.one_sigma < t.value;
    if (t.resolved) continue;
    // Where it would show: the tau, beyond the measured ones, at which a term of its size (its
    // value, or its one-sigma when the fit left it out) would make half the variance.
    const double size = std::max(t.value, t.one_sigma);
    const bool rises = k >= 2;  // bias instability is flat, the random walks and the ramp rise with tau
    std::optional<double> at;
    if (size > 0.0)
      for (int step = 1; step <= 120 && !at; ++step) {
        const double tau = rises ? tau_max * std::pow(10.0, 0.05 * step) : tau_min * std::pow(10.0, -0.05 * step);
        if (share(k, tau, size) >= 0.5) at = tau;
      }
    if (!rises) t.note = "not resolved: it would show below tau = " + format_number(tau_min, 3) + " s, the sample time (a faster log)";
    else if (at)
      t.note = "not resolved: it would show near tau = " + format_number(*at, 3) + " s, beyond the log's " + format_number(tau_max, 3) +
               " s; needs a log of at least " + format_number(20.0 * *at, 3) + " s";
    else t.note = "not resolved: beyond tau = " + format_number(tau_max, 3) + " s (a longer log)";
    if (t.fitted && t.value > 0.0 && top >= 0.5) t.note = "not resolved: its one-sigma is above its value (a longer log)";
  }
  return best;
}

}  // namespace isu
