// Charts 4-1..4-14: the autodiff sensitivities of the real alignment computations,
// checked against finite differences and against the exact nonlinear computation,
// for every orientation case, method, several latitudes and the aiding options.
#include <cmath>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "budget/alignment_geometry.h"
#include "budget/error_measures.h"
#include "budget/sensitivity.h"
#include "models/input_error.h"
#include "models/orientation.h"
#include "models/units.h"

namespace isu {
namespace {

using Param = std::tuple<int, Method, double, int>;  // case, method, latitude (deg), aids variant

AlignmentAids aids_variant(int v) {
  AlignmentAids a;
  if (v == 1) a.known_latitude = a.known_zenith = true;
  if (v == 2) a.known_gravity = a.known_earth_rate = true;
  return a;
}

AlignmentGeometry geometry_for(const Param& p) {
  const auto [c, method, lat_deg, aids] = p;
  Earth earth = Earth::source_default();
  earth.latitude_rad = lat_deg * unit::kDeg;
  const Mat3 T = nominal_case(c, earth.latitude_rad).T_earth_from_body;
  return make_alignment_geometry(method, T, earth, aids_variant(aids), Vec3::UnitX(), Vec3::UnitY());
}

class AlignmentSuite : public ::testing::TestWithParam<Param> {};

TEST_P(AlignmentSuite, NominalInputsReproduceTheTrueMatrix) {
  const auto geo = geometry_for(GetParam());
  const Mat3 T = computed_alignment(geo, Eigen::VectorXd::Zero(geo.input_count()));
  EXPECT_LT((T - geo.T_true).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((alignment_sensitivity(geo).T_computed - geo.T_true).cwiseAbs().maxCoeff(), 1e-14);
}

TEST_P(AlignmentSuite, AutodiffMatchesCentralDifferences) {
  const auto geo = geometry_for(GetParam());
  const auto s = alignment_sensitivity(geo);
  const double h = 1e-5;
  for (int k = 0; k < geo.input_count(); ++k) {
    Eigen::VectorXd xp = Eigen::VectorXd::Zero(geo.input_count()), xm = xp;
    xp[k] = h;
    xm[k] = -h;
    const Mat3 d = (computed_alignment(geo, xp) - computed_alignment(geo, xm)) / (2 * h);
    const Mat3 dTTt = d * geo.T_true.transpose();
    for (int e = 0; e < 9; ++e) {
      EXPECT_NEAR(s.J_dT_dx(e, k), d(e / 3, e % 3), 1e-8) << "dT element " << e << " input " << k;
      EXPECT_NEAR(s.J_dTTt_dx(e, k), dTTt(e / 3, e % 3), 1e-8) << "dTTt element " << e << " input " << k;
    }
  }
  if (geo.method == Method::kLevel) {
    const Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
    const Mat3 d = (computed_alignment(geo, z, h) - computed_alignment(geo, z, -h)) / (2 * h);
    for (int e = 0; e < 9; ++e) EXPECT_NEAR(s.J_dT_dalpha[e], d(e / 3, e % 3), 1e-8);
  }
}

TEST_P(AlignmentSuite, LinearisedRotationMatchesTheExactOneForSmallErrors) {
  const auto geo = geometry_for(GetParam());
  const auto s = alignment_sensitivity(geo);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1e-5);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd x(geo.input_count());
    for (int k = 0; k < x.size(); ++k) x[k] = n(rng);
    if (geo.method == Method::kLevel) x.tail<3>().setZero();
    const Mat3 exact = computed_alignment(geo, x);
    const Eigen::Matrix<double, 9, 1> lin_dT = s.J_dT_dx * x, lin_dTTt = s.J_dTTt_dx * x;
    Mat3 dT, dTTt;
    for (int e = 0; e < 9; ++e) {
      dT(e / 3, e % 3) = lin_dT[e];
      dTTt(e / 3, e % 3) = lin_dTTt[e];
    }
    // Second-order remainder: |x|^2 ~ 1e-10 relative to first-order terms ~ 1e-5.
    EXPECT_LT((exact - geo.T_true - dT).cwiseAbs().maxCoeff(), 1e-8);
    // With the aids T is not orthonormal: its rotation (polar factor) is, to first order,
    // the antisymmetric part of dT T^t; without them dT T^t is antisymmetric already.
    const Mat3 skew = 0.5 * (dTTt - dTTt.transpose());
    const double lin = total_rotation(skew), ex = exact_rotation_angle(geo.T_true, exact);
    EXPECT_NEAR(ex, lin, 1e-3 * lin + 1e-12) << "trial " << trial;
    for (int axis = 0; axis < 3; ++axis) {
      const ConeAngles c = cone_angles(dTTt);
      const double lin_c = axis == 0 ? c.up : axis == 1 ? c.east : c.north;
      EXPECT_NEAR(exact_cone_angle(geo.T_true, exact, axis), lin_c, 1e-3 * lin_c + 1e-12);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    CasesMethodsLatitudes, AlignmentSuite,
    ::testing::Combine(::testing::Values(1, 2, 3, 4),
                       ::testing::Values(Method::kLevel, Method::kGyrocompass, Method::kMirror),
                       ::testing::Values(-30.0, 10.0, 45.0, 70.0), ::testing::Values(0, 1)));

INSTANTIATE_TEST_SUITE_P(SurveyedMagnitudes, AlignmentSuite,
                         ::testing::Combine(::testing::Values(1, 2, 3, 4),
                                            ::testing::Values(Method::kLevel, Method::kGyrocompass),
                                            ::testing::Values(45.0), ::testing::Values(2)));

// dT T^t is antisymmetric to first order whenever the computed T is orthonormal: every
// method without the aids. The aids (known latitude, zenith, |g|, Omega) replace a
// measured quantity by a surveyed one and leave T unnormalised to first order.
TEST(Antisymmetry, DTTtIsAntisymmetricWhenTIsOrthonormal) {
  for (int c = 1; c <= 4; ++c)
    for (Method m : {Method::kLevel, Method::kGyrocompass, Method::kMirror})
      for (double lat : {-30.0, 45.0, 70.0})
        {
          const auto s = alignment_sensitivity(geometry_for({c, m, lat, 0}));
          for (int k = 0; k < s.J_dTTt_dx.cols(); ++k)
            for (int i = 0; i < 3; ++i)
              for (int j = 0; j < 3; ++j)
                EXPECT_NEAR(s.J_dTTt_dx(3 * i + j, k), -s.J_dTTt_dx(3 * j + i, k), 1e-13)
                    << "case " << c << " " << method_name(m) << " lat " << lat;
        }
}

// Textbook closed form: the level error equals the horizontal part of the normalised
// accelerometer error, |(I - U U^t) x_g| (accelerometer error / g).
TEST(ClosedForms, LevelErrorIsAccelerometerErrorOverG) {
  for (double lat : {0.0, 45.0, 60.0})
    for (int c = 1; c <= 4; ++c)
      for (Method m : {Method::kLevel, Method::kGyrocompass})
        for (int k = 0; k < 3; ++k) {
          const auto geo = geometry_for({c, m, lat, 0});
          const auto s = alignment_sensitivity(geo);
          const double eps = 1e-6;  // d(g.B_k)/g: a bias of 1e-6 g on body axis k
          Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
          x[k] = eps;
          const Eigen::Matrix<double, 9, 1> v = s.J_dTTt_dx * x;
          const Vec3 U = geo.T_true.row(0).transpose();
          const double expected = ((Mat3::Identity() - U * U.transpose()) * Vec3::Unit(k) * eps).norm();
          EXPECT_NEAR(std::hypot(v[1], v[2]), expected, 1e-15) << "case " << c << " axis " << k;
        }
}

// Textbook closed form: the gyrocompass azimuth error is east gyro error / (Omega cos phi).
TEST(ClosedForms, GyrocompassAzimuthErrorIsEastGyroErrorOverOmegaCosLatitude) {
  for (double lat : {0.0, 30.0, 45.0, 75.0})
    for (int c = 1; c <= 4; ++c) {
      const auto geo = geometry_for({c, Method::kGyrocompass, lat, 0});
      const auto s = alignment_sensitivity(geo);
      const double delta = 0.01 * unit::kDegPerHour;  // an east-axis rate error
      const Vec3 E_body = geo.T_true.row(1).transpose();
      Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
      x.tail<3>() = E_body * delta / geo.earth.earth_rate_rad_s;
      const double azimuth = (s.J_dTTt_dx * x)[5];  // (dT T^t)(1,2), 0-based: rotation about up
      EXPECT_NEAR(std::abs(azimuth), delta / (geo.earth.earth_rate_rad_s * std::cos(lat * unit::kDeg)),
                  1e-12 * delta / geo.earth.earth_rate_rad_s)
          << "case " << c << " latitude " << lat;
    }
}

TEST(Degenerate, GyrocompassAtThePoleIsAClearError) {
  Earth e = Earth::source_default();
  e.latitude_rad = 90.0 * unit::kDeg;
  try {
    make_alignment_geometry(Method::kGyrocompass, nominal_case(1, e.latitude_rad).T_earth_from_body, e, {},
                            Vec3::UnitX(), Vec3::UnitY());
    FAIL();
  } catch (const GeometryError& err) {
    EXPECT_NE(std::string(err.what()).find("parallel to the vertical"), std::string::npos);
  }
}

TEST(Degenerate, LevelAlignmentWithAVerticalMirrorIsAClearError) {
  const Earth e = Earth::source_default();
  EXPECT_THROW(make_alignment_geometry(Method::kLevel, nominal_case(1, e.latitude_rad).T_earth_from_body, e, {},
                                       Vec3::UnitZ(), Vec3::UnitY()),
               GeometryError);
  EXPECT_THROW(make_alignment_geometry(Method::kMirror, nominal_case(1, e.latitude_rad).T_earth_from_body, e, {},
                                       Vec3::UnitX(), Vec3::UnitX()),
               GeometryError);
}

TEST(Level, MirrorAzimuthOfTheNominalCasesIsTheSources) {
  // Chart 4-1's alpha: 90 deg in Cases 1-3, 116.57 deg (180 - atan(2)) in Case 4.
  const Earth e = Earth::source_default();
  for (int c = 1; c <= 4; ++c) {
    const auto geo = make_alignment_geometry(Method::kLevel, nominal_case(c, e.latitude_rad).T_earth_from_body, e, {},
                                             Vec3::UnitX(), Vec3::UnitY());
    EXPECT_NEAR(geo.alpha_rad / unit::kDeg, c < 4 ? 90.0 : 180.0 - std::atan(2.0) / unit::kDeg, 1e-12);
  }
}

}  // namespace
}  // namespace isu
