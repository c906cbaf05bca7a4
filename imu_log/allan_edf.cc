#include "imu_log/allan_edf.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/binomial.hpp>

#include "models/input_error.h"

namespace isu {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// ---- Noise identification ----

std::vector<double> averages(const Eigen::VectorXd& y, std::size_t m) {
  const std::size_t count = std::size_t(y.size()) / m;
  std::vector<double> z(count);
  for (std::size_t k = 0; k < count; ++k) z[k] = y.segment(Eigen::Index(k * m), Eigen::Index(m)).mean();
  return z;
}

// The residual of a least-squares line (the rate's drift, which is not noise).
void remove_line(std::vector<double>& z) {
  const double n = double(z.size());
  double st = 0.0, sz = 0.0, stt = 0.0, stz = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double t = double(i);
    st += t, sz += z[i], stt += t * t, stz += t * z[i];
  }
  const double det = n * stt - st * st;
  const double b = det != 0.0 ? (n * stz - st * sz) / det : 0.0, a = (sz - b * st) / n;
  for (std::size_t i = 0; i < z.size(); ++i) z[i] -= a + b * double(i);
}

double lag1_autocorrelation(const std::vector<double>& z) {
  double mean = 0.0;
  for (const double v : z) mean += v;
  mean /= double(z.size());
  double a = 0.0, b = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double v = z[i] - mean;
    b += v * v;
    if (i + 1 < z.size()) a += v * (z[i + 1] - mean);
  }
  return b > 0.0 ? a / b : 0.0;
}

// Howe, Beard, Greenhall and Riley (2000), Table 3: the expected B1 ratio for Nz averages and the
// exponent mu of the Allan variance's tau^mu.
double b1_theory(double n, int mu) {
  switch (mu) {
    case 2: return n * (n + 1.0) / 6.0;
    case 1: return n / 2.0;
    case 0: return n * std::log(n) / (2.0 * (n - 1.0) * std::log(2.0));
    case -1: return 1.0;
    case -2: return (n * n - 1.0) / (1.5 * n * (n - 1.0));
    default: return n * (1.0 - std::pow(n, double(mu))) / (2.0 * (n - 1.0) * (1.0 - std::pow(2.0, double(mu))));
  }
}
int mu_of_alpha(int alpha) { return alpha >= 1 ? -2 : -alpha - 1; }

}  // namespace

std::optional<double> unit_power_law_variance(Deviation dev, int alpha, std::size_t m);

namespace {

// R(n) = Mod sigma^2 / sigma^2 expected for white phase (exact, discrete), flicker phase (bandwidth
// at the Nyquist frequency, SP 1065) and white rate (exact, discrete).
double r_white_phase(std::size_t m) {
  return *unit_power_law_variance(Deviation::kModifiedAllan, 2, m) / *unit_power_law_variance(Deviation::kOverlappingAllan, 2, m);
}
double r_flicker_phase(std::size_t m) {
  return (3.0 * std::log(256.0 / 27.0) / (8.0 * kPi * kPi)) / ((1.038 + 3.0 * std::log(kPi * double(m))) / (4.0 * kPi * kPi));
}
double r_white_rate(std::size_t m) {
  return *unit_power_law_variance(Deviation::kModifiedAllan, 0, m) / *unit_power_law_variance(Deviation::kOverlappingAllan, 0, m);
}

}  // namespace

NoiseType identify_noise(const Eigen::VectorXd& y, std::size_t m, int d) { return identify_noise(y, phase_of_rate(y, 1.0), m, d); }

NoiseType identify_noise(const Eigen::VectorXd& y, const std::vector<double>& x, std::size_t m, int d, std::optional<double> allan_variance) {
  const int lowest = d == 3 ? -4 : -2;
  NoiseType nt;
  // R(n) from every sample (the ratio of the modified to the Allan variance at m, either in any
  // unit of time): it tells phase noise from rate noise, and white from flicker phase, far better
  // than a few averages can.
  std::optional<double> r_n;
  if (m >= 2 && std::size_t(y.size()) >= 3 * m + 2) {
    const double avar = allan_variance ? *allan_variance : deviation_variance(x, m, 1.0, Deviation::kOverlappingAllan);
    if (avar > 0.0) r_n = deviation_variance(x, m, 1.0, Deviation::kModifiedAllan) / avar;
  }
  // Rate noise: white, flicker or random walk by R(n) (0.5, about 0.67, about 0.82 for large m; the
  // exact discrete ratios for white and random-walk rate), the boundaries their geometric means.
  auto rate_noise_by_r = [&](int from_acf) {
    if (!r_n || from_acf < -2) return from_acf;
    const double white = r_white_rate(m);
    const double walk = *unit_power_law_variance(Deviation::kModifiedAllan, -2, m) / *unit_power_law_variance(Deviation::kOverlappingAllan, -2, m);
    const double flicker = std::sqrt(white * walk);  // between the two, as the asymptotic 0.67 lies between 0.5 and 0.82
    if (*r_n < std::sqrt(white * flicker)) return 0;
    if (*r_n < std::sqrt(flicker * walk)) return -1;
    return -2;
  };
  auto white_or_flicker_phase = [&]() {
    if (!r_n) return 2;
    return *r_n > std::sqrt(r_white_phase(m) * r_flicker_phase(m)) ? 1 : 2;
  };
  std::vector<double> z = averages(y, m);
  if (z.size() >= 30) {
    remove_line(z);
    for (int diffs = 0;; ++diffs) {
      const double r1 = lag1_autocorrelation(z);
      const double rho = r1 / (1.0 + r1);
      if (rho < 0.25 || diffs >= d) {
        nt.alpha_estimate = -2.0 * (rho + diffs);
        nt.alpha = int(-std::lround(2.0 * rho)) - 2 * diffs;
        nt.method = "lag-1 acf";
        break;
      }
      for (std::size_t i = 0; i + 1 < z.size(); ++i) z[i] = z[i + 1] - z[i];
      z.pop_back();
    }
    // Phase or rate noise, and white or flicker phase, by R(n): the lag-1 acf of a few dozen
    // averages confuses them, R(n) from every sample does not.
    if (r_n) {
      const bool phase = *r_n < std::sqrt(r_flicker_phase(m) * r_white_rate(m));
      if (phase) nt.alpha = white_or_flicker_phase();
      else nt.alpha = rate_noise_by_r(std::min(nt.alpha, 0));
      nt.method = "lag-1 acf and R(n)";
    }
  } else if (z.size() >= 3) {
    if (r_n && *r_n < std::sqrt(r_flicker_phase(m) * r_white_rate(m))) {
      // Phase noise by R(n), white or flicker.
      nt.alpha = white_or_flicker_phase();
      nt.method = "R(n)";
    } else {
      // Rate noise: B1, the standard variance of the averages over their (non-overlapping) Allan
      // variance, against its expectation for each power law; the boundary between two laws is the
      // geometric mean of their expectations.
      const double n = double(z.size());
      double mean = 0.0;
      for (const double v : z) mean += v;
      mean /= n;
      double s2 = 0.0, a2 = 0.0;
      for (std::size_t i = 0; i < z.size(); ++i) {
        s2 += (z[i] - mean) * (z[i] - mean);
        if (i + 1 < z.size()) a2 += (z[i + 1] - z[i]) * (z[i + 1] - z[i]);
      }
      s2 /= n - 1.0;
      a2 /= 2.0 * (n - 1.0);
      const double b1 = a2 > 0.0 ? s2 / a2 : 1.0;
      std::vector<int> alphas = {0, -1, -2};
      if (d == 3) alphas.insert(alphas.end(), {-3, -4});
      int pick = alphas.back();
      for (std::size_t k = 0; k + 1 < alphas.size(); ++k) {
        const double lo = b1_theory(n, mu_of_alpha(alphas[k])), hi = b1_theory(n, mu_of_alpha(alphas[k + 1]));
        if (b1 < std::sqrt(lo * hi)) {
          pick = alphas[k];
          break;
        }
      }
      nt.alpha = pick;
      nt.method = r_n ? "R(n) and B1" : "B1";
    }
    nt.alpha_estimate = nt.alpha;
  } else {
    nt.method = "none";
    nt.alpha = 0;
  }
  nt.alpha = std::clamp(nt.alpha, lowest, 2);
  return nt;
}

namespace {

// ---- Greenhall's edf (Greenhall and Riley 2003, equations 7 to 13, Tables 1 to 3) ----

double sw(double t, int alpha) {
  const double a = std::abs(t);
  switch (alpha) {
    case 2: return -a;
    case 1: return t == 0.0 ? 0.0 : t * t * std::log(a);
    case 0: return a * a * a;
    case -1: return t == 0.0 ? 0.0 : std::pow(t, 4) * std::log(a);
    case -2: return std::pow(a, 5);
    case -3: return t == 0.0 ? 0.0 : std::pow(t, 6) * std::log(a);
    case -4: return std::pow(a, 7);
  }
  return 0.0;
}

double sx(double t, double F, int alpha) {
  if (std::isinf(F)) return sw(t, alpha + 2);
  return F * F * (2.0 * sw(t, alpha) - sw(t - 1.0 / F, alpha) - sw(t + 1.0 / F, alpha));
}

double sz(double t, double F, int alpha, int d) {
  switch (d) {
    case 1: return 2.0 * sx(t, F, alpha) - sx(t - 1.0, F, alpha) - sx(t + 1.0, F, alpha);
    case 2:
      return 6.0 * sx(t, F, alpha) - 4.0 * (sx(t - 1.0, F, alpha) + sx(t + 1.0, F, alpha)) + sx(t - 2.0, F, alpha) + sx(t + 2.0, F, alpha);
    default:
      return 20.0 * sx(t, F, alpha) - 15.0 * (sx(t - 1.0, F, alpha) + sx(t + 1.0, F, alpha)) +
             6.0 * (sx(t - 2.0, F, alpha) + sx(t + 2.0, F, alpha)) - sx(t - 3.0, F, alpha) - sx(t + 3.0, F, alpha);
  }
}

double basic_sum(double J, double M, double S, double F, int alpha, int d) {
  double s = std::pow(sz(0.0, F, alpha, d), 2) + (1.0 - J / M) * std::pow(sz(J / S, F, alpha, d), 2);
  for (int j = 1; j < int(J); ++j) s += 2.0 * (1.0 - double(j) / M) * std::pow(sz(double(j) / S, F, alpha, d), 2);
  return s;
}

// Tables 1 (modified) and 2 (unmodified): (a0, a1) for alpha = 2 .. -4 (rows) and d = 1 .. 3.
struct A01 {
  double a0, a1;
};
A01 table1(int alpha, int d) {
  static const A01 t[7][3] = {{{2.0 / 3, 1.0 / 3}, {7.0 / 9, 1.0 / 2}, {22.0 / 25, 2.0 / 3}},
                              {{0.840, 0.345}, {0.997, 0.616}, {1.141, 0.843}},
                              {{1.079, 0.368}, {1.033, 0.607}, {1.184, 0.848}},
                              {{0, 0}, {1.048, 0.534}, {1.180, 0.816}},
                              {{0, 0}, {1.302, 0.535}, {1.175, 0.777}},
                              {{0, 0}, {0, 0}, {1.194, 0.703}},
                              {{0, 0}, {0, 0}, {1.489, 0.702}}};
  return t[2 - alpha][d - 1];
}
A01 table2(int alpha, int d) {
  static const A01 t[7][3] = {{{3.0 / 2, 1.0 / 2}, {35.0 / 18, 1.0}, {231.0 / 100, 3.0 / 2}},
                              {{78.6, 25.2}, {790.0, 410.0}, {9950.0, 6520.0}},
                              {{2.0 / 3, 1.0 / 6}, {2.0 / 3, 1.0 / 3}, {7.0 / 9, 1.0 / 2}},
                              {{0, 0}, {0.852, 0.375}, {0.997, 0.617}},
                              {{0, 0}, {1.079, 0.368}, {1.033, 0.607}},
                              {{0, 0}, {0, 0}, {1.053, 0.553}},
                              {{0, 0}, {0, 0}, {1.302, 0.535}}};
  return t[2 - alpha][d - 1];
}
A01 table3(int d) {  // alpha = 1: (b0, b1)
  static const A01 t[3] = {{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}};
  return t[d - 1];
}

}  // namespace

double greenhall_edf(int alpha, int d, std::size_t m_count, std::size_t N_count, bool overlapping, bool modified) {
  if (!(alpha + 2 * d > 1) || alpha > 2 || alpha < -4 || d < 1 || d > 3)
    throw InputError("allan", "no edf for alpha " + std::to_string(alpha) + " with d = " + std::to_string(d) + "; allowed: alpha + 2d > 1");
  const double m = double(m_count), N = double(N_count);
  const double F = modified ? 1.0 : m;
  const double S = overlapping ? m : 1.0;
  const double L = m / F + m * d;
  const double M = 1.0 + std::floor(S * (N - L) / m);
  if (!(M >= 1.0)) return 1.0;  // too few points for one term: the least edf
  const double J = std::min(M, (d + 1) * S);
  const double Jmax = 100.0;
  const double r = M / S;
  double inv = 0.0;
  if (modified) {
    if (J <= Jmax) inv = basic_sum(J, M, S, 1.0, alpha, d) / (std::pow(sz(0.0, 1.0, alpha, d), 2) * M);
    else if (r > d + 1) {
      const A01 a = table1(alpha, d);
      inv = (a.a0 - a.a1 / r) / r;
    } else {
      const double mp = Jmax / r;
      inv = basic_sum(Jmax, Jmax, mp, 1.0, alpha, d) / (std::pow(sz(0.0, 1.0, alpha, d), 2) * Jmax);
    }
  } else if (alpha <= 0) {
    if (J <= Jmax) {
      const double mp = m * (d + 1) <= Jmax ? m : kInf;
      inv = basic_sum(J, M, S, mp, alpha, d) / (std::pow(sz(0.0, mp, alpha, d), 2) * M);
    } else if (r > d + 1) {
      const A01 a = table2(alpha, d);
      inv = (a.a0 - a.a1 / r) / r;
    } else {
      const double mp = Jmax / r;
      inv = basic_sum(Jmax, Jmax, mp, kInf, alpha, d) / (std::pow(sz(0.0, kInf, alpha, d), 2) * Jmax);
    }
  } else if (alpha == 1) {
    if (J <= Jmax) inv = basic_sum(J, M, S, m, 1, d) / (std::pow(sz(0.0, m, 1, d), 2) * M);
    else {
      const A01 b = table3(d);
      const double c = std::pow(b.a0 + b.a1 * std::log(m), 2);
      if (r > d + 1) {
        const A01 a = table2(1, d);
        inv = (a.a0 - a.a1 / r) / (c * r);
      } else {
        const double mp = Jmax / r;
        inv = basic_sum(Jmax, Jmax, mp, mp, 1, d) / (c * Jmax);
      }
    }
  } else {  // alpha = 2, unmodified
    const double K = std::ceil(r);
    if (K <= d) {
      // Too few terms for the paper's closed form: the basic sum itself, exact for white phase.
      inv = basic_sum(J, M, S, m, 2, d) / (std::pow(sz(0.0, m, 2, d), 2) * M);
    } else {
      const double a0 = boost::math::binomial_coefficient<double>(unsigned(4 * d), unsigned(2 * d)) /
                        std::pow(boost::math::binomial_coefficient<double>(unsigned(2 * d), unsigned(d)), 2);
      const double a1 = d / 2.0;
      inv = (a0 - a1 / r) / M;
    }
  }
  return inv > 0.0 ? 1.0 / inv : 1.0;
}

namespace {

// The deviation's filter on the phase at m (oadev: 1, -2, 1 at 0, m, 2m; mdev: that summed over m
// shifts; ohdev: -1, 3, -3, 1 at 0, m, 2m, 3m).
std::vector<double> phase_filter(Deviation dev, std::size_t m) {
  std::vector<double> a;
  switch (dev) {
    case Deviation::kOverlappingAllan:
    case Deviation::kTotal:
      a.assign(2 * m + 1, 0.0);
      a[0] = 1.0, a[m] = -2.0, a[2 * m] = 1.0;
      break;
    case Deviation::kModifiedAllan:
      a.assign(3 * m, 0.0);
      for (std::size_t s = 0; s < m; ++s) a[s] += 1.0, a[s + m] -= 2.0, a[s + 2 * m] += 1.0;
      break;
    case Deviation::kOverlappingHadamard:
      a.assign(3 * m + 1, 0.0);
      a[0] = -1.0, a[m] = 3.0, a[2 * m] = -3.0, a[3 * m] = 1.0;
      break;
  }
  return a;
}

// The filter on the driving white noise for a discrete power law: white phase (alpha 2) drives the
// phase itself; white rate (0) its increments; random-walk rate (-2) the increments of those; -4 once
// more. A filter whose coefficients sum to zero carried one summation further is (minus) its tail sums.
std::optional<std::vector<double>> driving_filter(std::vector<double> a, int alpha) {
  int sums = alpha == 2 ? 0 : alpha == 0 ? 1 : alpha == -2 ? 2 : alpha == -4 ? 3 : -1;
  if (sums < 0) return std::nullopt;  // flicker: no exact discrete form
  for (int s = 0; s < sums; ++s) {
    if (a.size() < 2) return std::nullopt;  // a filter this short has no summation to carry
    std::vector<double> b(a.size() - 1, 0.0);
    double tail = 0.0;
    for (std::size_t k = a.size() - 1; k >= 1; --k) {
      tail += a[k];
      b[k - 1] = tail;
    }
    a = b;
  }
  return a;
}

}  // namespace

std::optional<double> discrete_edf(Deviation dev, int alpha, std::size_t m, std::size_t N) {
  const std::vector<double> a = phase_filter(dev, m);
  if (N < a.size() + 1) return std::nullopt;
  const auto b = driving_filter(a, alpha);
  if (!b) return std::nullopt;
  const double M = double(N - a.size() + 1);  // the number of terms of the estimate
  // The terms' autocovariance c_k = Σ b_j b_{j+k} (unit white drive); the estimate's relative
  // variance 2 Σ_k (1 - |k|/M) c_k² / (M c_0²) is 2 / edf.
  const std::size_t L = b->size();
  double c0 = 0.0, sum = 0.0;
  for (std::size_t k = 0; k < L; ++k) {
    double c = 0.0;
    for (std::size_t j = 0; j + k < L; ++j) c += (*b)[j] * (*b)[j + k];
    if (k == 0) {
      c0 = c;
      sum += c * c;
    } else if (double(k) < M) {
      sum += 2.0 * (1.0 - double(k) / M) * c * c;
    }
  }
  if (!(c0 > 0.0)) return std::nullopt;
  return M * c0 * c0 / sum;
}

std::optional<double> unit_power_law_variance(Deviation dev, int alpha, std::size_t m) {
  const auto b = driving_filter(phase_filter(dev, m), alpha);
  if (!b) return std::nullopt;
  double c0 = 0.0;
  for (const double v : *b) c0 += v * v;
  const double tau2 = double(m) * double(m);
  switch (dev) {
    case Deviation::kOverlappingAllan:
    case Deviation::kTotal: return c0 / (2.0 * tau2);
    case Deviation::kModifiedAllan: return c0 / (2.0 * double(m) * double(m) * tau2);
    case Deviation::kOverlappingHadamard: return c0 / (6.0 * tau2);
  }
  return std::nullopt;
}

double deviation_edf(Deviation dev, int alpha, std::size_t m, std::size_t N) {
  // Sampled rate data: for the power laws that have one, the exact edf of the discrete estimate
  // (Greenhall's continuous-time model, with the phase averaged over tau0 or over tau, differs from
  // it by up to 35 % below m = 16); for flicker noise and at large m, Greenhall's algorithm.
  if (dev != Deviation::kTotal && m <= kDiscreteEdfMaxM)
    if (const auto e = discrete_edf(dev, alpha, m, N)) return *e;
  switch (dev) {
    case Deviation::kOverlappingAllan: return greenhall_edf(std::max(alpha, -2), 2, m, N, true, false);
    case Deviation::kModifiedAllan: return greenhall_edf(std::max(alpha, -2), 2, m, N, true, true);
    case Deviation::kOverlappingHadamard: return greenhall_edf(std::max(alpha, -4), 3, m, N, true, false);
    case Deviation::kTotal: {
      // NIST SP 1065 Table 7: edf = b (T / tau) - c for white, flicker and random-walk rate; for
      // phase noise the total deviation is the Allan deviation's, and so is its edf.
      const double ratio = double(N) / double(m);
      if (alpha == 0) return 1.50 * ratio;
      if (alpha == -1) return 1.17 * ratio - 0.22;
      if (alpha <= -2) return 0.93 * ratio - 0.36;
      return greenhall_edf(alpha, 2, m, N, true, false);
    }
  }
  return 1.0;
}

std::pair<double, double> chi2_interval(double deviation, double edf, double confidence) {
  const boost::math::chi_squared chi(std::max(edf, 1e-3));
  const double a = 0.5 * (1.0 - confidence);
  const double var = deviation * deviation;
  return {std::sqrt(var * edf / boost::math::quantile(chi, 1.0 - a)), std::sqrt(var * edf / boost::math::quantile(chi, a))};
}

}  // namespace isu
