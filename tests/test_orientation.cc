#include <cmath>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "models/input_error.h"
#include "models/orientation.h"
#include "models/units.h"

namespace isu {
namespace {

const Vec3 kU(1, 0, 0), kE(0, 1, 0), kN(0, 0, 1);

Vec3 body_axis_in_earth(const Mat3& T, int j) { return T.col(j); }

class NominalCases : public ::testing::TestWithParam<double> {};

TEST_P(NominalCases, AreRotationsWithTheirGeometricDefinitions) {
  const double lat = GetParam() * unit::kDeg;
  const Vec3 W(std::sin(lat), 0.0, std::cos(lat));
  const double s3 = 1.0 / std::sqrt(3.0);
  for (int c = 1; c <= 4; ++c) {
    const Mat3 T = nominal_case(c, lat).T_earth_from_body;
    EXPECT_LT((T * T.transpose() - Mat3::Identity()).norm(), 1e-14) << "case " << c;
    EXPECT_NEAR(T.determinant(), 1.0, 1e-14) << "case " << c;
  }
  const Mat3 T1 = nominal_case(1, lat).T_earth_from_body;
  EXPECT_LT((body_axis_in_earth(T1, 0) - kE).norm(), 1e-15);
  EXPECT_LT((body_axis_in_earth(T1, 1) - kN).norm(), 1e-15);
  EXPECT_LT((body_axis_in_earth(T1, 2) - kU).norm(), 1e-15);

  const Mat3 T2 = nominal_case(2, lat).T_earth_from_body;
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(body_axis_in_earth(T2, j).dot(kU), s3, 1e-15);
  EXPECT_NEAR(body_axis_in_earth(T2, 0).dot(kN), 0.0, 1e-15);  // B1 in the up-east plane
  EXPECT_GT(body_axis_in_earth(T2, 0).dot(kE), 0.0);

  const Mat3 T3 = nominal_case(3, lat).T_earth_from_body;
  EXPECT_LT((body_axis_in_earth(T3, 0) - kE).norm(), 1e-15);
  EXPECT_LT((body_axis_in_earth(T3, 2) - W).norm(), 1e-15);  // B3 along earth rate

  const Mat3 T4 = nominal_case(4, lat).T_earth_from_body;
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(body_axis_in_earth(T4, j).dot(W), s3, 1e-15);
  EXPECT_NEAR(body_axis_in_earth(T4, 0).dot(W.cross(kE)), 0.0, 1e-15);  // B1 in the W-E plane
  EXPECT_GT(body_axis_in_earth(T4, 0).dot(kE), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Latitudes, NominalCases, ::testing::Values(-60.0, 0.0, 20.0, 45.0, 70.0, 89.0));

TEST(NominalCases, SourcePrintedComponentsAt45Degrees) {
  const double lat = 45.0 * unit::kDeg;
  // Chart 3-4: g.B2 = -g sin(colatitude), g.B3 = g cos(colatitude); w.B3 = w.
  const Mat3 T3 = nominal_case(3, lat).T_earth_from_body;
  EXPECT_NEAR(T3(0, 1), -std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(T3(0, 2), std::sqrt(0.5), 1e-15);
  // Chart 3-5: U row (0.408, -0.092, 0.908), printed truncated as 0.407, -0.093, 0.907.
  const Mat3 T4 = nominal_case(4, lat).T_earth_from_body;
  EXPECT_NEAR(T4(0, 0), 1.0 / std::sqrt(6.0), 1e-15);
  EXPECT_NEAR(T4(0, 1), 1.0 / std::sqrt(6.0) - 0.5, 1e-15);
  EXPECT_NEAR(T4(0, 2), 1.0 / std::sqrt(6.0) + 0.5, 1e-15);
}

TEST(Orientation, YawPitchRollConvention) {
  const Mat3 T0 = matrix_from_yaw_pitch_roll(0, 0, 0);
  EXPECT_LT((T0.col(0) - kN).norm(), 1e-15);   // B1 forward = north
  EXPECT_LT((T0.col(1) - kE).norm(), 1e-15);   // B2 right = east
  EXPECT_LT((T0.col(2) + kU).norm(), 1e-15);   // B3 down
  const Mat3 T90 = matrix_from_yaw_pitch_roll(90 * unit::kDeg, 0, 0);
  EXPECT_LT((T90.col(0) - kE).norm(), 1e-15);  // yaw 90: forward = east
  const Mat3 Tp = matrix_from_yaw_pitch_roll(0, 30 * unit::kDeg, 0);
  EXPECT_NEAR(Tp.col(0).dot(kU), std::sin(30 * unit::kDeg), 1e-15);  // nose up
}

TEST(Orientation, QuaternionAndMatrixAreChecked) {
  EXPECT_LT((matrix_from_quaternion(1, 0, 0, 0, "q") - Mat3::Identity()).norm(), 1e-15);
  EXPECT_THROW(matrix_from_quaternion(1, 0.1, 0, 0, "q"), InputError);
  Mat3 skew = Mat3::Identity();
  skew(0, 1) = 1e-3;
  EXPECT_THROW(orientation_from_matrix(skew, "x", "T"), InputError);
  Mat3 mirror = Mat3::Identity();
  mirror(2, 2) = -1;
  try {
    orientation_from_matrix(mirror, "x", "file.json: T");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("left-handed"), std::string::npos);
  }
}

TEST(Orientation, FileForms) {
  const std::string path = ::testing::TempDir() + "/isu_orientation.json";
  {
    std::ofstream(path) << R"({"name": "tilted", "yaw_pitch_roll_deg": [30, 2, -1]})";
  }
  const Orientation o = parse_orientation_argument(path, 0.7);
  EXPECT_EQ(o.name, "tilted");
  EXPECT_LT((o.T_earth_from_body - matrix_from_yaw_pitch_roll(30 * unit::kDeg, 2 * unit::kDeg, -1 * unit::kDeg)).norm(), 1e-15);
  {
    std::ofstream(path) << R"({"T": [[0,0,1],[1,0,0],[0,1,0]], "yaw": 3})";
  }
  try {
    parse_orientation_argument(path, 0.7);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key \"yaw\""), std::string::npos);
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace isu
