#pragma once
/// \file
/// Appendix A, Equations: the variance of a sensor output averaged over a data time,
///   var = integral_0^inf |Ts(f)|^2 K(f) P(f) df,
/// with the boxcar kernel of the average over dt, K = |T_I|^2 / dt^2 = sinc^2(pi f dt)
/// (|T_I|^2 = 2 (1 - cos 2 pi f dt) / (2 pi f)^2, Appendix A), and, for Allan variances,
/// K = 2 sin^4(pi f tau) / (pi f tau)^2 (one-sided P).
///
/// The kernels oscillate with period 1/dt out to the end of the spectrum (10^6 periods and
/// more), so the integral is split: up to F = N/dt (N = 64 periods) by Gauss-Kronrod
/// quadrature (Boost.Math) on every period and spectrum piece; beyond F the kernel is
/// written as sum_j a_j cos(w_j f) / f^2, the non-oscillating part integrated by tanh-sinh /
/// exp-sinh quadrature and each oscillating part by two terms of integration by parts,
///   int_a^b g cos(w f) df = [g sin(w f)/w + g' cos(w f)/w^2]_a^b + O(|g'| / w^2),
/// which is below 1e-9 of the total for N = 64 (tests check 1e-6 against an independent
/// brute-force reference and the closed forms).
///
/// A random walk (Spectrum::random_walk, K) is not stationary, and the boxcar integral of its
/// K^2 / (2 pi^2 f^2) diverges at f = 0: the average has no finite variance about a mean. What a
/// calibration or an alignment uses is the average as the value from the end of the data on, and the
/// error of that is finite: the average of K W(t) over [0, dt] minus its value at dt has the variance
/// K^2 dt / 3 (the same referred to the start), whose kernel |(1 - e^{-i w})/(i w) - 1|^2, w = 2 pi f dt,
/// goes as w^2 / 4 at f = 0. That equals the Allan variance K^2 tau / 3 at tau = dt. Both closed forms
/// are added to the quadrature of the rest (the sensor loop is taken as flat there: a random walk's
/// power lies far below its bandwidth).
#include "models/spectrum.h"

namespace isu {

/// The boxcar average's kernel or the Allan variance's.
enum class NoiseKernel { kBoxcarAverage, kAllan };

/// How the noise integrals run.
struct NoiseIntegralOptions {
  double sensor_bandwidth_hz = 0.0;  ///< first-order sensor loop; 0: |Ts|^2 = 1 (the source's curves)
  int low_band_periods = 64;  ///< The periods of the kernel integrated by quadrature before the tail's closed form.
  /// A flat loop's spectra by their closed forms (kernel_closed_form.h); false: by the quadrature
  /// (the two agree within 1e-12 of the variance: tests/test_caltime.cc).
  bool closed_forms = true;
};

/// Variance of the average over dt of a process with one-sided spectrum P (SI units of P * Hz).
/// Throws GeometryError when the integral diverges (a spectrum like 1/f or 1/f^2 down to f = 0).
double average_variance(const Spectrum& P, double dt_s, const NoiseIntegralOptions& options = {});
/// The Allan variance at `tau_s` (s) of a process with one-sided spectrum P.
double allan_variance(const Spectrum& P, double tau_s, const NoiseIntegralOptions& options = {});

/// The source's approximation (Appendix A.4): |T_I|^2/dt^2 replaced by a constant `level`
/// (0.7 in its text) from 0 to 1/dt and by the envelope 1/(pi f dt)^2 beyond.
double report_average_variance(const Spectrum& P, double dt_s, double level = 0.7, const NoiseIntegralOptions& options = {});

/// The same integral by brute force (adaptive Gauss-Kronrod over every period out to the end of
/// the spectrum or `f_max_hz`, plus the mean of the kernel beyond): an independent reference for
/// tests. Slow.
double average_variance_reference(const Spectrum& P, double dt_s, double f_max_hz, const NoiseIntegralOptions& options = {});

}  // namespace isu
