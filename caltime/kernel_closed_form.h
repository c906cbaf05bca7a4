#pragma once
// Closed forms of the Appendix A noise integrals for the spectra's own terms, when the sensor loop
// is taken as flat (the source's curves): a kernel written as
//   K(f) = scale * sum_j a_j cos(w_j f) / f^2,   sum_j a_j = 0
// (the boxcar average's sinc^2(pi f dt), a = {1, -1}, w = {0, 2 pi dt}; the Allan kernel's
// 2 sin^4(pi f tau) / (pi f tau)^2, a = {3, -4, 1}, w = {0, 2 pi tau, 4 pi tau}) against
//   a power law c f^p on [f_a, f_b]:
//     below f_s = 1 / max w: the kernel's Taylor series, sum_k (-1)^k f^(2k-2) / (2k)! sum_j a_j w_j^2k,
//       each term a power integral (12 terms: x^24 / 24! at x = w f <= 1);
//     above: per term, c w^(1-p) int x^(p-2) cos x dx over [w f_a, w f_b] (x = w f): the power series
//       of cos up to x = 6, and beyond, Re of int_X^inf x^q e^{ix} dx = X^(q+1) e^{iX} G(q+1, -iX), G the
//       Legendre continued fraction of the upper incomplete gamma function, e^z z^-s Gamma(s, z) (modified
//       Lentz), valid for every real exponent, integer or not;
//   a first-order term P0 / (1 + (f/fc)^2) on [0, inf): by partial fractions
//     scale P0 [-(pi/2) sum_j a_j w_j - (pi / (2 fc)) sum_j a_j e^(-w_j fc)]
//     = -(pi / (2 fc)) scale P0 sum_j a_j (e^(-w_j fc) - 1 + w_j fc), the last summed as its series for small w fc.
// docs/caltime.md gives the derivation; tests/test_caltime.cc checks them against the quadrature.
#include <vector>

namespace isu {

struct CosTerm {
  double a;      // weight
  double omega;  // rad per Hz: cos(omega f)
};

struct CosineSumKernel {
  double scale = 1.0;
  std::vector<CosTerm> terms;  // sum of a is 0
};

// int_{f_a}^{f_b} K(f) c f^p df, 0 <= f_a < f_b <= inf; the caller ensures it converges (p above
// the kernel's order at 0 when f_a = 0, p < 1 when f_b = inf).
double power_law_against_kernel(const CosineSumKernel& K, double c, double p, double f_a, double f_b);

// int_0^inf K(f) P0 / (1 + (f/fc)^2) df.
double first_order_against_kernel(const CosineSumKernel& K, double P0, double fc_hz);

}  // namespace isu
