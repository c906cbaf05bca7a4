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
#include <limits>
#include <vector>

#include "models/random_stream.h"

namespace isu {

class Ar1Runs {
 public:
  Ar1Runs(double a, double sigma) : a_(a), sigma_(sigma), s2_(sigma * sigma * (1.0 - a * a)) {}

  // Adds the sum over the next m values (starting with x) to `sum`; leaves x at x_m.
  void run(int m, double& x, double& sum, RandomStream& rng) const {
    if (m <= 0) return;
    const Run& r = run_constants(m);
    const double mean_S = x * r.one_minus_am / r.one_a;
    const double z1 = rng.normal(), z2 = rng.normal();
    sum += mean_S + r.l21 * z1 + r.l22 * z2;
    x = r.am * x + r.l11 * z1;
  }

 private:
  // What a run of m steps needs, which depends on m alone.
  struct Run {
    bool set = false;
    double am = 0.0, one_minus_am = 0.0, one_a = 0.0, l11 = 0.0, l21 = 0.0, l22 = 0.0;
  };

  Run compute(int m) const {
    Run r;
    r.set = true;
    const double am = std::pow(a_, m), am1 = std::pow(a_, m - 1), one_a = 1.0 - a_;
    r.am = am;
    r.one_minus_am = 1.0 - am;
    r.one_a = one_a;
    // sum_{k=1}^{m-1} a^k and a^(2k)
    const double g1 = a_ * (1.0 - am1) / one_a;
    const double g2 = a_ * a_ * (1.0 - am1 * am1) / (1.0 - a_ * a_);
    const double var_S = std::max(0.0, s2_ / (one_a * one_a) * ((m - 1) - 2.0 * g1 + g2));
    const double var_x = sigma_ * sigma_ * (1.0 - am * am);
    const double cov = s2_ / one_a * (g1 - g2);
    r.l11 = std::sqrt(std::max(var_x, 0.0));
    r.l21 = r.l11 > 0.0 ? cov / r.l11 : 0.0;
    r.l22 = std::sqrt(std::max(var_S - r.l21 * r.l21, 0.0));
    return r;
  }

  // The run constants, remembered per thread for the last (a, sigma): the runs' lengths repeat
  // (they are geometric), and their std::pow and square roots were half of isu verify. The values
  // are the same expressions', bit for bit.
  const Run& run_constants(int m) const {
    struct Memo {
      double a = std::numeric_limits<double>::quiet_NaN(), sigma = 0.0;
      std::vector<Run> runs;
    };
    thread_local Memo memo;
    thread_local Run scratch;
    if (m > 1 << 20) return scratch = compute(m);
    if (!(memo.a == a_) || memo.sigma != sigma_) {
      memo.a = a_;
      memo.sigma = sigma_;
      memo.runs.clear();
    }
    if (std::size_t(m) >= memo.runs.size()) memo.runs.resize(std::size_t(m) + 1);
    Run& r = memo.runs[std::size_t(m)];
    if (!r.set) r = compute(m);
    return r;
  }

  double a_, sigma_, s2_;
};

}  // namespace isu
