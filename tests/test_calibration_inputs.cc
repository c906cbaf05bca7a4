// A calibration's inputs as bad input: readings that do not match their plan, a fit whose chi-square
// is far beyond its expectation (warned), and raw logs given swapped, twice, or in counts read as SI.

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/bad_input_cases.h"
#include "tests/cli_run.h"

namespace {

namespace fs = std::filesystem;
using namespace isu_test;  // run, file, temp, expect_one_clear_message, ... (tests/cli_run.h, bad_input_cases.h)

const std::string kXsensGyro = std::string(ISU_XSENS_DIR) + "/xsens_gyro.txt";
const std::string kXsensAccel = std::string(ISU_XSENS_DIR) + "/xsens_acc.txt";
const std::string kXsensFormat = "time=s,gyro=rate:counts,accelerometer=acceleration:counts";

nlohmann::json readings_seed() { return nlohmann::json::parse(read(std::string(ISU_SOURCE_DIR) + "/fuzz/seeds/readings/small.json")); }

TEST(CalibrationInputs, ReadingsMustMatchTheirPlan) {
  auto renamed = readings_seed(), swapped = readings_seed(), clock = readings_seed(), twice = readings_seed();
  renamed["positions"][1]["name"] = "somewhere else";
  std::swap(swapped["positions"][0], swapped["positions"][1]);
  clock["positions"][2]["clock_counts"] = clock["positions"][2]["clock_counts"].get<double>() * 1.1;
  twice["plan"]["positions"][1]["name"] = twice["plan"]["positions"][0]["name"];
  const std::string first = readings_seed()["plan"]["positions"][0]["name"];
  expect_one_clear_message({
      {"calibrate --readings " + file("m_renamed.json", renamed.dump()), {"m_renamed.json", "positions[1].name", "\"somewhere else\"", "plan position 2", "in the plan's order"}},
      {"calibrate --readings " + file("m_swapped.json", swapped.dump()), {"m_swapped.json", "positions[0].name", "plan position 1", "in the plan's order"}},
      {"calibrate --readings " + file("m_clock.json", clock.dump()), {"m_clock.json", "positions[2].clock_counts", "within 1 % of it"}},
      {"calibrate --readings " + file("m_twice.json", twice.dump()), {"m_twice.json", "plan.positions[1].name", first, "a name of its own"}},
  });
}

TEST(CalibrationInputs, AChiSquareFarBeyondItsExpectationIsWarned) {
  const std::string plan = std::string(ISU_SOURCE_DIR) + "/cases/plans/standard-24-with-rotations.json";
  const std::string good = temp("chi_good.json"), bad = temp("chi_bad.json"), out = temp("chi_out.json");
  ASSERT_EQ(run("simulate-calibration --quiet --noise source --plan " + plan + " --out " + good).status, 0);
  auto j = nlohmann::json::parse(read(good));
  auto wild = j;
  j["positions"][3]["gyro_pulses"][1] = j["positions"][3]["gyro_pulses"][1].get<double>() + 200.0;
  write(bad, j.dump());
  // Far wilder readings drive the fit where its covariance is singular: still bad readings, exit 2.
  wild["positions"][3]["gyro_pulses"][1] = wild["positions"][3]["gyro_pulses"][1].get<double>() + 20000.0;
  expect_one_clear_message({{"calibrate --readings " + file("chi_wild.json", wild.dump()),
                             {"readings", "covariance at the fit could not be computed", "chi-square", "allowed"}}});
  const auto fits = run("calibrate --readings " + good + " --out " + out);
  EXPECT_EQ(fits.status, 0) << fits.out;
  EXPECT_EQ(fits.out.find("warning"), std::string::npos) << fits.out;
  EXPECT_TRUE(nlohmann::json::parse(read(out))["warnings"].empty());
  const auto misfit = run("calibrate --readings " + bad + " --out " + out);
  EXPECT_EQ(misfit.status, 0) << misfit.out;  // a warning, not a refusal: the solve is still the best fit
  EXPECT_NE(misfit.out.find("warning: the chi-square"), std::string::npos) << misfit.out;
  EXPECT_NE(misfit.out.find("far beyond its expectation"), std::string::npos) << misfit.out;
  // --quiet prints nothing but errors: the warning is in the output's "warnings" alone.
  const auto quiet = run("calibrate --quiet --readings " + bad + " --out " + out);
  EXPECT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.out, "");
  const auto warnings = nlohmann::json::parse(read(out))["warnings"];
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].get<std::string>().find("degrees of freedom"), std::string::npos);
}

// Swapped --log-gyro/--log-accel, one file for both, and counts read as SI: refused before the solve
// (exit 2 at once, not after a 12 s calibration), each naming the option and the fix.
TEST(CalibrationInputs, SwappedOrRepeatedLogFilesAndCountsAsSIAreRefused) {
  const std::string f = " --log-format " + kXsensFormat;
  const struct {
    std::string args, words;
  } cases[] = {
      {"calibrate --log-gyro " + kXsensGyro + " --log-accel " + kXsensGyro + f, "--log-accel: \"" + kXsensGyro + "\" is the same file as --log-gyro"},
      {"calibrate --log-gyro " + kXsensAccel + " --log-accel " + kXsensGyro + f, "they look swapped"},
      {"calibrate --log-gyro " + kXsensGyro + " --log-accel " + kXsensAccel, "these look like raw counts: pass --log-format gyro=rate:counts"},
      {"calibrate --log-gyro " + kXsensGyro + " --log-accel " + kXsensAccel + f + " --sigma-from both", "--sigma-from: \"both\"; allowed: prior, fit, larger"},
  };
  for (const auto& c : cases) {
    const auto r = isu_test::run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.words), std::string::npos) << r.out;
  }
  // A second name of the same file (a link) is the same file.
  const std::string link = temp("xsens_gyro_link.txt");
  ::unlink(link.c_str());
  ASSERT_EQ(::symlink(kXsensGyro.c_str(), link.c_str()), 0);
  const auto r = isu_test::run("calibrate --log-gyro " + kXsensGyro + " --log-accel " + link + f);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("is the same file as --log-gyro"), std::string::npos) << r.out;
}

}  // namespace
