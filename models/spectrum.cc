#include "models/spectrum.h"

#include <algorithm>

#include "models/units.h"

namespace isu {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Integral of c f^p over [a, b] (0 <= a < b), p may be -1.
double power_integral(double c, double p, double a, double b) {
  if (c == 0.0 || b <= a) return 0.0;
  if (p == -1.0) return c * (std::log(b) - std::log(a));
  const double q = p + 1.0;
  const double hi = std::isinf(b) ? 0.0 : std::pow(b, q);  // the caller ensures convergence
  const double lo = a == 0.0 ? 0.0 : std::pow(a, q);
  return c * (hi - lo) / q;
}

}  // namespace

std::vector<double> Spectrum::breakpoints() const {
  std::vector<double> b;
  for (const auto& s : segments) {
    b.push_back(s.f_lo_hz);
    if (std::isfinite(s.f_hi_hz)) b.push_back(s.f_hi_hz);
  }
  if (zero_below_hz > 0.0) b.push_back(zero_below_hz);
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

double Spectrum::random_walk_level() const { return random_walk * random_walk / (2.0 * unit::kPi * unit::kPi); }

Spectrum Spectrum::stationary_part() const {
  Spectrum s = *this;
  s.random_walk = 0.0;
  return s;
}

double Spectrum::support_end_hz() const {
  if (!first_order.empty() || random_walk > 0.0) return kInf;
  double end = 0.0;
  for (const auto& s : segments)
    if (s.coeff != 0.0) end = std::max(end, s.f_hi_hz);
  return end;
}

double Spectrum::integral(double a, double b) const {
  a = std::max(a, zero_below_hz);
  if (b <= a) return 0.0;
  double sum = 0.0;
  for (const auto& s : segments) sum += power_integral(s.coeff, s.exponent, std::max(a, s.f_lo_hz), std::min(b, s.f_hi_hz));
  for (const auto& t : first_order) {
    const double hi = std::isinf(b) ? unit::kPi / 2 : std::atan(b / t.corner_hz);
    sum += t.level * t.corner_hz * (hi - std::atan(a / t.corner_hz));
  }
  if (random_walk > 0.0 && a == 0.0) return kInf;  // a random walk's power is infinite
  return sum + power_integral(random_walk_level(), -2.0, a, b);
}

double Spectrum::integral_over_f2(double a, double b) const {
  a = std::max(a, zero_below_hz);
  if (b <= a) return 0.0;
  double sum = 0.0;
  for (const auto& s : segments)
    sum += power_integral(s.coeff, s.exponent - 2.0, std::max(a, s.f_lo_hz), std::min(b, s.f_hi_hz));
  for (const auto& t : first_order) {
    // integral of P0 / (f^2 (1 + f^2/fc^2)) = P0 [-1/f - atan(f/fc)/fc]
    const auto F = [&](double f) {
      return std::isinf(f) ? -unit::kPi / (2.0 * t.corner_hz) : -1.0 / f - std::atan(f / t.corner_hz) / t.corner_hz;
    };
    sum += t.level * (F(b) - F(a));
  }
  sum += power_integral(random_walk_level(), -4.0, a, b);
  return sum;
}

Spectrum Spectrum::scaled(double k) const {
  Spectrum s = *this;
  for (auto& seg : s.segments) seg.coeff *= k;
  for (auto& t : s.first_order) t.level *= k;
  s.random_walk *= std::sqrt(k);
  return s;
}

Spectrum Spectrum::differentiated() const {
  Spectrum s = *this;
  const double w2 = 4.0 * unit::kPi * unit::kPi;
  for (auto& seg : s.segments) {
    seg.coeff *= w2;
    seg.exponent += 2.0;
  }
  // (2 pi f)^2 P0 / (1 + (f/fc)^2) tends to (2 pi fc)^2 P0: kept as a constant plus a
  // negative first-order term, which is exact: w2 fc^2 P0 - w2 fc^2 P0 / (1 + (f/fc)^2).
  s.first_order.clear();
  for (const auto& t : first_order) {
    const double c = w2 * t.corner_hz * t.corner_hz * t.level;
    s.segments.push_back({0.0, kInf, c, 0.0});
    s.first_order.push_back({-c, t.corner_hz});
  }
  // The derivative of a random walk is white: (2 pi f)^2 K^2 / (2 pi^2 f^2) = 2 K^2.
  if (random_walk > 0.0) s.segments.push_back({0.0, kInf, 2.0 * random_walk * random_walk, 0.0});
  s.random_walk = 0.0;
  return s;
}

Spectrum Spectrum::cut_below(double f_hz) const {
  Spectrum s = *this;
  s.zero_below_hz = std::max(s.zero_below_hz, f_hz);
  // Cut below f_hz the random walk is stationary: an ordinary f^-2 segment.
  if (s.random_walk > 0.0 && s.zero_below_hz > 0.0) {
    s.segments.push_back({0.0, kInf, random_walk_level(), -2.0});
    s.random_walk = 0.0;
  }
  return s;
}

Spectrum spectrum_from_datasheet(const DatasheetNoise& d, const std::string& name) {
  Spectrum s;
  s.name = name;
  const double pi = unit::kPi;
  if (d.random_walk > 0.0) s.segments.push_back({0.0, kInf, 2.0 * d.random_walk * d.random_walk, 0.0});
  if (d.bias_instability > 0.0 && d.bias_instability_correlation_time_s > 0.0) {
    const double sigma = kMarkovSigmaPerBiasInstability * d.bias_instability;
    const double fc = 1.0 / (2.0 * pi * d.bias_instability_correlation_time_s);
    s.first_order.push_back({2.0 * sigma * sigma / (pi * fc), fc});
  } else if (d.bias_instability > 0.0) {
    const double c = d.bias_instability * d.bias_instability / pi, lo = d.bias_instability_low_corner_hz;
    s.segments.push_back({lo, d.bias_instability_corner_hz, c, -1.0});
    if (lo > 0.0) s.segments.push_back({0.0, lo, c / lo, 0.0});
  }
  s.random_walk = d.rate_random_walk;  // 2 (K / (2 pi))^2 / f^2, taken by closed forms
  if (d.quantization > 0.0 && d.sample_time_s > 0.0)
    s.segments.push_back({0.0, 0.5 / d.sample_time_s,
                          2.0 * 4.0 * pi * pi * d.quantization * d.quantization * d.sample_time_s, 2.0});
  return s;
}

const char* bubble_name(BubbleModel b) {
  switch (b) {
    case BubbleModel::kNone: return "none";
    case BubbleModel::kModel1: return "model1";
    case BubbleModel::kModel2: return "model2";
  }
  return "?";
}

Spectrum apply_bubble(const Spectrum& angular_displacement, BubbleModel b) {
  switch (b) {
    case BubbleModel::kNone: return angular_displacement;
    case BubbleModel::kModel1: return angular_displacement.cut_below(1.0 / (50.0 * unit::kMinute));
    case BubbleModel::kModel2: {
      // rms^2 = integral of P0 / (1 + (f/fc)^2) = P0 fc pi / 2
      const double rms = 4.5 * unit::kArcsec, fc = 1e-2;
      Spectrum s;
      s.name = angular_displacement.name + " after bubble level (model 2)";
      s.first_order.push_back({2.0 * rms * rms / (unit::kPi * fc), fc});
      return s;
    }
  }
  return angular_displacement;
}

Spectrum source_gyro_noise() {
  const double u = unit::kDegPerHour * unit::kDegPerHour;  // (deg/h)^2 -> (rad/s)^2
  const double f100h = 1.0 / (100.0 * unit::kHour);
  Spectrum s;
  s.name = "Table A-1 gyro internal noise";
  s.segments = {{0.0, f100h, 3.02e-2 * u, 0.0},
                {f100h, 1e-3, 2.33e-13 * u, -2.0},
                {1e-3, 8.0, 2.33e-7 * u, 0.0},
                {8.0, 24.0, 1e-6 * u, 0.0},
                {24.0, kInf, 6e-4 * u, -2.0}};
  return s;
}

Spectrum source_angular_displacement() {
  // Table A-2 gives (w_E sin(theta0))^2 P_theta in (deg/h)^2/Hz with w_E sin(theta0) = 15/sqrt(2) deg/h.
  const double k = 1.0 / (15.0 * 15.0 / 2.0);
  Spectrum s;
  s.name = "Table A-2 angular displacement";
  s.segments = {{0.0, 5e-6, 0.106 * k, 0.0},
                {5e-6, 0.317, 2.64e-12 * k, -2.0},
                {0.317, 3.17, 2.64e-11 * k, 0.0},
                {3.17, 15.7, 2.64e-10 * k, -2.0},
                {15.7, kInf, 1.15e-6 * k, -5.0}};
  return s;
}

Spectrum source_environment_acceleration() {
  const double g2 = unit::kStandardGravity * unit::kStandardGravity;
  Spectrum s;
  s.name = "Table A-3 environment acceleration";
  s.segments = {{0.0, 1e-2, 1e-15 * g2, 0.0}, {1e-2, 1e-1, 1e-11 * g2, 0.0}, {1e-1, 1.0, 1e-9 * g2, 0.0},
                {1.0, 10.0, 1e-8 * g2, 0.0},  {10.0, 1e3, 1e-11 * g2, 0.0}};
  return s;
}

}  // namespace isu
