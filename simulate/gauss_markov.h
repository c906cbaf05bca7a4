#pragma once
/// \file
/// First-order Gauss-Markov noise (6 dB/octave above its half-power frequency f_c):
///   dx/dt = -x / tau + w,   tau = 1 / (2 pi f_c),   stationary variance sigma^2.
/// Over an interval of length D, with a = exp(-D / tau), the end value and the integral,
/// given the start value x0, are jointly Gaussian (exact; no stepping inside the interval):
///   E[x1]   = a x0                    var(x1) = sigma^2 (1 - a^2)
///   E[I]    = tau (1 - a) x0          var(I)  = sigma^2 tau^2 (2 D / tau - 3 + 4 a - a^2)
///                                     cov(x1, I) = sigma^2 tau (1 - a)^2
/// For the estimators, the stationary covariance of the integrals over intervals j and k:
///   var(I)          = 2 sigma^2 tau^2 (D / tau - 1 + a)
///   cov(I_j, I_k)   = sigma^2 tau^2 (1 - a)^2 a^(|j - k| - 1),   j != k.
/// See docs/simulation.md.
#include <algorithm>
#include <cmath>

#include "models/random_stream.h"

namespace isu {

/// A first-order Gauss-Markov process: stationary rms sigma, correlation time tau_s.
struct GaussMarkov {
  double sigma = 0.0;  ///< stationary rms
  double tau_s = 1.0;  ///< correlation time, 1 / (2 pi f_c)

  /// Whether the process has any power.
  bool active() const { return sigma > 0.0; }
  /// A draw from the stationary distribution.
  double stationary_draw(RandomStream& rng) const { return sigma * rng.normal(); }
};

/// The exact one-interval transition of a GaussMarkov process, set up once per interval length.
class GaussMarkovInterval {
 public:
  /// The transition of `p` over an interval of `D` seconds.
  GaussMarkovInterval(const GaussMarkov& p, double D) {
    const double a = std::exp(-D / p.tau_s), s2 = p.sigma * p.sigma, tau = p.tau_s;
    const double one_minus_a = -std::expm1(-D / p.tau_s);
    a_ = a;
    int_gain_ = tau * one_minus_a;
    const double v1 = s2 * one_minus_a * (1.0 + a);
    const double vI = s2 * tau * tau * conditional_integral_shape(D / tau);
    const double c = s2 * tau * one_minus_a * one_minus_a;
    // Cholesky of [[v1, c], [c, vI]].
    l11_ = std::sqrt(std::max(v1, 0.0));
    l21_ = l11_ > 0.0 ? c / l11_ : 0.0;
    l22_ = std::sqrt(std::max(vI - l21_ * l21_, 0.0));
    var_integral_ = s2 * tau * tau * stationary_integral_shape(D / tau);
    cov_next_ = s2 * tau * tau * one_minus_a * one_minus_a;
  }

  /// Advances x over the interval and returns the integral of x over it.
  double step(double& x, RandomStream& rng) const {
    const double z1 = rng.normal(), z2 = rng.normal();
    const double integral = int_gain_ * x + l21_ * z1 + l22_ * z2;
    x = a_ * x + l11_ * z1;
    return integral;
  }

  /// Stationary covariance of the integrals over intervals j and k, |j - k| = lag.
  double integral_covariance(int lag) const {
    if (lag == 0) return var_integral_;
    return cov_next_ * std::pow(a_, lag - 1);
  }

 private:
  /// 2x - 3 + 4 e^-x - e^-2x and 2 (x - 1 + e^-x): for small x = D / tau (gyro noise has
  /// x ~ 1e-3) the closed forms cancel catastrophically, so their Taylor series are used.
  static double conditional_integral_shape(double x) {
    if (x > 0.1) return 2.0 * x - 3.0 + 4.0 * std::exp(-x) - std::exp(-2.0 * x);
    double sum = 0.0, term = 1.0;  // term = (-x)^n / n!
    for (int n = 1; n <= 12; ++n) {
      term *= -x / n;
      if (n >= 3) sum += term * (4.0 - std::ldexp(1.0, n));
    }
    return sum;
  }
  static double stationary_integral_shape(double x) {
    if (x > 0.1) return 2.0 * (x - 1.0 + std::exp(-x));
    double sum = 0.0, term = 1.0;
    for (int n = 1; n <= 12; ++n) {
      term *= -x / n;
      if (n >= 2) sum += 2.0 * term;
    }
    return sum;
  }

  double a_ = 0.0, int_gain_ = 0.0, l11_ = 0.0, l21_ = 0.0, l22_ = 0.0;
  double var_integral_ = 0.0, cov_next_ = 0.0;
};

}  // namespace isu
