// Section 2.2 and Appendix A: the noise integrals against closed forms and an independent
// brute-force reference, the A.4 approximation against the exact integral, the Chart 2-1/2-2
// quantization constants, datasheet spectra and Allan deviations, and the inverse.
#include <algorithm>
#include <cmath>

#include <boost/math/quadrature/gauss_kronrod.hpp>

#include <gtest/gtest.h>

#include "caltime/caltime.h"
#include "caltime/noise_integral.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Spectrum white(double S) {
  Spectrum s;
  s.name = "white";
  s.segments = {{0.0, kInf, S, 0.0}};
  return s;
}

TEST(NoiseIntegral, WhiteNoiseSummedOverDtHasVarianceSDtOver2) {
  for (double dt : {0.5, 60.0, 3000.0, 1e5}) {
    const double S = 3.7e-9;
    EXPECT_NEAR(average_variance(white(S), dt) * dt * dt, S * dt / 2.0, 1e-9 * S * dt);
  }
}

TEST(NoiseIntegral, FirstOrderSpectrumGivesTheModel2ClosedForm) {
  // Section 2.2.4 Model 2: var[int_0^dt theta dt] = 2 C1 (e^(-C2 dt) - 1 + C2 dt) / C2^2,
  // C1 = (4.5 arcsec)^2, C2 = 2 pi 1e-2 /s.
  const Spectrum s = apply_bubble(source_angular_displacement(), BubbleModel::kModel2);
  const double C1 = std::pow(4.5 * unit::kArcsec, 2), C2 = 2.0 * unit::kPi * 1e-2;
  EXPECT_NEAR(s.total_power(), C1, 1e-12 * C1);
  for (double dt : {10.0, 120.0, 600.0, 3000.0}) {
    const double expected = 2.0 * C1 * (std::exp(-C2 * dt) - 1.0 + C2 * dt) / (C2 * C2);
    EXPECT_NEAR(average_variance(s, dt) * dt * dt, expected, 1e-9 * expected) << dt;
  }
}

TEST(NoiseIntegral, SourceSpectraAgreeWithTheBruteForceReferenceTo1e6) {
  for (const Spectrum& s : {source_gyro_noise(), source_angular_displacement(), source_environment_acceleration()})
    for (double dt : {120.0, 600.0}) {
      const double fast = average_variance(s, dt), ref = average_variance_reference(s, dt, 20.0);
      EXPECT_NEAR(fast, ref, 1e-6 * ref) << s.name << " dt " << dt;
      NoiseIntegralOptions o;
      o.sensor_bandwidth_hz = 20.0;
      const double fast_ts = average_variance(s, dt, o), ref_ts = average_variance_reference(s, dt, 20.0, o);
      EXPECT_NEAR(fast_ts, ref_ts, 1e-6 * ref_ts) << s.name << " dt " << dt << " with the 20 Hz sensor loop";
    }
}

// The closed forms (kernel_closed_form.h) against the quadrature they replaced for a flat loop:
// every power law of the source's spectra and both kernels, over data times that put the kernel's
// series end, 1 / (2 pi dt), below, inside and above the segments.
TEST(NoiseIntegral, ClosedFormsAgreeWithTheQuadrature) {
  NoiseIntegralOptions quadrature;
  quadrature.closed_forms = false;
  const Spectrum tilt = source_angular_displacement();
  for (const Spectrum& s : {source_gyro_noise(), tilt, source_environment_acceleration(), apply_bubble(tilt, BubbleModel::kModel1),
                            tilt.differentiated()})
    for (double dt : {0.05, 1.0, 120.0, 600.0, 3000.0, 86400.0}) {
      const double closed = average_variance(s, dt), quad = average_variance(s, dt, quadrature);
      EXPECT_NEAR(closed, quad, 1e-8 * quad) << s.name << " dt " << dt;
      const double allan = allan_variance(s, dt), allan_quad = allan_variance(s, dt, quadrature);
      EXPECT_NEAR(allan, allan_quad, 1e-8 * allan_quad) << s.name << " tau " << dt;
    }
}

// The boxcar kernel sinc^2(pi f dt), evaluated directly.
double boxcar(double f, double dt) {
  const double x = unit::kPi * f * dt;
  return x < 1e-6 ? 1.0 - x * x / 3.0 : std::pow(std::sin(x) / x, 2);
}

// int_a^b g by 61-point Gauss-Kronrod on n equal pieces.
template <typename G>
double brute(const G& g, double a, double b, int n) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    sum += boost::math::quadrature::gauss_kronrod<double, 61>::integrate(g, a + (b - a) * i / n, a + (b - a) * (i + 1) / n, 0, 1e-15);
  return sum;
}

TEST(NoiseIntegral, ClosedFormsOfExponentsThatAreNotWholeNumbers) {
  // The continued fraction's general case, each segment against a brute-force integral: f^-0.5 from
  // 0 through f = u^2 (smooth in u), f^0.7, and f^-1.5 to infinity (brute force to 300 Hz and the
  // kernel's mean 1 / (2 (pi f dt)^2) beyond). The quadrature misses the f^-0.5 singularity at 0 by 1 %.
  for (double dt : {1.0, 120.0}) {
    Spectrum one;
    one.segments = {{0.0, 0.01, 2e-12, -0.5}};
    const double u = std::sqrt(0.01);
    const double s1 = brute([&](double x) { return 2.0 * 2e-12 * boxcar(x * x, dt); }, 0.0, u, 200);
    EXPECT_NEAR(average_variance(one, dt), s1, 1e-12 * s1) << dt;
    one.segments = {{0.01, 3.0, 4e-13, 0.7}};
    const double s2 = brute([&](double f) { return 4e-13 * std::pow(f, 0.7) * boxcar(f, dt); }, 0.01, 3.0, int(8 * dt) + 8);
    EXPECT_NEAR(average_variance(one, dt), s2, 1e-12 * s2) << dt;
    one.segments = {{3.0, kInf, 5e-12, -1.5}};
    const double F = 300.0;
    const double s3 = brute([&](double f) { return 5e-12 * std::pow(f, -1.5) * boxcar(f, dt); }, 3.0, F, int(300 * dt)) +
                      5e-12 / (2.0 * std::pow(unit::kPi * dt, 2)) * std::pow(F, -2.5) / 2.5;
    EXPECT_NEAR(average_variance(one, dt), s3, 1e-9 * s3) << dt;
  }
}

TEST(NoiseIntegral, ClosedFormsAgreeWithTheBruteForceReferenceTo1e12) {
  // Closer than the quadrature (1e-9, its integration by parts beyond 64 periods): Table A-3 up to
  // 10 Hz, where the reference integrates every period to the end.
  NoiseIntegralOptions quadrature;
  quadrature.closed_forms = false;
  Spectrum s = source_environment_acceleration();
  std::erase_if(s.segments, [](const PowerLawSegment& seg) { return seg.f_lo_hz >= 10.0; });
  for (auto& seg : s.segments) seg.f_hi_hz = std::min(seg.f_hi_hz, 10.0);
  for (double dt : {120.0, 500.0}) {
    const double ref = average_variance_reference(s, dt, 10.0, quadrature);
    EXPECT_NEAR(average_variance(s, dt), ref, 1e-12 * ref) << dt;
  }
}

TEST(NoiseIntegral, FirstOrderTermAtShortDataTimesByItsClosedForm) {
  // Model 2's 0.01 Hz corner under a kernel whose first period spans 100 Hz (dt = 0.01 s): the
  // closed form keeps the variance of the average at the total power, C1, where the quadrature's one
  // 30-point rule over the first period missed the corner (5.6e-11 for 4.76e-10).
  const Spectrum s = apply_bubble(source_angular_displacement(), BubbleModel::kModel2);
  const double C1 = std::pow(4.5 * unit::kArcsec, 2), C2 = 2.0 * unit::kPi * 1e-2;
  for (double dt : {0.01, 0.3, 1.0}) {
    const double y = C2 * dt;
    const double expected = 2.0 * C1 * (std::expm1(-y) + y) / (y * y);  // expm1: no cancellation at small y
    EXPECT_NEAR(average_variance(s, dt), expected, 1e-11 * expected) << dt;
  }
  EXPECT_NEAR(average_variance(s, 1e-4), C1, 1e-5 * C1);
}

TEST(NoiseIntegral, ReportApproximationAgainstTheExactIntegral) {
  // A.4's approximation: 0.7 below 1/dt, and above it the envelope 1/(pi f dt)^2 of the
  // kernel, which is twice the kernel's mean. So noise far below 1/dt comes out at 0.7 of the
  // exact value, noise far above at twice it, and everything in between.
  const double dt = 600.0;
  Spectrum low, high;
  low.segments = {{0.0, 1e-3 / dt, 1.0, 0.0}};
  high.segments = {{100.0 / dt, 1000.0 / dt, 1.0, 0.0}};
  EXPECT_NEAR(report_average_variance(low, dt) / average_variance(low, dt), 0.7, 1e-6);
  EXPECT_NEAR(report_average_variance(high, dt) / average_variance(high, dt), 2.0, 0.01);
  for (const Spectrum& s : {source_gyro_noise(), source_angular_displacement(), source_environment_acceleration()})
    for (double dt_min : {2.0, 10.0, 50.0}) {
      const double ratio = report_average_variance(s, dt_min * 60.0) / average_variance(s, dt_min * 60.0);
      EXPECT_GT(ratio, 0.7 - 1e-6) << s.name << " " << dt_min;
      EXPECT_LT(ratio, 2.0 + 1e-3) << s.name << " " << dt_min;
    }
  // White noise: exact 1/(2 dt) against 0.7/dt + 1/(pi^2 dt).
  EXPECT_NEAR(report_average_variance(white(1.0), 100.0), 0.7 / 100.0 + 1.0 / (unit::kPi * unit::kPi * 100.0), 1e-12);
}

TEST(Datasheet, AllanVarianceOfTheIeeeTerms) {
  DatasheetNoise d;
  d.random_walk = 0.005 * unit::kDeg / std::sqrt(unit::kHour);
  const Spectrum arw = spectrum_from_datasheet(d, "arw");
  for (double tau : {1.0, 100.0, 1e4}) {
    EXPECT_NEAR(allan_variance(arw, tau), d.random_walk * d.random_walk / tau, 1e-9 * d.random_walk * d.random_walk / tau);
    EXPECT_NEAR(average_variance(arw, tau), d.random_walk * d.random_walk / tau, 1e-9 * d.random_walk * d.random_walk / tau);
  }
  DatasheetNoise k;
  k.rate_random_walk = 1e-3 * unit::kDegPerHour / std::sqrt(unit::kHour);
  const Spectrum rrw = spectrum_from_datasheet(k, "rrw");
  for (double tau : {10.0, 1000.0}) {
    const double expected = k.rate_random_walk * k.rate_random_walk * tau / 3.0;
    EXPECT_NEAR(allan_variance(rrw, tau), expected, 1e-6 * expected);
  }
  DatasheetNoise b;
  b.bias_instability = 0.003 * unit::kDegPerHour;
  const Spectrum bi = spectrum_from_datasheet(b, "bias instability");
  // The flicker floor: sigma(tau) -> sqrt(2 ln 2 / pi) B = 0.664 B for tau >> 1/f0.
  EXPECT_NEAR(std::sqrt(allan_variance(bi, 1000.0)) / b.bias_instability, std::sqrt(2.0 * std::log(2.0) / unit::kPi), 2e-3);
  // A 1/f or 1/f^2 spectrum down to f = 0 has no finite variance of the average: bad input (exit 2).
  Spectrum flicker;
  flicker.segments = {{0.0, 1.0, 1.0, -1.0}};
  EXPECT_THROW(average_variance(flicker, 100.0), InputError);
  EXPECT_TRUE(std::isfinite(average_variance(bi, 100.0)));  // the datasheet form is flat below its low corner
  EXPECT_THROW(average_variance(white(1.0), 0.0), InputError);
}

TEST(Caltime, QuantizationConstantsOfCharts21And22) {
  const CoefficientErrors e = quantization_errors(CaltimeConditions(), 60.0);
  EXPECT_NEAR(e.beta1_deg_h * 60.0 / 3600.0, 1.0 / 300.0, 1e-15);  // deg
  EXPECT_NEAR(e.beta2 * 60.0, 1.0 / 3600.0, 1e-15);               // s
  EXPECT_NEAR(e.beta3 * 60.0, 1.0 / 1270.0, 1e-15);               // s
  EXPECT_NEAR(e.beta4_g * 60.0, 1.0 / 1270.0, 1e-15);             // g s
}

TEST(Caltime, NoiseBreakdownSumsToTheTotalAndBubbleLevelsHelpTheHorizontalAccelerometer) {
  const CaltimeConditions c;
  const CaltimeSpectra s = source_spectra();
  const std::vector<double> dt = {120.0, 600.0, 3000.0};
  for (Sensor sensor : {Sensor::kGyro, Sensor::kAccelerometer})
    for (SensorAxis axis : {SensorAxis::kVertical, SensorAxis::kHorizontal}) {
      const CaltimeCurve curve = caltime_curve(c, s, sensor, axis, BubbleModel::kNone, KernelChoice::kExact, dt);
      const std::vector<double> allan = allan_deviation_curve(c, s, sensor, axis, BubbleModel::kNone, dt);
      for (std::size_t i = 0; i < dt.size(); ++i) {
        double sum = 0.0;
        for (const auto& v : curve.contributions) sum += v.variance[i];
        const double total = sensor == Sensor::kGyro ? curve.noise[i].beta1_deg_h : curve.noise[i].beta4_g;
        EXPECT_NEAR(std::sqrt(sum), total, 1e-12 * total);
        // The Allan kernel 2 sin^4(x)/x^2 is 2 sin^2(x) times the boxcar kernel sin^2(x)/x^2, so
        // for any spectrum the Allan variance is at most twice the variance of the average (and
        // much less where, as for the tilt, the power sits far below 1/tau).
        EXPECT_GT(allan[i], 0.0);
        EXPECT_LE(allan[i], std::sqrt(2.0) * total * (1.0 + 1e-9));
      }
    }
  // Section 2.2.4: the horizontal accelerometer is dominated by g pickup of tilt; both bubble
  // models reduce it, Model 2 by more than an order of magnitude at 50 minutes.
  const double none = noise_errors(c, s, Sensor::kAccelerometer, SensorAxis::kHorizontal, BubbleModel::kNone, KernelChoice::kExact, 3000).beta4_g;
  const double m1 = noise_errors(c, s, Sensor::kAccelerometer, SensorAxis::kHorizontal, BubbleModel::kModel1, KernelChoice::kExact, 3000).beta4_g;
  const double m2 = noise_errors(c, s, Sensor::kAccelerometer, SensorAxis::kHorizontal, BubbleModel::kModel2, KernelChoice::kExact, 3000).beta4_g;
  EXPECT_LT(m1, none);
  EXPECT_LT(m2, none / 10.0);
  // Section 2.2.5: for the gyro and the vertical accelerometer, quantization predominates.
  for (double t : {120.0, 600.0, 3000.0}) {
    EXPECT_GT(quantization_errors(c, t).beta1_deg_h,
              noise_errors(c, s, Sensor::kGyro, SensorAxis::kHorizontal, BubbleModel::kNone, KernelChoice::kExact, t).beta1_deg_h);
    EXPECT_GT(quantization_errors(c, t).beta4_g,
              noise_errors(c, s, Sensor::kAccelerometer, SensorAxis::kVertical, BubbleModel::kNone, KernelChoice::kExact, t).beta4_g);
  }
}

TEST(Caltime, TheOtherReadingOfTableA3RaisesOnlyTheVerticalAccelerometerNoise) {
  // cases/spectra/table-a3-ocr-reading.json moves the 1e-8 -> 1e-11 g^2/Hz step from 10 to 100 Hz
  // (docs/caltime.md). For white pieces far above 1/dt the averaged variance is
  // sum S_i (1/f_lo - 1/f_hi) / (2 pi^2 dt^2): the step adds 1e-8 (0.1 - 0.01) - 1e-11 (0.1 - 0.01)
  // to that sum, against 1.89e-8 under isu's reading, a variance 4.7 % (an rms 2.3 %) higher.
  const CaltimeConditions c;
  const CaltimeSpectra ours = source_spectra();
  const CaltimeSpectra other = load_spectra(std::string(ISU_SOURCE_DIR) + "/cases/spectra/table-a3-ocr-reading.json");
  for (const double dt : {120.0, 600.0}) {
    const double a = noise_errors(c, ours, Sensor::kAccelerometer, SensorAxis::kVertical, BubbleModel::kNone, KernelChoice::kExact, dt).beta4_g;
    const double b = noise_errors(c, other, Sensor::kAccelerometer, SensorAxis::kVertical, BubbleModel::kNone, KernelChoice::kExact, dt).beta4_g;
    const double sum_a = 1e-11 * 90.0 + 1e-9 * 9.0 + 1e-8 * 0.9 + 1e-11 * 0.099;
    const double sum_b = sum_a + 1e-8 * 0.09 - 1e-11 * 0.09;
    EXPECT_NEAR(b / a, std::sqrt(sum_b / sum_a), 0.002) << dt;
    const double h_a = noise_errors(c, ours, Sensor::kAccelerometer, SensorAxis::kHorizontal, BubbleModel::kNone, KernelChoice::kExact, dt).beta4_g;
    const double h_b = noise_errors(c, other, Sensor::kAccelerometer, SensorAxis::kHorizontal, BubbleModel::kNone, KernelChoice::kExact, dt).beta4_g;
    EXPECT_NEAR(h_b / h_a, 1.0, 1e-6) << dt;
  }
}

TEST(Caltime, ShortestDtMeetsTheTarget) {
  const CaltimeConditions c;
  const CaltimeSpectra s = source_spectra();
  const TargetResult r = shortest_dt(c, s, Sensor::kGyro, SensorAxis::kHorizontal, BubbleModel::kNone, KernelChoice::kExact, "beta1", 0.005);
  ASSERT_TRUE(r.dt_noise_s && r.dt_quantization_s && r.dt_s);
  EXPECT_NEAR(*r.dt_quantization_s, 12.0 / 0.005 * 0.05 * 60.0 / 3.0, 1e-9);  // 1/300 deg / 0.005 deg/h = 2400 s
  const double at = noise_errors(c, s, Sensor::kGyro, SensorAxis::kHorizontal, BubbleModel::kNone, KernelChoice::kExact, *r.dt_noise_s).beta1_deg_h;
  EXPECT_NEAR(at, 0.005, 1e-6 * 0.005);
  EXPECT_GT(noise_errors(c, s, Sensor::kGyro, SensorAxis::kHorizontal, BubbleModel::kNone, KernelChoice::kExact, 0.9 * *r.dt_noise_s).beta1_deg_h, 0.005);
  EXPECT_EQ(*r.dt_s, std::max(*r.dt_noise_s, *r.dt_quantization_s));
}

TEST(Caltime, PlanTotalIsTheSumOfCountTimesShortestDt) {
  CaltimePlan plan = load_caltime_plan(std::string(ISU_SOURCE_DIR) + "/cases/caltime/six-position-plan.json");
  ASSERT_EQ(plan.positions.size(), 4u);
  const CaltimeConditions c;
  const CaltimeSpectra s = source_spectra();
  plan_time(c, s, KernelChoice::kExact, plan);
  double sum = 0.0;
  for (const auto& p : plan.positions) {
    ASSERT_TRUE(p.result.dt_s);
    const TargetResult r = shortest_dt(c, s, p.sensor, p.axis, p.bubble, KernelChoice::kExact, p.term, p.target);
    EXPECT_DOUBLE_EQ(*r.dt_s, *p.result.dt_s);
    sum += p.count * *r.dt_s;
  }
  EXPECT_DOUBLE_EQ(plan.total_s, sum);
  // A target that the horizontal accelerometer's noise never reaches without a bubble level
  // (its g pickup levels off near 1e-4 g (9.7e-5 g)): the total is infinite, and says so.
  plan.positions = {{"horizontal bias", Sensor::kAccelerometer, SensorAxis::kHorizontal, BubbleModel::kNone, "beta4", 1e-6, 1, {}}};
  plan_time(c, s, KernelChoice::kExact, plan);
  EXPECT_FALSE(plan.positions[0].result.dt_noise_s.has_value());
  EXPECT_TRUE(std::isinf(plan.total_s));
}

}  // namespace
}  // namespace isu
