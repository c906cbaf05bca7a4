#include "verify/published_spectra.h"

#include <cmath>
#include <limits>

#include <boost/math/quadrature/exp_sinh.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct PrintedSpectrum {
  Spectrum spectrum;
  double unit_si = 1.0;  // SI per the table's unit
};

PrintedSpectrum printed_spectrum(const JsonObject& q) {
  const std::string name = q.get_string("spectrum");
  if (name == "gyro_noise") return {source_gyro_noise(), unit::kDegPerHour * unit::kDegPerHour};
  if (name == "angular_displacement") return {source_angular_displacement(), 1.0 / (15.0 * 15.0 / 2.0)};
  if (name == "environment_acceleration") return {source_environment_acceleration(), unit::kStandardGravity * unit::kStandardGravity};
  if (name == "angular_displacement_model2")  // after the bubble level's Model 2 (Section 2.2.4), arcsec^2/Hz
    return {apply_bubble(source_angular_displacement(), BubbleModel::kModel2), unit::kArcsec * unit::kArcsec};
  throw InputError(q.path("spectrum"), "\"" + excerpt(name) + "\"; allowed: gyro_noise (Table A-1), angular_displacement (Table A-2), "
                                       "environment_acceleration (Table A-3), angular_displacement_model2 (Section 2.2.4)");
}

double frequency(const JsonObject& q, const std::string& key) {
  if (q.has(key) && q.raw(key).is_string()) {
    if (q.get_string(key) == "inf") return kInf;
    throw InputError(q.path(key), "\"" + excerpt(q.get_string(key)) + "\"; allowed: a frequency in Hz, or \"inf\"");
  }
  return q.get_number(key, 0.0, 1e12, "Hz");
}

}  // namespace

std::function<double()> parse_spectrum_piece(const JsonObject& q) {
  q.allow_only({"kind", "spectrum", "at_hz", "measure"});
  const PrintedSpectrum p = printed_spectrum(q);
  const double f = q.get_number("at_hz", 0.0, 1e12, "Hz");
  const std::string measure = q.get_string("measure");
  if (measure != "coefficient" && measure != "exponent" && measure != "from_hz" && measure != "to_hz" && measure != "centre_hz")
    throw InputError(q.path("measure"), "\"" + excerpt(measure) + "\"; allowed: coefficient, exponent, from_hz, to_hz, centre_hz");
  const PowerLawSegment* piece = nullptr;
  for (const auto& s : p.spectrum.segments)
    if (!piece && f >= s.f_lo_hz && f < s.f_hi_hz) piece = &s;  // the first that holds it
  // Beyond the last piece: no power (Table A-3 "above 10^3: 0"), and no piece to measure otherwise.
  if (!piece && measure != "coefficient") throw InputError(q.path("at_hz"), format_number(f) + " Hz lies in no piece of " + p.spectrum.name);
  const PowerLawSegment s = piece ? *piece : PowerLawSegment{};
  const double unit_si = p.unit_si;
  const bool found = piece != nullptr;
  return [s, unit_si, found, measure] {
    if (measure == "coefficient") return found ? s.coeff / unit_si : 0.0;
    if (measure == "exponent") return s.exponent;
    if (measure == "from_hz") return s.f_lo_hz;
    if (measure == "to_hz") return s.f_hi_hz;
    return 0.5 * (s.f_lo_hz + s.f_hi_hz);
  };
}

std::function<double()> parse_spectrum_rms(const JsonObject& q) {
  q.allow_only({"kind", "spectrum", "from_hz", "to_hz", "sensor_bandwidth_hz"});
  const PrintedSpectrum p = printed_spectrum(q);
  const double a = frequency(q, "from_hz"), b = frequency(q, "to_hz");
  if (!(b > a)) throw InputError(q.path("to_hz"), "must lie above from_hz");
  const double bw = q.has("sensor_bandwidth_hz") ? q.get_number("sensor_bandwidth_hz", 1e-6, 1e9, "Hz") : 0.0;
  return [p, a, b, bw] {
    if (bw == 0.0) return std::sqrt(p.spectrum.integral(a, b) / p.unit_si);
    // With a first-order sensor loop: P / (1 + (f/bw)^2), piece by piece (each smooth inside).
    auto integrand = [&](double f) { return p.spectrum(f) / (1.0 + (f / bw) * (f / bw)); };
    std::vector<double> edges = {a};
    for (const double e : p.spectrum.breakpoints())
      if (e > a && e < b) edges.push_back(e);
    double total = 0.0;
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const double lo = edges[i], hi = i + 1 < edges.size() ? edges[i + 1] : b;
      if (std::isinf(hi)) {
        boost::math::quadrature::exp_sinh<double> tail;
        total += tail.integrate([&](double x) { return integrand(lo + x); }, 0.0, kInf);
      } else {
        total += boost::math::quadrature::gauss_kronrod<double, 61>::integrate(integrand, lo, hi, 15, 1e-12);
      }
    }
    return std::sqrt(total / p.unit_si);
  };
}

Spectrum spectrum_from_flat_pieces(const JsonObject& q, const std::string& key, double unit_si) {
  const auto& arr = q.raw(key);
  if (!arr.is_array() || arr.empty()) throw InputError(q.path(key), "expected [[from_hz, to_hz, level], ...]");
  Spectrum s;
  s.name = "the record's " + key;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const auto& row = arr[i];
    if (!row.is_array() || row.size() != 3 || !row[0].is_number() || !row[1].is_number() || !row[2].is_number())
      throw InputError(q.path(key) + "[" + std::to_string(i) + "]", "expected [from_hz, to_hz, level]");
    const double lo = row[0].get<double>(), hi = row[1].get<double>(), level = row[2].get<double>();
    if (!(lo >= 0.0 && hi > lo && level >= 0.0 && std::isfinite(hi) && std::isfinite(level)))
      throw InputError(q.path(key) + "[" + std::to_string(i) + "]", "needs 0 <= from_hz < to_hz (finite) and a level of zero or more");
    s.segments.push_back({lo, hi, level * unit_si, 0.0});
  }
  return s;
}

}  // namespace isu
