// The public API as a consumer sees it: only <isu/...> headers (include/isu, the API line of
// cmake/install_headers.cmake), and each header's documented example, run as written there.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <isu/isu.h>

namespace isu {
namespace {

// isu/budget.h's example.
TEST(PublicApi, TheBudgetExample) {
  isu::BudgetRequest request;                       // Chart 6-10 instrument, latitude 45°
  isu::apply_override(request.spec, "gyro.bias=0.1 deg/h");
  const isu::BudgetResult r =
      isu::run_budget_case(request, isu::nominal_case(1, request.earth.latitude_rad), isu::Method::kGyrocompass);
  const double east_arcsec = r.one_sigma.cone.east / isu::unit::kArcsec;   // 3505.84
  EXPECT_NEAR(east_arcsec, 3505.84, 0.005);
}

// isu/instrument.h's example, and isu/errors.h's InputError naming the field.
TEST(PublicApi, TheInstrumentExampleAndItsErrors) {
  isu::InstrumentSpec spec = isu::default_instrument_spec();
  isu::apply_override(spec, "accelerometer.bias=30 ug");
  std::string why;
  EXPECT_TRUE(spec.IsValid(&why)) << why;
  try {
    isu::apply_override(spec, "gyro.bias=-1 deg/h");
    FAIL() << "a negative one-sigma was accepted";
  } catch (const isu::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gyro"), std::string::npos) << e.what();
  }
}

// isu/caltime.h's example: the gyro's vertical-axis errors over 10 and 20 minutes fall with the data time.
TEST(PublicApi, TheCaltimeExample) {
  isu::CaltimeConditions c;   // Chart 6-10 instrument, the source's earth
  const isu::CaltimeCurve curve = isu::caltime_curve(c, isu::source_spectra(), isu::Sensor::kGyro,
      isu::SensorAxis::kVertical, isu::BubbleModel::kNone, isu::KernelChoice::kExact, {600.0, 1200.0});
  ASSERT_EQ(curve.dt_s.size(), 2u);
  ASSERT_EQ(curve.noise.size(), 2u);
  EXPECT_GT(curve.noise[1].beta1_deg_h, 0.0);
  EXPECT_LT(curve.noise[1].beta1_deg_h, curve.noise[0].beta1_deg_h);  // longer data, smaller noise part
}

// isu/calibration.h's example: the shipped 24-position plan solved; gyro 1's bias within 5 sigma.
TEST(PublicApi, TheCalibrationExample) {
  const std::string plan = isu::cases_dir("plans") + "/standard-24-with-rotations.json";
  const isu::CalibrationReadings readings = isu::simulate_readings(isu::load_calibration_plan(plan),
      isu::default_instrument_spec(), isu::example_truth(), isu::SimulationOptions{});
  isu::SolveOptions options;
  options.quantization = readings.quantized;
  const isu::CalibrationResult r = isu::calibrate(readings, options);   // r.estimate, r.one_sigma, r.covariance
  EXPECT_EQ(r.covariance.rows(), 60);
  EXPECT_LT(std::abs(r.estimate[0] - isu::example_truth()[0]), 5 * r.one_sigma[0]);
}

}  // namespace
}  // namespace isu
