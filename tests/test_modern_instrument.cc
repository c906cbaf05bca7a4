// Issue 14, a modern instrument: the random walk's closed forms against quadrature, the Markov
// bias instability against its Allan peak, datasheet terms mapped onto Chart 6-1, the budget's noise
// part against the textbook closed forms (level ~ accelerometer error / g, gyrocompass azimuth ~
// east-gyro error / (W cos(phi)), white noise ~ 1/sqrt(dt)), and --target answers recomputed.
#include <cmath>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "budget/budget.h"
#include "caltime/caltime.h"
#include "caltime/noise_integral.h"
#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = unit::kPi;

nlohmann::json mems_json() {
  return nlohmann::json::parse(R"J({
    "name": "tactical MEMS",
    "gyro": {"datasheet": {"angle_random_walk": "0.1 deg/sqrt(h)", "bias_instability": "0.5 deg/h", "scale_factor": "300 ppm",
                           "misalignment": "0.05 mrad", "g_sensitivity": "3 deg/h/g"}},
    "accelerometer": {"datasheet": {"velocity_random_walk": "0.03 m/s/sqrt(h)", "bias_repeatability": "50 ug",
                                    "scale_factor": "200 ppm"}}})J");
}

InstrumentSpec spec_of(const std::string& text) { return parse_instrument_spec(nlohmann::json::parse(text), "spec.json"); }

// A laboratory with no motion: only the instruments' own noise remains.
CaltimeSpectra quiet_laboratory() {
  CaltimeSpectra s = source_spectra();
  s.angular_displacement = Spectrum{};
  s.environment_acceleration = Spectrum{};
  s.gyro_noise = Spectrum{};
  return s;
}

TEST(RandomWalk, TheAverageReferredToTheEndOfTheDataHasVarianceKSquaredDtOver3) {
  // Independent of the closed form: the kernel |(1 - e^{-iw})/(iw) - 1|^2, w = 2 pi f dt, of "average
  // minus the value at the end", integrated against K^2 / (2 pi^2 f^2) by quadrature.
  const double K = 3e-7, dt = 250.0;
  const auto integrand = [&](double f) {
    const double w = 2.0 * kPi * f * dt;
    const double re = (w < 1e-6 ? 1.0 - w * w / 6.0 : std::sin(w) / w) - 1.0;
    const double im = w < 1e-6 ? -w / 2.0 : (std::cos(w) - 1.0) / w;
    return K * K / (2.0 * kPi * kPi * f * f) * (re * re + im * im);
  };
  double quadrature = 0.0;
  for (double a = 0.0; a < 2000.0 / dt; a += 0.5 / dt)
    quadrature += boost::math::quadrature::gauss_kronrod<double, 61>::integrate(integrand, a, a + 0.5 / dt, 5, 1e-12);
  quadrature += K * K / (2.0 * kPi * kPi) / (2000.0 / dt);  // the tail, where the kernel's mean is 1
  Spectrum rrw;
  rrw.random_walk = K;
  EXPECT_NEAR(average_variance(rrw, dt), K * K * dt / 3.0, 1e-12 * K * K * dt);
  EXPECT_NEAR(quadrature, K * K * dt / 3.0, 2e-3 * K * K * dt / 3.0);
  // The report kernel and the brute-force reference take the same closed form.
  EXPECT_NEAR(report_average_variance(rrw, dt), K * K * dt / 3.0, 1e-12 * K * K * dt);
}

TEST(RandomWalk, AllanDeviationIsKSqrtTauOver3AndMatchesTheQuadratureOfTheSameSpectrum) {
  const double K = 2.66e-5;  // a Kalibr gyroscope_random_walk, rad/s^2/sqrt(Hz)
  DatasheetNoise d;
  d.rate_random_walk = K;
  const Spectrum closed = spectrum_from_datasheet(d, "rrw");
  Spectrum segment;  // the same 1/f^2 law as an ordinary segment: the Allan kernel makes it integrable
  segment.segments = {{0.0, kInf, K * K / (2.0 * kPi * kPi), -2.0}};
  for (double tau : {1.0, 30.0, 1000.0}) {
    EXPECT_NEAR(std::sqrt(allan_variance(closed, tau)), K * std::sqrt(tau / 3.0), 1e-12 * K * std::sqrt(tau)) << tau;
    EXPECT_NEAR(allan_variance(segment, tau), K * K * tau / 3.0, 1e-6 * K * K * tau / 3.0) << tau;
  }
  // The spectrum's value is the law itself.
  EXPECT_NEAR(closed(0.01), K * K / (2.0 * kPi * kPi * 1e-4), 1e-12 * closed(0.01));
}

TEST(RandomWalk, ASpectraFileWithARateRandomWalkNowWorksInCaltime) {
  CaltimeSpectra s = parse_spectra(nlohmann::json::parse(R"J({"gyro_noise": {"datasheet": {"rate_random_walk": "0.01 deg/h/sqrt(h)"}},
      "angular_displacement": {"unit": "rad^2/Hz", "segments": []}})J"), "rrw.json");
  CaltimeConditions c;
  const double K = 0.01 * unit::kDegPerHour / std::sqrt(unit::kHour);
  for (double dt : {60.0, 600.0, 6000.0}) {
    const auto e = noise_errors(c, s, Sensor::kGyro, SensorAxis::kVertical, BubbleModel::kNone, KernelChoice::kExact, dt);
    EXPECT_NEAR(e.beta1_deg_h * unit::kDegPerHour, K * std::sqrt(dt / 3.0), 1e-9 * K * std::sqrt(dt)) << dt;
  }
}

TEST(BiasInstability, WithACorrelationTimeItsAllanDeviationPeaksAtTheFlickerFloor) {
  DatasheetNoise d;
  d.bias_instability = 0.5 * unit::kDegPerHour;
  d.bias_instability_correlation_time_s = 100.0;
  const Spectrum s = spectrum_from_datasheet(d, "markov");
  double peak = 0.0, at = 0.0;
  for (double tau = 20.0; tau < 1000.0; tau *= 1.01) {
    const double a = std::sqrt(allan_variance(s, tau));
    if (a > peak) peak = a, at = tau;
  }
  EXPECT_NEAR(peak, std::sqrt(2.0 * std::log(2.0) / kPi) * d.bias_instability, 1e-4 * d.bias_instability);
  EXPECT_NEAR(at / 100.0, 1.893, 0.02);
}

TEST(DatasheetSpec, EachTermBecomesItsChart61OneSigmaAndTheNoiseItsSpectrum) {
  const InstrumentSpec spec = parse_instrument_spec(mems_json(), "mems.json");
  for (int g = 0; g < 3; ++g) {
    EXPECT_DOUBLE_EQ(spec.one_sigma[gyro_index(g, kGyroScaleFactor)], 300e-6);
    EXPECT_DOUBLE_EQ(spec.one_sigma[gyro_index(g, kGyroMisalignmentS)], 5e-5);
    EXPECT_DOUBLE_EQ(spec.one_sigma[gyro_index(g, kGyroMisalignmentO)], 5e-5);
    for (int t : {kGyroUnbalanceI, kGyroUnbalanceO, kGyroUnbalanceS})
      EXPECT_NEAR(spec.one_sigma[gyro_index(g, t)], 3.0 * unit::kDegPerHour / unit::kStandardGravity, 1e-18);
    EXPECT_DOUBLE_EQ(spec.one_sigma[gyro_index(g, kGyroBias)], 0.0);  // no repeatability given: the bias is noise only
    EXPECT_NEAR(spec.one_sigma[accel_index(g, kAccelBias)], 50e-6 * unit::kStandardGravity, 1e-18);
    EXPECT_NEAR(spec.noise[std::size_t(g)].random_walk, 0.1 * unit::kDeg / std::sqrt(unit::kHour), 1e-15);
    EXPECT_NEAR(spec.noise[std::size_t(3 + g)].random_walk, 0.03 / std::sqrt(unit::kHour), 1e-15);
  }
  EXPECT_FALSE(spec.gyro_pulse_output);
  EXPECT_FALSE(spec.accel_pulse_output);
  EXPECT_EQ(spec.gyro_quantization_pulses, 0.0);
  // The white part of the spectrum is IEEE's two-sided N^2 doubled.
  EXPECT_NEAR(spec.instrument_noise(0)(10.0), 2.0 * std::pow(spec.noise[0].random_walk, 2), 1e-20);
}

TEST(DatasheetSpec, AGSensitivityInBodyAxesLandsOnEachGyrosOwnAxes) {
  // Gyro 3's default mounting: input B3, spin B2, output -B1.
  const InstrumentSpec spec = spec_of(R"J({"gyro": {"datasheet": {"g_sensitivity": ["1 deg/h/g", "2 deg/h/g", "3 deg/h/g"],
                                                                "g_sensitivity_axes": "body"}}, "accelerometer": {}})J");
  const double u = unit::kDegPerHour / unit::kStandardGravity;
  EXPECT_NEAR(spec.one_sigma[gyro_index(2, kGyroUnbalanceI)], 3.0 * u, 1e-15);
  EXPECT_NEAR(spec.one_sigma[gyro_index(2, kGyroUnbalanceO)], 1.0 * u, 1e-15);
  EXPECT_NEAR(spec.one_sigma[gyro_index(2, kGyroUnbalanceS)], 2.0 * u, 1e-15);
  // Gyro 1: input B1, spin B2, output B3.
  EXPECT_NEAR(spec.one_sigma[gyro_index(0, kGyroUnbalanceI)], 1.0 * u, 1e-15);
  EXPECT_NEAR(spec.one_sigma[gyro_index(0, kGyroUnbalanceO)], 3.0 * u, 1e-15);
}

TEST(DatasheetSpec, TermsGivenTwiceOrThatTheModelLacksAreRefusedByName) {
  const auto refused = [](const std::string& text, std::initializer_list<const char*> words) {
    try {
      spec_of(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      for (const char* w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what() << " lacks " << w;
    }
  };
  refused(R"J({"gyro": {"one_sigma": {"bias": "1 deg/h"}, "datasheet": {"bias_repeatability": "1 deg/h"}}, "accelerometer": {}})J",
          {"gyro.datasheet.bias_repeatability", "gyro1.bias", "also given by", "gyro.one_sigma.bias"});
  refused(R"J({"gyro": {"datasheet": {"scale_factor_asymmetry": "100 ppm"}}, "accelerometer": {}})J",
          {"scale_factor_asymmetry", "no scale-factor asymmetry"});
  refused(R"J({"gyro": {"pulse_weight": "1 arcsec/pulse", "datasheet": {"resolution": "0.1 arcsec"}}, "accelerometer": {}})J",
          {"gyro.datasheet.resolution", "given twice"});
  refused(R"J({"gyro": {"datasheet": {"angle_random_walk": "0.1 deg/sqrt(h)", "random_walk": "0.1 deg/sqrt(h)"}}, "accelerometer": {}})J",
          {"random_walk", "given twice"});
  refused(R"J({"gyro": {"datasheet": {"angle_random_walk": "0.1 deg/h"}}, "accelerometer": {}})J", {"angle_random_walk", "deg/h"});
  refused(R"J({"gyro": {"datasheet": {"bias_instability": "0.5 deg/h", "bias_instability_correlation_time": "100 s",
              "bias_instability_corner": "1 Hz"}}, "accelerometer": {}})J", {"bias_instability_corner", "Markov"});
}

TEST(DatasheetSpec, ASpecValidatesItsNoiseTermsNamingTheField) {
  InstrumentSpec spec = default_instrument_spec();
  std::string why;
  EXPECT_TRUE(spec.IsValid(&why)) << why;
  spec.noise[4].random_walk = -1.0;
  EXPECT_FALSE(spec.IsValid(&why));
  EXPECT_NE(why.find("accelerometer2.noise.random_walk"), std::string::npos) << why;
  spec.noise[4].random_walk = 0.0;
  spec.noise[1].quantization = 1e-6;
  EXPECT_FALSE(spec.IsValid(&why));
  EXPECT_NE(why.find("gyro2.noise.sample_time_s"), std::string::npos) << why;
  spec.noise[1].sample_time_s = 0.01;
  spec.noise[0].bias_instability_low_corner_hz = 2.0;
  EXPECT_FALSE(spec.IsValid(&why));
  EXPECT_NE(why.find("gyro1.noise.bias_instability_low_corner_hz"), std::string::npos) << why;
}

TEST(DatasheetSpec, AResolutionIsThePulseWeightAndTheSpecRoundTrips) {
  const InstrumentSpec spec = spec_of(R"J({"gyro": {"datasheet": {"resolution": "0.01 arcsec", "angle_random_walk": "0.1 deg/sqrt(h)",
      "bias_instability": "0.5 deg/h", "bias_instability_correlation_time": "300 s"}},
      "accelerometer": {"datasheet": {"resolution": "1e-5 m/s", "acceleration_random_walk": "1e-5 m/s^2/sqrt(s)"}},
      "held": ["gyro2.unbalance_I"]})J");
  EXPECT_TRUE(spec.gyro_pulse_output);
  EXPECT_NEAR(spec.gyro_pulse_weight_rad, 0.01 * unit::kArcsec, 1e-20);
  EXPECT_NEAR(spec.accel_pulses_per_s_per_mps2, 1e5, 1e-6);
  EXPECT_EQ(spec.gyro_quantization_pulses, 1.0);  // one least significant bit
  const InstrumentSpec back = parse_instrument_spec(spec_to_json(spec), "back.json");
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(back.noise[std::size_t(k)].random_walk, spec.noise[std::size_t(k)].random_walk, 1e-12 * spec.noise[std::size_t(k)].random_walk + 1e-300);
    EXPECT_NEAR(back.noise[std::size_t(k)].rate_random_walk, spec.noise[std::size_t(k)].rate_random_walk, 1e-9 * spec.noise[std::size_t(k)].rate_random_walk + 1e-300);
    EXPECT_NEAR(back.noise[std::size_t(k)].bias_instability_correlation_time_s, spec.noise[std::size_t(k)].bias_instability_correlation_time_s, 1e-9);
  }
  EXPECT_NEAR(back.gyro_pulse_weight_rad, spec.gyro_pulse_weight_rad, 1e-18);
  EXPECT_EQ(back.held_names(), std::vector<std::string>{"gyro2.unbalance_I"});
}

BudgetRequest noise_request(const std::string& spec_text, double dt, Method m) {
  BudgetRequest req;
  req.spec = spec_of(spec_text);
  req.spectra = quiet_laboratory();
  req.orientations = {nominal_case(1, req.earth.latitude_rad), nominal_case(2, req.earth.latitude_rad)};
  req.methods = {m};
  req.dt_s = dt;
  return req;
}

TEST(NoiseBudget, LevelErrorIsTheAveragedAccelerometerErrorOverG) {
  const double N = 0.03 / std::sqrt(unit::kHour);  // VRW, m/s/sqrt(s)
  for (double dt : {10.0, 600.0}) {
    const auto req = noise_request(R"J({"gyro": {}, "accelerometer": {"datasheet": {"velocity_random_walk": "0.03 m/s/sqrt(h)"}}})J", dt,
                                   Method::kLevel);
    const double expected = N / std::sqrt(dt) / req.earth.gravity_m_s2;  // sigma of the average / g
    for (const auto& r : run_budget(req)) {
      // Each tilt (about east, about north) is one horizontal accelerometer's error over g.
      EXPECT_NEAR(r.noise->dTTt(0, 1), expected, 1e-6 * expected) << r.orientation.name;
      EXPECT_NEAR(r.noise->dTTt(0, 2), expected, 1e-6 * expected) << r.orientation.name;
      EXPECT_NEAR(r.noise->cone.up, std::sqrt(2.0) * expected, 1e-6 * expected);
      EXPECT_NEAR(r.combined->cone.up, r.noise->cone.up, 1e-12);  // nothing else in this spec
    }
  }
}

TEST(NoiseBudget, GyrocompassAzimuthIsTheEastGyroErrorOverEarthRateTimesCosLatitude) {
  const double N = 0.1 * unit::kDeg / std::sqrt(unit::kHour);  // ARW, rad/sqrt(s)
  double previous = 0.0;
  for (double dt : {100.0, 400.0, 1600.0}) {
    const auto req = noise_request(R"J({"gyro": {"datasheet": {"angle_random_walk": "0.1 deg/sqrt(h)"}}, "accelerometer": {}})J", dt,
                                   Method::kGyrocompass);
    const double expected = N / std::sqrt(dt) / (req.earth.earth_rate_rad_s * std::cos(req.earth.latitude_rad));
    for (const auto& r : run_budget(req)) {
      EXPECT_NEAR(measure_value(*r.noise, ErrorMeasure::kAzimuth), expected, 1e-6 * expected) << r.orientation.name;
      EXPECT_NEAR(r.noise->cone.up, 0.0, 1e-15);  // no accelerometer noise: the vertical is exact
    }
    // White noise: each factor of 4 in dt halves the error, with the coefficient from the ARW above.
    const double now = measure_value(*run_budget(req)[0].noise, ErrorMeasure::kAzimuth);
    if (previous > 0.0) {
      EXPECT_NEAR(previous / now, 2.0, 1e-6);
    }
    previous = now;
  }
}

TEST(NoiseBudget, TheMemsGyrocompassCanNeverReachOneMilliradianAndSaysWhy) {
  BudgetRequest req;
  req.spec = parse_instrument_spec(mems_json(), "mems.json");
  req.orientations = {nominal_case(1, req.earth.latitude_rad)};
  req.methods = {Method::kGyrocompass};
  const auto results = run_budget(req);
  NoiseVarianceCache cache(req);
  const TargetAnswer a = time_to_target(req, results[0], ErrorMeasure::kAzimuth, 1e-3, cache);
  EXPECT_FALSE(a.dt_s);
  EXPECT_NE(a.reason.find("calibration-error part alone"), std::string::npos) << a.reason;
  // The floor is the g-sensitivity on the east gyro over (W cos phi): 3 deg/h / (15 deg/h cos 45 deg).
  const double closed = 3.0 / (15.0 * std::cos(req.earth.latitude_rad));
  EXPECT_NEAR(a.calibration_rad, closed, 0.02 * closed);
  EXPECT_TRUE(results[0].linearization_breaks_down());
}

TEST(NoiseBudget, ATargetsDataTimeIsConfirmedByTheBudgetAtThatTime) {
  BudgetRequest req;  // the source's instrument and laboratory
  req.orientations = {nominal_case(1, req.earth.latitude_rad), nominal_case(3, req.earth.latitude_rad)};
  req.methods = {Method::kLevel, Method::kGyrocompass};
  req.bubble = BubbleModel::kModel1;
  const auto results = run_budget(req);
  NoiseVarianceCache cache(req);
  int met = 0;
  for (const auto& r : results) {
    const ErrorMeasure m = r.method == Method::kLevel ? ErrorMeasure::kLevel : ErrorMeasure::kAzimuth;
    const double target = 1.02 * measure_value(r.one_sigma, m) + 2.0 * unit::kArcsec;
    const TargetAnswer a = time_to_target(req, r, m, target, cache);
    ASSERT_TRUE(a.dt_s) << a.reason;
    ++met;
    BudgetRequest at = req;
    at.orientations = {r.orientation};
    at.methods = {r.method};
    at.dt_s = *a.dt_s;
    EXPECT_LE(measure_value(*run_budget(at)[0].combined, m), target * (1.0 + 1e-9));
    if (*a.dt_s > kMinDataTimeS) {
      at.dt_s = *a.dt_s * 0.99;
      EXPECT_GT(measure_value(*run_budget(at)[0].combined, m), target) << "a shorter time also meets it";
    }
  }
  EXPECT_EQ(met, 4);
}

TEST(NoiseBudget, TheSpecsNoiseAndTheSpectraFilesNoiseMayNotBothBeGiven) {
  BudgetRequest req;
  req.spec = parse_instrument_spec(mems_json(), "mems.json");
  req.spectra = parse_spectra(nlohmann::json::parse(R"J({"gyro_noise": {"datasheet": {"random_walk": "0.1 deg/sqrt(h)"}}})J"), "s.json");
  req.orientations = {nominal_case(1, req.earth.latitude_rad)};
  req.methods = {Method::kGyrocompass};
  std::string why;
  EXPECT_FALSE(req.IsValid(&why));
  EXPECT_NE(why.find("given twice"), std::string::npos) << why;
  EXPECT_NE(why.find("gyro_noise"), std::string::npos) << why;
}

}  // namespace
}  // namespace isu
