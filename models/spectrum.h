#pragma once
/// \file
/// One-sided power spectral densities P(f), f in Hz >= 0, in SI units of the quantity
/// squared per Hz ((rad/s)^2/Hz for a rate, rad^2/Hz for an angle, (m/s^2)^2/Hz for an
/// acceleration). A spectrum is a sum of piecewise power-law segments, P = c f^p on
/// [f_lo, f_hi), and first-order (Gauss-Markov) terms, P = P0 / (1 + (f/fc)^2), optionally
/// cut to zero below a frequency (the bubble-level Model 1 of Section 2.2.4).
/// value<T>() is templated so the integrator can differentiate it; no Ceres here.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace isu {

/// One power law P = coeff f^exponent on [f_lo_hz, f_hi_hz).
struct PowerLawSegment {
  double f_lo_hz = 0.0;  ///< The segment's lower edge (Hz).
  double f_hi_hz = std::numeric_limits<double>::infinity();  ///< The segment's upper edge (Hz), excluded.
  double coeff = 0.0;     ///< SI units of P per Hz^exponent
  double exponent = 0.0;  ///< p in c f^p
};

/// A first-order (Gauss-Markov) term P = level / (1 + (f/corner_hz)^2).
struct FirstOrderTerm {
  double level = 0.0;      ///< P(0), SI
  double corner_hz = 1.0;  ///< half-power frequency fc
};

/// A one-sided PSD: power-law segments, first-order terms and a random walk, in SI per Hz.
class Spectrum {
 public:
  std::string name;  ///< The name outputs give the spectrum.
  std::vector<PowerLawSegment> segments;  ///< The power-law segments, summed.
  std::vector<FirstOrderTerm> first_order;  ///< The first-order terms, summed.
  double zero_below_hz = 0.0;  ///< Below this frequency (Hz) P is zero (the bubble-level Model 1); 0: no cut.
  /// A rate (or acceleration) random walk K, in SI per sqrt(s) (rad/s/sqrt(s), m/s^2/sqrt(s)):
  /// P = K^2 / (2 pi^2 f^2) for every f > 0 (one-sided; IEEE Std 952's two-sided K^2 / (2 pi f)^2,
  /// doubled). The process is not stationary: its average over dt has no finite variance about a
  /// mean (the boxcar kernel is 1 at f = 0 and the integral of 1/f^2 diverges there). The noise
  /// integrals (caltime/noise_integral.h) therefore take this term by its closed forms, the error of
  /// the average referred to the value at the end of the data (K^2 dt / 3) and the Allan variance
  /// (K^2 tau / 3), and the rest of the spectrum by quadrature.
  double random_walk = 0.0;

  /// P(f) at `f` (Hz); templated for automatic differentiation.
  template <typename T>
  T value(const T& f) const {
    using std::pow;
    T p = T(0.0);
    if (f < T(zero_below_hz)) return p;
    for (const auto& s : segments)
      if (f >= T(s.f_lo_hz) && f < T(s.f_hi_hz)) {
        if (s.exponent == 0.0) p += T(s.coeff);
        else if (f > T(0.0)) p += T(s.coeff) * pow(f, s.exponent);
      }
    for (const auto& t : first_order) {
      const T r = f / T(t.corner_hz);
      p += T(t.level) / (T(1.0) + r * r);
    }
    if (random_walk > 0.0 && f > T(0.0)) p += T(random_walk_level()) / (f * f);
    return p;
  }
  /// P(f) at `f` (Hz).
  double operator()(double f) const { return value(f); }

  /// Frequencies where P or its derivative may jump (segment edges, the Model 1 cut).
  std::vector<double> breakpoints() const;
  /// The highest frequency with non-zero power (infinity if the spectrum has an infinite tail).
  double support_end_hz() const;
  /// Integral of P over [a, b] (exact: closed forms per term).
  double integral(double a, double b) const;
  /// Integral of P / f^2 over [a, b], a > 0 (the tail of the boxcar and Allan kernels).
  double integral_over_f2(double a, double b) const;
  /// The integral of P over all frequencies (the variance; infinite with a random walk or a flat tail).
  double total_power() const { return integral(0.0, std::numeric_limits<double>::infinity()); }

  /// The spectrum times `k` (every term).
  Spectrum scaled(double k) const;
  /// (2 pi f)^2 P: the spectrum of the derivative (angular velocity from angular displacement).
  /// Defined for power-law segments only (a first-order term would not be integrable).
  Spectrum differentiated() const;
  /// The spectrum zeroed below `f_hz` (Hz).
  Spectrum cut_below(double f_hz) const;
  /// Whether the spectrum has no term at all.
  bool empty() const { return segments.empty() && first_order.empty() && random_walk == 0.0; }
  /// K^2 / (2 pi^2): the coefficient of 1/f^2 of the random-walk term.
  double random_walk_level() const;
  /// The spectrum without its random-walk term (what the quadratures integrate).
  Spectrum stationary_part() const;
};

/// Today's datasheet parameters (IEEE Std 952 / 1293), as a one-sided rate (or
/// acceleration) spectrum. IEEE's two-sided S(f) is doubled to one-sided:
///   random walk N (rad/sqrt(s)):      P = 2 N^2
///   bias instability B (rad/s):       P = (B^2 / pi) / f         for f_low <= f <= f0 (default 1 Hz),
///                                     flat at its f_low value below f_low (default 1e-5 Hz, about a
///                                     day: a 1/f law down to f = 0 would make the variance of any
///                                     average infinite)
///   rate random walk K (rad/s/sqrt(s)): P = 2 (K / (2 pi))^2 / f^2, kept as Spectrum::random_walk
///   quantization Q (rad) at sample time ts: P = 2 (2 pi f)^2 Q^2 ts for f < 1/(2 ts)
/// With a correlation time Tc the bias instability is instead a first-order Markov process,
///   P = P0 / (1 + (f/fc)^2), fc = 1 / (2 pi Tc), sigma^2 = P0 fc pi / 2,
/// whose Allan deviation peaks (0.6174 sigma at tau = 1.893 Tc) at the flicker floor that B
/// stands for, B sqrt(2 ln 2 / pi) = 0.6643 B: sigma = kMarkovSigmaPerBiasInstability B.
inline constexpr double kMarkovAllanPeakPerSigma = 0.6173642831;  ///< max over tau of sigma_A / sigma
inline constexpr double kFlickerFloorPerBiasInstability = 0.6642824703;  ///< sqrt(2 ln 2 / pi)
inline constexpr double kMarkovSigmaPerBiasInstability = kFlickerFloorPerBiasInstability / kMarkovAllanPeakPerSigma;  ///< The first-order Markov sigma that stands for a bias instability B: about 1.076 B.
/// An instrument's datasheet noise terms (IEEE Std 952 / 1293), in SI; 0 = absent.
struct DatasheetNoise {
  double random_walk = 0.0;  ///< Angle (velocity) random walk N: rad/sqrt(s) (m/s/sqrt(s)).
  double bias_instability = 0.0;  ///< Bias instability B: rad/s (m/s^2).
  double bias_instability_corner_hz = 1.0;  ///< The flicker law's upper corner f0 (Hz).
  double bias_instability_low_corner_hz = 1e-5;  ///< The flicker law's lower corner f_low (Hz), below which it is flat.
  double bias_instability_correlation_time_s = 0.0;  ///< > 0: first-order Markov instead of flicker
  double rate_random_walk = 0.0;  ///< Rate (acceleration) random walk K: rad/s/sqrt(s) (m/s^2/sqrt(s)).
  double quantization = 0.0;  ///< Quantization Q: rad (m/s).
  double sample_time_s = 0.0;  ///< The sample time of the quantization term (s).
};
/// The one-sided spectrum of `d`'s terms (the formulas above), named `name`.
Spectrum spectrum_from_datasheet(const DatasheetNoise& d, const std::string& name);

/// Bubble-level compensation (Section 2.2.4) of an angular-displacement spectrum:
///   model1: zero below 1/(50 min);  model2: first order, rms 4.5 arcsec, fc = 1e-2 Hz.
enum class BubbleModel { kNone, kModel1, kModel2 };
/// "none", "model1" or "model2".
const char* bubble_name(BubbleModel b);
/// The angular-displacement spectrum as the bubble model leaves it.
Spectrum apply_bubble(const Spectrum& angular_displacement, BubbleModel b);

/// The source's spectra (Appendix A), converted to SI:
///   Table A-1 gyro internal noise ((deg/h)^2/Hz -> (rad/s)^2/Hz),
///   Table A-2 angular displacement (the table is (w_E sin(theta0))^2 P_theta with
///             w_E = 15 deg/h, sin(theta0) = 1/sqrt(2); divided out to rad^2/Hz),
///   Table A-3 environment acceleration (g^2/Hz -> (m/s^2)^2/Hz).
Spectrum source_gyro_noise();
/// Table A-2, in rad^2/Hz.
Spectrum source_angular_displacement();
/// Table A-3, in (m/s^2)^2/Hz.
Spectrum source_environment_acceleration();

/// Sensor dynamics as a first-order loop: |Ts|^2 = 1 / (1 + (f/fs)^2); fs = 0 means |Ts|^2 = 1.
template <typename T>
T sensor_gain_squared(const T& f, double bandwidth_hz) {
  if (bandwidth_hz <= 0.0) return T(1.0);
  const T r = f / T(bandwidth_hz);
  return T(1.0) / (T(1.0) + r * r);
}

}  // namespace isu
