// The templated models (Chart 6-1 gyro and accelerometer, Charts 4-1 and 4-2 alignment) on the
// three scalars they are written for: double (values), float (the same values to float's
// precision) and ceres::Jet (the value unchanged, the derivative the central finite difference of
// the double function). Issue 34: every template is tested on each type it may be instantiated on.
#include <cmath>
#include <functional>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "budget/gyrocompass_alignment.h"
#include "budget/level_alignment.h"
#include "models/accelerometer_model.h"
#include "models/gyro_model.h"
#include "models/units.h"

namespace isu {
namespace {

using Jet = ceres::Jet<double, 1>;

const GyroAxes kGyro{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
const AccelAxes kAccel{Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)};
const double kPulseWeight = 12.0 * unit::kArcsec;  // the source's gyro pulse, rad
const double kAccelScale = 254.0 / unit::kStandardGravity;        // the source's 254 pulses/s/g, per m/s^2

// Every coefficient non-zero at a size the source's instruments have.
template <typename T>
GyroCoefficients<T> gyro_coefficients() {
  GyroCoefficients<T> c;
  for (int i = 0; i < kGyroTermCount; ++i) c[i] = T(1e-6 * (i + 1));
  c[kGyroScaleFactor] = T(2e-4);
  c[kGyroMisalignmentS] = T(1e-4);
  c[kGyroMisalignmentO] = T(-8e-5);
  return c;
}
template <typename T>
AccelCoefficients<T> accel_coefficients() {
  AccelCoefficients<T> c;
  c[kAccelBias] = T(-0.1 * unit::kStandardGravity);
  c[kAccelScaleFactor] = T(1e-4);
  c[kAccelSecondOrder] = T(2e-6 / unit::kStandardGravity);
  c[kAccelThirdOrder] = T(3e-7 / (unit::kStandardGravity * unit::kStandardGravity));
  c[kAccelMisalignment1] = T(2e-5);
  c[kAccelMisalignment2] = T(-3e-5);
  return c;
}

template <typename T>
Eigen::Matrix<T, 3, 1> vec(double x, double y, double z) {
  return Eigen::Matrix<T, 3, 1>(T(x), T(y), T(z));
}

// f on double, and on a Jet whose derivative part is d/dx at x: value equal, derivative the central
// difference's, to `rel` of its size.
void expect_jet_matches(const std::function<double(double)>& f, const std::function<Jet(const Jet&)>& fj, double x, double h,
                        double rel) {
  const Jet out = fj(Jet(x, 0));
  EXPECT_NEAR(out.a, f(x), 1e-14 * std::max(1.0, std::abs(f(x))));
  const double fd = (f(x + h) - f(x - h)) / (2 * h);
  EXPECT_NEAR(out.v[0], fd, rel * std::max(std::abs(fd), 1e-12)) << "value " << out.a;
}

TEST(ModelScalarTypes, GyroPulseRateOnDoubleFloatAndJet) {
  const double w = 15.0 * unit::kDegPerHour;
  const auto on = [&](auto zero) {
    using T = decltype(zero);
    return gyro_pulse_rate(kGyro, gyro_coefficients<T>(), kPulseWeight, vec<T>(0.1, 0.2, 9.8), vec<T>(w, 0.3 * w, -0.2 * w));
  };
  const double d = on(0.0);
  EXPECT_NEAR(double(on(0.0f)), d, 1e-5 * std::abs(d));
  // d(pulse rate)/d(bias): 1 / (pulse weight (1 + sf)), through the Jet and by finite differences.
  const auto f = [&](double bias) {
    auto c = gyro_coefficients<double>();
    c[kGyroBias] = bias;
    return gyro_pulse_rate(kGyro, c, kPulseWeight, vec<double>(0.1, 0.2, 9.8), vec<double>(w, 0.3 * w, -0.2 * w));
  };
  const auto fj = [&](const Jet& bias) {
    GyroCoefficients<Jet> c = gyro_coefficients<double>().cast<Jet>();
    c[kGyroBias] = Jet(bias.a, 0);
    c[kGyroBias].v[0] = 1.0;
    return gyro_pulse_rate(kGyro, c, kPulseWeight, vec<Jet>(0.1, 0.2, 9.8), vec<Jet>(w, 0.3 * w, -0.2 * w));
  };
  expect_jet_matches(f, fj, gyro_coefficients<double>()[kGyroBias], 1e-9, 1e-6);
  EXPECT_NEAR(fj(Jet(gyro_coefficients<double>()[kGyroBias], 0)).v[0], 1.0 / (kPulseWeight * (1 + 2e-4)), 1e-9 / kPulseWeight);
}

TEST(ModelScalarTypes, GyroMisalignmentDerivativeThroughTheNormalisedAxis) {
  const double w = 15.0 * unit::kDegPerHour;
  const auto f = [&](double ms) {
    auto c = gyro_coefficients<double>();
    c[kGyroMisalignmentS] = ms;
    return gyro_pulse_rate(kGyro, c, kPulseWeight, vec<double>(0, 0, 9.8), vec<double>(w, w, 0));
  };
  const auto fj = [&](const Jet& ms) {
    GyroCoefficients<Jet> c = gyro_coefficients<double>().cast<Jet>();
    c[kGyroMisalignmentS] = Jet(ms.a, 0);
    return gyro_pulse_rate(kGyro, c, kPulseWeight, vec<Jet>(0, 0, 9.8), vec<Jet>(w, w, 0));
  };
  expect_jet_matches(f, fj, 1e-4, 1e-7, 1e-5);
}

TEST(ModelScalarTypes, AccelerometerForwardAndInverseOnEachType) {
  const auto rate = [&](auto zero) {
    using T = decltype(zero);
    return accel_pulse_rate(kAccel, accel_coefficients<T>(), kAccelScale, vec<T>(0.3, 9.7, 0.4));
  };
  const double d = rate(0.0);
  EXPECT_NEAR(double(rate(0.0f)), d, 1e-5 * std::abs(d));
  // The preprocessing inverts the model: back to the specific force along the misaligned input axis.
  const Eigen::Vector3d a(0.3, 9.7, 0.4);
  const double along = a.dot(accel_input_axis(kAccel, accel_coefficients<double>()));
  EXPECT_NEAR(accel_specific_force_along_input(accel_coefficients<double>(), kAccelScale, d), along, 1e-10);
  EXPECT_NEAR(double(accel_specific_force_along_input(accel_coefficients<float>(), kAccelScale, float(d))), along, 1e-5 * along);
  // d(specific force)/d(second-order coefficient) through the fixed-point inverse: -x^2 / (1 + 2 D2 x + 3 D3 x^2).
  const auto f = [&](double d2) {
    auto c = accel_coefficients<double>();
    c[kAccelSecondOrder] = d2;
    return accel_specific_force_along_input(c, kAccelScale, d);
  };
  const auto fj = [&](const Jet& d2) {
    AccelCoefficients<Jet> c = accel_coefficients<double>().cast<Jet>();
    c[kAccelSecondOrder] = d2;
    c[kAccelSecondOrder].v[0] = 1.0;
    return accel_specific_force_along_input(c, kAccelScale, Jet(d));  // a constant: Jet(d, 0) would differentiate by it too
  };
  expect_jet_matches(f, fj, accel_coefficients<double>()[kAccelSecondOrder], 1e-9 / unit::kStandardGravity, 1e-6);
}

TEST(ModelScalarTypes, AlignmentMatricesOnEachTypeAreRotations) {
  const double lat = 45.0 * unit::kDeg, g = 9.80665, W = 15.0 * unit::kDegPerHour;
  // Body = (U, E, N) tilted by small angles: g along U, earth rate in the U-N plane.
  const Eigen::Vector3d U(1, 2e-5, -1e-5), N(-1e-5, 0, 1);
  const auto level = [&](auto zero) {
    using T = decltype(zero);
    return level_alignment_matrix<T>(vec<T>(g * U.x(), g * U.y(), g * U.z()), T(0.3), Eigen::Vector3d(0, 1, 0), false, g, false, 0.0);
  };
  const auto compass = [&](auto zero) {
    using T = decltype(zero);
    const Eigen::Vector3d w = W * (std::sin(lat) * U.normalized() + std::cos(lat) * N.normalized());
    return gyrocompass_alignment_matrix<T>(vec<T>(g * U.x(), g * U.y(), g * U.z()), vec<T>(w.x(), w.y(), w.z()), false, g, false, W,
                                           false, lat);
  };
  for (const Eigen::Matrix3d& Td : {level(0.0), compass(0.0)}) EXPECT_LT((Td * Td.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT((level(0.0f).cast<double>() - level(0.0)).norm(), 1e-6);
  EXPECT_LT((compass(0.0f).cast<double>() - compass(0.0)).norm(), 1e-5);
  // The Jet's value part is the double matrix, element by element.
  const Eigen::Matrix<Jet, 3, 3> lj = level(Jet(0.0)), cj = compass(Jet(0.0));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(lj(i, j).a, level(0.0)(i, j), 1e-15);
      EXPECT_NEAR(cj(i, j).a, compass(0.0)(i, j), 1e-15);
    }
  // d(level T)/d(alpha) by the Jet against the central difference, row E (its first element).
  const auto f = [&](double alpha) {
    return level_alignment_matrix<double>(g * U, alpha, Eigen::Vector3d(0, 1, 0), false, g, false, 0.0)(1, 0);
  };
  const auto fj = [&](const Jet& alpha) {
    Jet a = alpha;
    a.v[0] = 1.0;
    return level_alignment_matrix<Jet>(vec<Jet>(g * U.x(), g * U.y(), g * U.z()), a, Eigen::Vector3d(0, 1, 0), false, g, false, 0.0)(1, 0);
  };
  expect_jet_matches(f, fj, 0.3, 1e-6, 1e-7);
}

}  // namespace
}  // namespace isu
