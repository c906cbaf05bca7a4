// The count error of one fixed instrument (issue 29): a pulse count read from a random phase errs
// with variance f(1 - f), f the fractional part of its true count, 1/6 only on average over
// instruments. The solve weighs with the average (it cannot know f better than its own prediction,
// about a third of a count); this checks that, for one fixed instrument without noise, the scatter
// of its estimates is the sandwich covariance of that weighing with each reading's own f(1 - f),
// which is what the output's "quantization" remark and docs/calibration.md say.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibration/calibration_model.h"
#include "calibration/calibration_simulation.h"
#include "calibration/calibration_solve.h"
#include "calibration/plan_information.h"
#include "models/json_fields.h"

namespace {

using namespace isu;

double frac(double x) { return x - std::floor(x); }

#if !defined(__SANITIZE_ADDRESS__)
TEST(CountError, OneFixedInstrumentsEstimatesScatterAsTheSandwichOfItsFractionalCounts) {
  const std::string path = std::string(ISU_SOURCE_DIR) + "/cases/plans/standard-24-with-rotations.json";
  const CalibrationPlan plan = load_calibration_plan(path);
  InstrumentSpec inst = default_instrument_spec();
  inst.nominal = display_to_si(example_truth());
  const Eigen::VectorXd truth = display_to_si(example_truth());

  // The whitened Jacobian (σ² = 1/6 pulse², 2 x 0.01/6) and each reading's true variance over the
  // counter's phase, relative to the assumed one.
  const int P = int(plan.positions.size());
  Eigen::MatrixXd J(6 * P, kCoefficientCount);
  Eigen::VectorXd ratio(6 * P);
  for (int i = 0; i < P; ++i) {
    const PlanPosition& p = plan.positions[std::size_t(i)];
    J.middleRows(6 * i, 6) = position_jacobian(plan, p, inst, nullptr, true);
    const PositionEnvironment env = position_environment(plan, p);
    const double dt = std::round(p.data_time_s * plan.clock_hz) / plan.clock_hz;
    for (int k = 0; k < 3; ++k) {
      const GyroCoefficients<double> cg = truth.segment<kGyroTermCount>(gyro_index(k, 0));
      const double f = frac(predicted_gyro_pulses(env, inst, k, cg, dt));
      ratio[6 * i + k] = f * (1 - f) / (1.0 / 6.0);
      const AccelCoefficients<double> ca = truth.segment<kAccelTermCount>(accel_index(k, 0));
      const double diff = predicted_accel_difference(env, inst, k, ca, dt);
      const double bias = 10000.0 * dt;  // each string's count at zero input (the readings' default)
      const double f1 = frac(10.0 * (bias - diff / 2.0)), f2 = frac(10.0 * (bias + diff / 2.0));
      ratio[6 * i + 3 + k] = 0.01 * (f1 * (1 - f1) + f2 * (1 - f2)) / (2.0 * 0.01 / 6.0);
    }
  }
  const Eigen::MatrixXd C = (J.transpose() * J).inverse();  // what the solve reports
  const Eigen::MatrixXd S = C * J.transpose() * ratio.asDiagonal() * J * C;  // what one instrument has

  const int seeds = 150;
  const std::vector<std::string> names = {"gyro1.bias", "gyro2.bias", "gyro3.bias", "gyro1.scale_factor", "gyro2.scale_factor",
                                          "gyro3.scale_factor", "accelerometer1.bias", "accelerometer2.bias", "accelerometer3.bias"};
  std::vector<double> sum2(names.size(), 0.0);
  for (int s = 1; s <= seeds; ++s) {
    SimulationOptions so;
    so.seed = std::uint64_t(s);
    const CalibrationReadings rd = simulate_readings(plan, inst, example_truth(), so);
    const CalibrationResult cal = calibrate(rd, SolveOptions{});
    for (std::size_t c = 0; c < names.size(); ++c) {
      const int i = coefficient_index(names[c]);
      sum2[c] += std::pow(cal.estimate[i] - example_truth()[i], 2);
      if (s == 1) {
        EXPECT_NEAR(cal.one_sigma[i], std::sqrt(C(i, i)), 0.02 * std::sqrt(C(i, i))) << names[c];
      }
    }
  }
  int off_average = 0;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const int i = coefficient_index(names[c]);
    // The scatter over 150 phases against the sandwich: χ²(150)/150, 99.9 % range [0.66, 1.40].
    const double z = sum2[c] / seeds / S(i, i);
    EXPECT_GT(z, 0.66) << names[c] << ": sandwich " << std::sqrt(S(i, i)) << ", reported " << std::sqrt(C(i, i));
    EXPECT_LT(z, 1.40) << names[c] << ": sandwich " << std::sqrt(S(i, i)) << ", reported " << std::sqrt(C(i, i));
    off_average += std::abs(S(i, i) / C(i, i) - 1.0) > 0.2;
  }
  // The distinction is real for this instrument: some one-sigma differs from the average's by 10 %.
  EXPECT_GT(off_average, 0);
}
#endif

}  // namespace
