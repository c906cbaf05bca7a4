// The relaxation of a plan design (plan_design_parts.h): fractions of the table time on the
// design points, by multiplicative updates, with the Lagrangian lower bound on any plan's time.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "calibration/plan_design_parts.h"

namespace isu::design {

Relaxation relax(const DesignMatrix& dm, const std::vector<DesignTarget>& targets, const TargetColumns& tc, bool fixed_time,
                 int max_iterations) {
  const std::size_t D = std::size_t(dm.cost_s.size());
  // The relaxation: multiplicative updates on the simplex, p-norm (p rising to 256) of the ratios
  // for targets, their sum (p = 1, A-optimal) for a fixed time.
  std::vector<double> w(D, 1.0 / double(D));
  double best_time = INFINITY, lower = 0.0;
  std::vector<double> best_w = w;
  int iterations = 0;
  const std::vector<double> powers = fixed_time ? std::vector<double>{1.0} : std::vector<double>{1.0, 4.0, 16.0, 64.0, 256.0};
  const int per_stage = std::max(10, max_iterations / int(powers.size()));
  for (const double p : powers) {
    double step = 1.0;  // the fraction of the multiplicative step taken
    if (!fixed_time && std::isfinite(best_time) && best_time - lower <= 1e-3 * best_time) break;
    Evaluation e = evaluate(information(dm, w, true), targets, tc);
    for (int it = 0; it < per_stage && e.ok; ++it, ++iterations) {
      const double phi = fixed_time ? std::accumulate(e.h.begin(), e.h.end(), 0.0) : p_norm(e.h, p);
      const std::vector<double> lambda = fixed_time ? std::vector<double>(e.h.size(), 1.0) : p_weights(e.h, p);
      const std::vector<double> g = descent(dm, e, lambda, targets, tc, true);
      // ψ = Σ λ_k h_k is homogeneous of degree -1 in w, so Σ_d w_d g_d = ψ, and its minimum over
      // the simplex is at least 2ψ - max_d g_d (convexity); for targets, max_k h_k >= ψ's minimum.
      double psi = 0.0;
      for (std::size_t k = 0; k < e.h.size(); ++k) psi += lambda[k] * e.h[k];
      const double gmax = *std::max_element(g.begin(), g.end());
      lower = std::max(lower, 2.0 * psi - gmax);
      const double value = fixed_time ? phi : *std::max_element(e.h.begin(), e.h.end());
      if (value < best_time) best_time = value, best_w = w;
      if (gmax <= psi * (1.0 + 1e-6)) break;  // optimal for this stage
      // Certified to within 0.1 % of the best possible: the rounding cannot use more.
      if (!fixed_time && std::isfinite(best_time) && best_time - lower <= 1e-3 * best_time) break;
      // w_d <- w_d (g_d / ψ)^(1/2): the classic multiplicative step (monotone for A-optimality);
      // for the p-norm a fraction of it, halved while it does not lower the stage's objective.
      // The fraction that last worked is where the next step starts (doubled): at a high p most
      // full steps overshoot, and each halving is a full evaluation.
      std::vector<double> full(D), next(D);
      double sum = 0.0;
      for (std::size_t d = 0; d < D; ++d) sum += full[d] = w[d] * std::sqrt(std::max(g[d], 0.0) / psi);
      for (auto& v : full) v /= sum;
      bool moved = false;
      for (int half = 0; half < 30 && !moved; ++half, step *= 0.5) {
        for (std::size_t d = 0; d < D; ++d) next[d] = w[d] + step * (full[d] - w[d]);
        Evaluation en = evaluate(information(dm, next, true), targets, tc);
        const double phin = en.ok ? (fixed_time ? std::accumulate(en.h.begin(), en.h.end(), 0.0) : p_norm(en.h, p)) : INFINITY;
        if (phin <= phi) {
          w = next;
          e = std::move(en);
          moved = true;
        }
      }
      if (!moved) break;  // no step lowers it: as optimal as this stage gets
      step = std::min(1.0, 4.0 * step);  // the loop halved it once more after the success
    }
  }
  Relaxation r;
  r.w = best_w;
  r.best_time = best_time;
  r.lower_bound = std::min(lower, best_time);
  r.iterations = iterations;
  return r;
}

}  // namespace isu::design
