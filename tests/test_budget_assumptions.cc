// Budgets say what they assume (issue 29): the laboratory of the noise part, what each case is,
// level alignment's azimuth from the autocollimator; a worst case beyond the first-order analysis
// marked; units on the number options; inline yaw, pitch and roll.
#include <cmath>
#include <fstream>
#include <tuple>
#include <iterator>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include "budget/attitude_errors.h"
#include "models/orientation.h"
#include "models/units.h"
#include "tests/cli_run.h"

namespace {

using isu_test::run;
using isu_test::temp;

const std::string kCases = std::string(ISU_SOURCE_DIR) + "/cases/";

TEST(BudgetAssumptions, TheHeaderNamesTheLaboratoryTheCasesAndTheAutocollimator) {
  const auto r = run("budget --dt 10 --orientation case1,case2");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("laboratory: the source's laboratory (Appendix A: pier tilt and vibration)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("case1: up B3, north B2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("case2: up (0.577, 0.577, 0.577) in B1, B2, B3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("level alignment: its azimuth is the autocollimator's (one-sigma"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(run("budget --dt 10 --orientation case1 --out -").out);
  EXPECT_EQ(j["inputs"]["laboratory"], "the source's laboratory (Appendix A: pier tilt and vibration)");
  EXPECT_EQ(j["inputs"]["orientations"][0]["description"], "up B3, north B2");
  EXPECT_TRUE(j["inputs"]["autocollimator"].contains("azimuth_one_sigma_arcsec"));
}

TEST(BudgetAssumptions, AStillLaboratoryLeavesOnlyTheInstrumentsNoise) {
  const auto source = nlohmann::json::parse(run("budget --dt 10 --orientation case1 --method level --out -").out);
  const auto still = nlohmann::json::parse(run("budget --dt 10 --orientation case1 --method level --laboratory none --out -").out);
  EXPECT_EQ(still["inputs"]["laboratory"], "a still laboratory (no pier tilt or vibration: --laboratory none)");
  // Level alignment's noise part is mostly the pier's tilt (issue 29: up to 86 %).
  const double with = source["results"][0]["noise"]["total_rotation_rad"].get<double>();
  const double without = still["results"][0]["noise"]["total_rotation_rad"].get<double>();
  EXPECT_LT(without, 0.7 * with) << with << " " << without;
  const auto both = run("budget --dt 10 --laboratory none --spectra " + kCases + "spectra/modern-mems-and-quiet-lab.json");
  EXPECT_EQ(both.status, 2) << both.out;
  EXPECT_NE(both.out.find("--laboratory"), std::string::npos) << both.out;
  EXPECT_EQ(run("budget --dt 10 --laboratory loud").status, 2);
}

TEST(BudgetAssumptions, AWorstCaseBeyondTheFirstOrderIsMarkedAndRoundOffIsNoWarning) {
  // The tactical MEMS's gyrocompass: worst-case inputs far beyond the linear range.
  const auto r = run("budget --spec " + kCases + "instruments/tactical-mems.json --orientation case1");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("180000*"), std::string::npos) << r.out;  // 175 145 arcsec to two digits
  EXPECT_NE(r.out.find("(*: the first-order analysis breaks down"), std::string::npos) << r.out;
  // A spec of noise terms only: no worst-case inputs at all, and no warning about 1e-17 against 0.
  const std::string yaml = temp("noise-only-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(yaml) << "gyroscope_noise_density: 4.36e-5\naccelerometer_noise_density: 1.4e-4\n";
  const auto n = run("budget --spec " + yaml + " --dt 10");
  ASSERT_EQ(n.status, 0) << n.out;
  EXPECT_EQ(n.out.find("breaks down"), std::string::npos) << n.out;
  EXPECT_EQ(n.out.find("*"), std::string::npos) << n.out;
}

TEST(BudgetAssumptions, NumberOptionsTakeUnitsAndABareNumberKeepsItsMeaning) {
  const std::string a = run("budget --dt 10 --latitude 48.1 --orientation case1 --out -").out;
  const std::string b = run("budget --dt 10min --latitude 48.1deg --orientation case1 --out -").out;
  const std::string c = run("budget --dt 600s --latitude 0.83950337rad --orientation case1 --out -").out;
  const auto ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b), jc = nlohmann::json::parse(c);
  EXPECT_EQ(ja["results"], jb["results"]);
  EXPECT_NEAR(jc["inputs"]["latitude_deg"].get<double>(), 48.1, 1e-6);
  EXPECT_NEAR(jc["inputs"]["dt_min"].get<double>(), 10.0, 1e-12);
  for (const auto& bad : {"--dt 10m/s", "--dt ten", "--latitude 48.1m"}) {
    const auto r = run(std::string("budget ") + bad);
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.out;
    EXPECT_NE(r.out.find(std::string(bad).substr(0, std::string(bad).find(' '))), std::string::npos) << r.out;
  }
  // A target is echoed as it was given.
  const auto t = run("budget --dt 10 --orientation case1 --method gyrocompass --target azimuth=1deg");
  EXPECT_NE(t.out.find("time to azimuth <= 1deg (3600.00 arcsec"), std::string::npos) << t.out;
}

TEST(BudgetAssumptions, InlineYawPitchRollIsTheFilesYawPitchRoll) {
  const std::string file = temp("ypr-" + std::to_string(::getpid()) + ".json");
  std::ofstream(file) << R"({"name": "rolled", "yaw_pitch_roll_deg": [30, 10, 90]})";
  const auto inline_ = nlohmann::json::parse(run("budget --orientation ypr=30,10,90deg --out -").out);
  const auto from_file = nlohmann::json::parse(run("budget --orientation " + file + " --out -").out);
  EXPECT_EQ(inline_["inputs"]["orientations"][0]["T"], from_file["inputs"]["orientations"][0]["T"]);
  EXPECT_EQ(inline_["results"][0]["one_sigma"], from_file["results"][0]["one_sigma"]);
  const auto radians = nlohmann::json::parse(run("budget --orientation ypr=0.5235987755982988rad,10,90 --out -").out);
  EXPECT_NEAR(radians["inputs"]["orientations"][0]["T"][0][0].get<double>(), from_file["inputs"]["orientations"][0]["T"][0][0].get<double>(), 1e-12);
  for (const auto& bad : {"ypr=1,2", "ypr=1,2,x", "ypr=1,2,3m"}) {
    const auto r = run(std::string("budget --orientation ") + bad);
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.out;
    EXPECT_NE(r.out.find("--orientation"), std::string::npos) << r.out;
    EXPECT_TRUE(r.out.find("allowed") != std::string::npos || r.out.find("expected an angle") != std::string::npos) << r.out;
  }
}

TEST(BudgetAssumptions, ALevelAzimuthTargetIsGivenByTheAutocollimatorNotATime) {
  const auto r = run("budget --dt 10 --orientation case1 --method level --target azimuth=20arcsec");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("case1 level: given by the autocollimator"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("met already at the shortest data time"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(run("budget --dt 10 --orientation case1 --method level --target azimuth=20arcsec --out -").out);
  bool found = false;
  for (const auto& t : j["targets"])
    for (const auto& a : t["results"]) found = found || a.value("given_by", "") == "autocollimator";
  EXPECT_TRUE(found) << j["targets"].dump();
}

// The README's example of the default is what the program prints, verbatim.
TEST(Readme, TheDefaultsOutputIsTheProgramsVerbatim) {
  std::ifstream in(std::string(ISU_SOURCE_DIR) + "/README.md");
  const std::string readme((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = readme.find("What the default prints");
  ASSERT_NE(at, std::string::npos);
  const auto open = readme.find("```\n", at);
  const auto close = readme.find("```\n", open + 4);
  ASSERT_NE(close, std::string::npos);
  EXPECT_EQ(readme.substr(open + 4, close - open - 4), run("budget").out);
}

// Roll, pitch and heading errors against the exact angles of a slightly rotated frame: the first-
// order map of dT·Tᵀ's elements is the difference of the yaw-pitch-roll of T and of the rotated T.
TEST(AttitudeErrors, TheFirstOrderMapIsTheDifferenceOfTheExactAngles) {
  for (const auto& [y, p, r] : std::vector<std::tuple<double, double, double>>{{30, 10, 60}, {-120, -45, 170}, {5, 80, -30}, {200, 0, 0}}) {
    const isu::Mat3 T = isu::matrix_from_yaw_pitch_roll(y * isu::unit::kDeg, p * isu::unit::kDeg, r * isu::unit::kDeg);
    const auto map = isu::attitude_error_map(T);
    ASSERT_TRUE(map.has_value());
    const isu::AttitudeAngles a0 = isu::attitude_angles(T);
    EXPECT_NEAR(a0.heading, std::remainder(y * isu::unit::kDeg, 2 * M_PI), 1e-12);
    EXPECT_NEAR(a0.pitch, p * isu::unit::kDeg, 1e-12);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d phi = Eigen::Vector3d::Zero();
      phi[k] = 1e-6;
      phi += Eigen::Vector3d(0.3e-6, -0.2e-6, 0.5e-6);
      const isu::Mat3 Tc = Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix() * T;  // rotated in the earth frame
      const isu::Mat3 dTTt = (Tc - T) * T.transpose();
      const Eigen::Vector3d d = *map * Eigen::Vector3d(dTTt(0, 1), dTTt(0, 2), dTTt(1, 2));
      const isu::AttitudeAngles a1 = isu::attitude_angles(Tc);
      // The second-order terms: |φ|² amplified by 1/cos²(pitch) near B1 vertical.
      const double tol = 1e-12 + 4.0 * phi.squaredNorm() / std::pow(std::cos(p * isu::unit::kDeg), 2);
      EXPECT_NEAR(d[0], std::remainder(a1.roll - a0.roll, 2 * M_PI), tol) << y << " " << p << " " << r;
      EXPECT_NEAR(d[1], a1.pitch - a0.pitch, tol) << y << " " << p << " " << r;
      EXPECT_NEAR(d[2], std::remainder(a1.heading - a0.heading, 2 * M_PI), tol) << y << " " << p << " " << r;
    }
  }
  // B1 vertical: no separate roll and heading.
  EXPECT_FALSE(isu::attitude_error_map(isu::matrix_from_yaw_pitch_roll(0.3, M_PI / 2, 0.1)).has_value());
}

TEST(AttitudeErrors, TheTableAndTheJsonCarryThemAndAGyrocompasssHeadingIsItsAzimuth) {
  const auto r = run("budget --orientation case1 --method gyrocompass");
  EXPECT_NE(r.out.find("roll, pitch and heading errors of the calibration part"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(run("budget --orientation case1 --method gyrocompass --out -").out);
  const auto& res = j["results"][0];
  EXPECT_TRUE(res["attitude"]["defined"].get<bool>());
  // case1 (B3 up): heading is the rotation about the vertical, the azimuth.
  EXPECT_NEAR(res["attitude"]["one_sigma_arcsec"]["heading"].get<double>(), res["one_sigma"]["azimuth_arcsec"].get<double>(), 1e-9);
  const auto v = nlohmann::json::parse(run("budget --orientation ypr=0,90,0 --method gyrocompass --out -").out);
  EXPECT_FALSE(v["results"][0]["attitude"]["defined"].get<bool>());
}

}  // namespace
