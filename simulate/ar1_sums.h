#pragma once
// Exact sampling of a stationary AR(1) sequence x_{i+1} = a x_i + s e_i (s = sigma sqrt(1 - a^2))
// over a run of m steps: given x_0, the sum S = x_0 + ... + x_{m-1} and the next value x_m are
// jointly Gaussian with
//   E[S]  = x_0 (1 - a^m) / (1 - a)        E[x_m] = a^m x_0
//   var(x_m) = sigma^2 (1 - a^(2m))
//   var(S)   = s^2 / (1-a)^2  sum_{k=1}^{m-1} (1 - a^k)^2
//   cov(S, x_m) = s^2 / (1-a)  sum_{k=1}^{m-1} (a^k - a^(2k))
// (the sums in closed form below). The non-Gaussian HF noise uses it to jump from one replaced
// value to the next instead of stepping through every sample. See docs/simulation.md.
#include <algorithm>
#include <cmath>

#include "models/random_stream.h"

namespace isu {

class Ar1Runs {
 public:
  Ar1Runs(double a, double sigma) : a_(a), sigma_(sigma), s2_(sigma * sigma * (1.0 - a * a)) {}

  // Adds the sum over the next m values (starting with x) to `sum`; leaves x at x_m.
  void run(int m, double& x, double& sum, RandomStream& rng) const {
    if (m <= 0) return;
    const double am = std::pow(a_, m), am1 = std::pow(a_, m - 1), one_a = 1.0 - a_;
    const double mean_S = x * (1.0 - am) / one_a;
    // sum_{k=1}^{m-1} a^k and a^(2k)
    const double g1 = a_ * (1.0 - am1) / one_a;
    const double g2 = a_ * a_ * (1.0 - am1 * am1) / (1.0 - a_ * a_);
    const double var_S = std::max(0.0, s2_ / (one_a * one_a) * ((m - 1) - 2.0 * g1 + g2));
    const double var_x = sigma_ * sigma_ * (1.0 - am * am);
    const double cov = s2_ / one_a * (g1 - g2);
    const double l11 = std::sqrt(std::max(var_x, 0.0));
    const double l21 = l11 > 0.0 ? cov / l11 : 0.0;
    const double l22 = std::sqrt(std::max(var_S - l21 * l21, 0.0));
    const double z1 = rng.normal(), z2 = rng.normal();
    sum += mean_S + l21 * z1 + l22 * z2;
    x = am * x + l11 * z1;
  }

 private:
  double a_, sigma_, s2_;
};

}  // namespace isu
