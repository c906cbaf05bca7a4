// Differentiates the spectrum (ceres::Jet) for the integration-by-parts tail.
#include "caltime/noise_integral.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <boost/math/quadrature/exp_sinh.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <ceres/jet.h>

#include "caltime/kernel_closed_form.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr double kPi = unit::kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// K(f) = scale * sum_j a_j cos(omega_j f) / f^2, plus a stable direct form for small f.
struct Kernel {
  NoiseKernel kind;
  double t;  // dt or tau
  double scale;
  std::vector<CosTerm> terms;
  double period_hz() const { return 1.0 / t; }
  double value(double f) const {
    const double x = kPi * f * t;
    if (x < 1e-4) {  // series: no cancellation near f = 0
      const double x2 = x * x;
      return kind == NoiseKernel::kBoxcarAverage ? 1.0 - x2 / 3.0 : 2.0 * x2 * (1.0 - 2.0 * x2 / 3.0);
    }
    const double s = std::sin(x);
    return kind == NoiseKernel::kBoxcarAverage ? (s / x) * (s / x) : 2.0 * s * s * s * s / (x * x);
  }
};

Kernel make_kernel(NoiseKernel kind, double t) {
  if (kind == NoiseKernel::kBoxcarAverage) return {kind, t, 1.0 / (2.0 * kPi * kPi * t * t), {{1.0, 0.0}, {-1.0, 2.0 * kPi * t}}};
  return {kind, t, 1.0 / (4.0 * kPi * kPi * t * t), {{3.0, 0.0}, {-4.0, 2.0 * kPi * t}, {1.0, 4.0 * kPi * t}}};
}

// The spectrum seen through the sensor.
template <typename T>
T seen(const Spectrum& P, const T& f, double bw) {
  return P.value(f) * sensor_gain_squared(f, bw);
}

void check_inputs(const Spectrum& P, double t, const char* what, NoiseKernel kind) {
  if (!(t > 0.0) || !std::isfinite(t))
    throw InputError(what, "the data time must be positive and finite, got " + format_number(t) + " s");
  for (const auto& s : P.segments) {
    if (s.coeff == 0.0) continue;
    // Near f = 0 the boxcar kernel is 1 and the Allan kernel ~ f^2.
    const double limit = kind == NoiseKernel::kBoxcarAverage ? -1.0 : -3.0;
    if (s.f_lo_hz == 0.0 && P.zero_below_hz == 0.0 && s.exponent <= limit)
      throw InputError(P.name, "a f^" + format_number(s.exponent) + " segment reaching f = 0 makes the " +
                                   (kind == NoiseKernel::kBoxcarAverage ? "variance of the average" : "Allan variance") +
                                   " infinite; allowed: an exponent above " + format_number(limit) +
                                   " there, a segment that starts above 0 Hz (a low-frequency corner), or, for a random walk, the datasheet term "
                                   "rate_random_walk (its error taken from the end of the data)");
    if (std::isinf(s.f_hi_hz) && s.exponent >= 1.0)
      throw InputError(P.name, "a f^" + format_number(s.exponent) +
                                   " segment without an upper end has infinite power; allowed: an exponent below 1 up to inf, or a finite \"to\"");
  }
}

// Cut points of [a, b]: the spectrum's breakpoints inside, the given extra points, and
// geometric cuts (ratio <= 1.5) in finite pieces that do not start at zero, so that a power
// law spanning decades is smooth on every piece.
std::vector<double> pieces(const Spectrum& P, double a, double b, std::vector<double> extra = {}) {
  std::vector<double> p = {a, b};
  for (double x : P.breakpoints())
    if (x > a && x < b) p.push_back(x);
  for (double x : extra)
    if (x > a && x < b) p.push_back(x);
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  std::vector<double> refined;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    refined.push_back(p[i]);
    if (p[i] > 0.0 && std::isfinite(p[i + 1]))
      for (double x = p[i] * 1.5; x < p[i + 1] / 1.01; x *= 1.5) refined.push_back(x);
  }
  refined.push_back(p.back());
  return refined;
}

// One kernel period or spectrum piece: the integrand is smooth there, and a 30-point
// Gauss-Legendre rule is exact to rounding for it.
template <typename F>
double gauss(const F& f, double a, double b) {
  return boost::math::quadrature::gauss<double, 30>::integrate(f, a, b);
}

// Smooth non-oscillating integral over [a, b] (b may be infinite).
double smooth_integral(const std::function<double(double)>& f, double a, double b) {
  if (std::isinf(b)) {
    boost::math::quadrature::exp_sinh<double> integrator;
    return integrator.integrate([&](double x) { return f(a + x); }, 0.0, kInf);
  }
  boost::math::quadrature::tanh_sinh<double> integrator;
  return integrator.integrate(f, a, b);
}

double quadrature_kernel_integral(const Spectrum& P, const Kernel& K, const NoiseIntegralOptions& opt);

// A flat sensor loop: every power-law segment and first-order term by its closed form
// (kernel_closed_form.h); a first-order term under a low-frequency cut by the quadrature.
double closed_form_kernel_integral(const Spectrum& P, const Kernel& K, const NoiseIntegralOptions& opt) {
  const CosineSumKernel cos_sum{K.scale, K.terms};
  double sum = 0.0;
  for (const auto& s : P.segments)
    sum += power_law_against_kernel(cos_sum, s.coeff, s.exponent, std::max(s.f_lo_hz, P.zero_below_hz), s.f_hi_hz);
  if (P.first_order.empty()) return sum;
  if (P.zero_below_hz == 0.0) {
    for (const auto& t : P.first_order) sum += first_order_against_kernel(cos_sum, t.level, t.corner_hz);
    return sum;
  }
  Spectrum rest = P;
  rest.segments.clear();
  return sum + quadrature_kernel_integral(rest, K, opt);
}

// The integral of K P: closed forms for a flat sensor loop, else by quadrature.
double kernel_integral(const Spectrum& P, const Kernel& K, const NoiseIntegralOptions& opt) {
  const double bw = opt.sensor_bandwidth_hz;
  if (bw == 0.0 && opt.closed_forms) return closed_form_kernel_integral(P, K, opt);
  return quadrature_kernel_integral(P, K, opt);
}

double quadrature_kernel_integral(const Spectrum& P, const Kernel& K, const NoiseIntegralOptions& opt) {
  const double bw = opt.sensor_bandwidth_hz;
  const double end = P.support_end_hz();
  const double F = std::min(opt.low_band_periods * K.period_hz(), end);
  // Low band: every kernel period and spectrum piece by Gauss-Kronrod.
  std::vector<double> periods;
  for (int k = 1; k * K.period_hz() < F; ++k) periods.push_back(k * K.period_hz());
  const auto cuts = pieces(P, 0.0, F, periods);
  double low = 0.0;
  const auto integrand = [&](double f) { return K.value(f) * seen(P, f, bw); };
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) low += gauss(integrand, cuts[i], cuts[i + 1]);
  if (F >= end) return low;

  // High band: g = P |Ts|^2 / f^2; the constant term by quadrature, cos terms by parts.
  using J = ceres::Jet<double, 1>;
  const auto g = [&](double f) { return seen(P, f, bw) / (f * f); };
  const auto g_and_derivative = [&](double f) {
    const J x(f, 0);
    const J v = seen(P, x, bw) / (x * x);
    return std::pair<double, double>(v.a, v.v[0]);
  };
  const auto high_cuts = pieces(P, F, end);
  double high = 0.0;
  for (std::size_t i = 0; i + 1 < high_cuts.size(); ++i) {
    const double a = high_cuts[i], b = high_cuts[i + 1];
    // Evaluate just inside the piece, so a jump of P at an edge is taken from the right side.
    const double ai = std::nextafter(a, b), bi = std::isinf(b) ? b : std::nextafter(b, a);
    for (const CosTerm& t : K.terms) {
      if (t.omega == 0.0) {
        high += t.a * (bw > 0.0 ? smooth_integral(g, a, b) : P.integral_over_f2(a, b));
        continue;
      }
      auto boundary = [&](double f) {
        if (std::isinf(f)) return 0.0;
        const auto [v, dv] = g_and_derivative(f);
        return v * std::sin(t.omega * f) / t.omega + dv * std::cos(t.omega * f) / (t.omega * t.omega);
      };
      high += t.a * (boundary(bi) - boundary(ai));
    }
  }
  return low + K.scale * high;
}

}  // namespace

double random_walk_variance(const Spectrum& P, double t_s) { return P.random_walk * P.random_walk * t_s / 3.0; }

double average_variance(const Spectrum& P, double dt_s, const NoiseIntegralOptions& options) {
  check_inputs(P, dt_s, "dt", NoiseKernel::kBoxcarAverage);
  return kernel_integral(P.stationary_part(), make_kernel(NoiseKernel::kBoxcarAverage, dt_s), options) +
         random_walk_variance(P, dt_s);
}

double allan_variance(const Spectrum& P, double tau_s, const NoiseIntegralOptions& options) {
  check_inputs(P, tau_s, "tau", NoiseKernel::kAllan);
  return kernel_integral(P.stationary_part(), make_kernel(NoiseKernel::kAllan, tau_s), options) +
         random_walk_variance(P, tau_s);
}

double report_average_variance(const Spectrum& P_all, double dt_s, double level, const NoiseIntegralOptions& options) {
  check_inputs(P_all, dt_s, "dt", NoiseKernel::kBoxcarAverage);
  const Spectrum P = P_all.stationary_part();
  const double bw = options.sensor_bandwidth_hz, fb = 1.0 / dt_s;
  const double end = P.support_end_hz();
  double low = 0.0, high = 0.0;
  if (bw == 0.0 && options.closed_forms) {
    low = P.integral(0.0, std::min(fb, end));
  } else {
    const auto lc = pieces(P, 0.0, std::min(fb, end));
    for (std::size_t i = 0; i + 1 < lc.size(); ++i)
      low += gauss([&](double f) { return seen(P, f, bw); }, lc[i], lc[i + 1]);
  }
  if (end > fb && bw == 0.0 && options.closed_forms) {
    high = P.integral_over_f2(fb, end) / (kPi * kPi * dt_s * dt_s);
  } else if (end > fb) {
    const auto hc = pieces(P, fb, end);
    for (std::size_t i = 0; i + 1 < hc.size(); ++i)
      high += (bw > 0.0 ? smooth_integral([&](double f) { return seen(P, f, bw) / (f * f); }, hc[i], hc[i + 1])
                        : P.integral_over_f2(hc[i], hc[i + 1])) /
              (kPi * kPi * dt_s * dt_s);
  }
  return level * low + high + random_walk_variance(P_all, dt_s);
}

double average_variance_reference(const Spectrum& P_all, double dt_s, double f_max_hz, const NoiseIntegralOptions& options) {
  check_inputs(P_all, dt_s, "dt", NoiseKernel::kBoxcarAverage);
  const Spectrum P = P_all.stationary_part();
  const Kernel K = make_kernel(NoiseKernel::kBoxcarAverage, dt_s);
  const double bw = options.sensor_bandwidth_hz;
  const double end = std::min(P.support_end_hz(), f_max_hz);
  const auto integrand = [&](double f) { return K.value(f) * seen(P, f, bw); };
  double sum = 0.0;
  const auto bps = P.breakpoints();
  for (double a = 0.0; a < end;) {
    double b = std::min(a + K.period_hz(), end);
    for (double x : bps)
      if (x > a && x < b) b = x;
    sum += boost::math::quadrature::gauss_kronrod<double, 61>::integrate(integrand, a, b, 4, 1e-12);
    a = b;
  }
  if (end < P.support_end_hz()) {
    // Beyond f_max the kernel's mean 1/(2 (pi f dt)^2) (its oscillation averages out there).
    const auto cuts = pieces(P, end, P.support_end_hz());
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
      sum += smooth_integral([&](double f) { return seen(P, f, bw) / (2.0 * kPi * kPi * f * f * dt_s * dt_s); }, cuts[i], cuts[i + 1]);
  }
  return sum + random_walk_variance(P_all, dt_s);
}

}  // namespace isu
