#include "caltime/kernel_closed_form.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

namespace isu {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kKernelSeriesTerms = 12;  // (w f)^24 / 24! at w f <= 1: 1.6e-24
constexpr int kCosSeriesTerms = 26;     // x^52 / 52! at x <= 6: 1e-27 (and kKernelSeriesTerms <= this)
constexpr double kSeriesEnd = 6.0;      // x beyond: the continued fraction (about 40 steps at 6, thousands at 2)

// x^p, by products when p is a small whole number (the spectra's exponents, and the kernel's
// p - 2, are: std::pow was a quarter of the time), else std::pow.
double power(double x, double p) {
  if (p == std::floor(p) && std::abs(p) <= 16.0) {
    int n = int(std::abs(p));
    double r = 1.0, b = x;
    for (; n; n >>= 1, b *= b)
      if (n & 1) r *= b;
    return p < 0.0 ? 1.0 / r : r;
  }
  return std::pow(x, p);
}

// e^z z^-s Gamma(s, z) by the Legendre continued fraction 1/(z+1-s- 1(1-s)/(z+3-s- 2(2-s)/(z+5-s- ...))),
// modified Lentz; converges for z off the negative real axis, fast for |z| >= 2. Complex arithmetic
// by hand: std::abs (hypot) and the library's complex division (__divdc3, which guards infinities
// that cannot occur here) were three quarters of the time.
std::complex<double> gamma_continued_fraction(double s, std::complex<double> z) {
  constexpr double tiny = 1e-150, tiny2 = tiny * tiny;
  const auto inv = [](std::complex<double> v) {
    const double n = v.real() * v.real() + v.imag() * v.imag();
    return std::complex<double>(v.real() / n, -v.imag() / n);
  };
  const auto norm = [](std::complex<double> v) { return v.real() * v.real() + v.imag() * v.imag(); };
  std::complex<double> b = z + 1.0 - s, c = 1.0 / tiny, d = inv(b), h = d;
  for (int n = 1; n < 10000; ++n) {
    const double an = -n * (n - s);
    b += 2.0;
    d = an * d + b;
    if (norm(d) < tiny2) d = tiny;
    c = b + an * inv(c);
    if (norm(c) < tiny2) c = tiny;
    d = inv(d);
    const std::complex<double> delta = c * d;
    h *= delta;
    if (norm(delta - 1.0) < 1e-32) break;
  }
  return h;
}

// sum_k coef_k int_a^b f^(p + 2k) df for k = 0..n-1, 0 <= a < b <= inf, the powers of a and b built
// by products (pow once per end, not per term); n = 1, coef 1: int_a^b f^p df.
template <typename Coef>
double power_series_integral(double p, double a, double b, int n, const Coef& coef) {
  if (b <= a) return 0.0;
  const bool b_inf = std::isinf(b);
  double a_pow = a == 0.0 ? 0.0 : power(a, p + 1.0), b_pow = b_inf ? 0.0 : power(b, p + 1.0);
  const double a2 = a * a, b2 = b * b;
  double sum = 0.0;
  for (int k = 0; k < n; ++k, a_pow *= a2, b_pow *= b2) {
    const double c = coef(k);
    if (c == 0.0) continue;
    const double q = p + 2.0 * k + 1.0;
    // the caller ensures convergence; an exponent of -1 is a logarithm
    sum += c * (q == 0.0 ? std::log(b) - std::log(a) : (b_pow - a_pow) / q);
  }
  return sum;
}

// int_X^inf x^q cos x dx (analytically continued in q where it diverges: the differences are exact).
double cos_power_tail_uncached(double q, double X) {
  const std::complex<double> e = power(X, q + 1.0) * std::exp(std::complex<double>(0.0, X)) *
                                 gamma_continued_fraction(q + 1.0, std::complex<double>(0.0, -X));
  return e.real();
}

// The same, remembering the last few: neighbouring segments of one exponent share their ends, and the
// series' end X = 2 recurs for every segment it falls in (the continued fraction is slowest there).
double cos_power_tail(double q, double X) {
  if (std::isinf(X)) return 0.0;
  struct Entry {
    double q = std::numeric_limits<double>::quiet_NaN(), X = 0.0, value = 0.0;
  };
  thread_local std::array<Entry, 16> memo;
  thread_local std::size_t next = 0;
  for (const Entry& e : memo)
    if (e.q == q && e.X == X) return e.value;
  const double v = cos_power_tail_uncached(q, X);
  memo[next] = {q, X, v};
  next = (next + 1) % memo.size();
  return v;
}

// (-1)^k / (2k)!: cos x = sum_k (-1)^k x^2k / (2k)!.
double cos_series_coefficient(int k) {
  static const auto table = [] {
    std::array<double, kCosSeriesTerms> t{};
    double fact = 1.0;
    for (int i = 0; i < kCosSeriesTerms; ++i) {
      if (i > 0) fact *= double(2 * i - 1) * double(2 * i);
      t[std::size_t(i)] = (i % 2 ? -1.0 : 1.0) / fact;
    }
    return t;
  }();
  return table[std::size_t(k)];
}

// int_{X1}^{X2} x^q cos x dx, 0 < X1 < X2 <= inf.
double cos_power_integral(double q, double X1, double X2) {
  double sum = 0.0;
  if (X1 < kSeriesEnd) {
    const double top = std::min(X2, kSeriesEnd);
    sum += power_series_integral(q, X1, top, kCosSeriesTerms, [](int k) { return cos_series_coefficient(k); });
    X1 = top;
  }
  if (X2 > X1) sum += cos_power_tail(q, X1) - cos_power_tail(q, X2);
  return sum;
}

}  // namespace

double power_law_against_kernel(const CosineSumKernel& K, double c, double p, double f_a, double f_b) {
  if (c == 0.0 || !(f_b > f_a)) return 0.0;
  if (K.terms.size() > 8) throw std::invalid_argument("power_law_against_kernel: more than 8 cosine terms");
  double w_max = 0.0, a_abs = 0.0;
  for (const CosTerm& t : K.terms) {
    w_max = std::max(w_max, t.omega);
    a_abs += std::abs(t.a);
  }
  double sum = 0.0;
  // Below f_s the terms cancel (the kernel is finite at 0 while each cos(w f) / f^2 is not): the
  // kernel's own Taylor series, whose vanishing orders (sum a_j w_j^2k = 0 exactly) are skipped.
  const double f_s = 1.0 / w_max;
  if (f_a < f_s) {
    const double top = std::min(f_b, f_s);
    // coefficient of f^(2k - 2) for k = 1..: (-1)^k / (2k)! sum_j a_j w_j^2k = cos_series_coefficient(k) m_k
    // (the powers by products: std::pow here was a third of the time)
    std::array<double, kKernelSeriesTerms> coef{};
    std::array<double, 8> w_pow{};
    const std::size_t nt = std::min(K.terms.size(), w_pow.size());
    for (std::size_t j = 0; j < nt; ++j) w_pow[j] = 1.0;
    double w_max_pow = 1.0;
    for (int k = 1; k <= kKernelSeriesTerms; ++k) {
      double m = 0.0;
      for (std::size_t j = 0; j < nt; ++j) {
        w_pow[j] *= K.terms[j].omega * K.terms[j].omega;
        m += K.terms[j].a * w_pow[j];
      }
      w_max_pow *= w_max * w_max;
      coef[std::size_t(k - 1)] = std::abs(m) <= 1e-13 * a_abs * w_max_pow ? 0.0 : cos_series_coefficient(k) * m;
    }
    sum += power_series_integral(p, f_a, top, kKernelSeriesTerms, [&](int k) { return coef[std::size_t(k)]; });
    f_a = top;
  }
  if (f_b > f_a)
    for (const CosTerm& t : K.terms)
      sum += t.a * (t.omega == 0.0 ? power_series_integral(p - 2.0, f_a, f_b, 1, [](int) { return 1.0; })
                                   : power(t.omega, 1.0 - p) * cos_power_integral(p - 2.0, t.omega * f_a, t.omega * f_b));
  return K.scale * c * sum;
}

double first_order_against_kernel(const CosineSumKernel& K, double P0, double fc_hz) {
  // cos(w f) / (f^2 (1 + f^2/fc^2)) = cos(w f) [1/f^2 - 1/(fc^2 + f^2)]; with sum a_j = 0,
  // sum_j a_j int_0^inf cos(w_j f) / f^2 df = -(pi/2) sum_j a_j w_j, and
  // int_0^inf cos(w f) / (fc^2 + f^2) df = pi e^(-w fc) / (2 fc). Together, with sum a_j = 0 again,
  // -(pi / (2 fc)) sum_j a_j g(w_j fc), g(x) = e^-x - 1 + x: the terms are O(1) each and their sum
  // O(x^2) at short data times, so g is summed as its series there (e^-x - 1 + x directly lost 8
  // digits at dt = 0.01 s against a 0.01 Hz corner).
  const auto g = [](double x) {
    if (x > 0.5) return std::expm1(-x) + x;
    double term = x * x / 2.0, sum = 0.0;
    for (int n = 3; n < 24 && term != 0.0; ++n) {
      sum += term;
      term *= -x / n;
    }
    return sum;
  };
  double sum = 0.0;
  for (const CosTerm& t : K.terms) sum += t.a * g(t.omega * fc_hz);
  return -kPi / (2.0 * fc_hz) * K.scale * P0 * sum;
}

}  // namespace isu
