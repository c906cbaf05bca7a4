// isu navigate as a user runs it: the default table, the isu.navigate/1 file, the units, and one
// clear message naming the option for each bad input (exit 2, nothing written).
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace {

using namespace isu_test;

TEST(NavigateCommand, TheDefaultPrintsATableTheContributorsAndTheNotes) {
  const CommandRun r = run("navigate");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("case1, gyrocompass alignment at latitude 45 deg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("horizontal m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("largest contributors to the final horizontal variance"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gyro2.unbalance_S"), std::string::npos) << r.out;  // the north gyro dominates after gyrocompassing
  EXPECT_NE(r.out.find("note: no alignment data time"), std::string::npos) << r.out;
}

TEST(NavigateCommand, TheFileHoldsTheColumnsOverTimeAndTheStandardOutputOnlyTheJson) {
  const std::string out = temp("nav.json");
  const CommandRun r = run("navigate --duration 30 --output-interval 2min --dt 10 --vertical damped --quiet --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out, "");
  const nlohmann::json j = nlohmann::json::parse(read(out));
  EXPECT_EQ(j["schema"], "isu.navigate/1");
  EXPECT_EQ(j["times_s"].size(), 16u);
  EXPECT_EQ(j["times_s"].back(), 1800.0);
  for (const char* k : {"north", "east", "down", "horizontal"}) EXPECT_EQ(j["position_one_sigma_m"][k].size(), 16u) << k;
  EXPECT_EQ(j["inputs"]["vertical"], "damped");
  EXPECT_EQ(j["inputs"]["alignment_dt_s"], 600.0);
  EXPECT_GT(j["drift_rate"]["nmi_per_h"].get<double>(), 0.0);
  EXPECT_NEAR(j["final"]["horizontal_nmi"].get<double>() * 1852.0, j["final"]["horizontal_m"].get<double>(), 1e-6);
  const CommandRun piped = run("navigate --duration 10 --out -");
  ASSERT_EQ(piped.status, 0) << piped.out;
  EXPECT_EQ(nlohmann::json::parse(piped.out)["times_s"].size(), 11u);
}

TEST(NavigateCommand, AlongATrajectoryFile) {
  const std::string out = temp("nav_trajectory.json");
  const CommandRun r = run("navigate --trajectory " + std::string(ISU_SOURCE_DIR) + "/cases/trajectories/drive-east-and-turn.json --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("along " + std::string(ISU_SOURCE_DIR) + "/cases/trajectories/drive-east-and-turn.json for 60 min"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(read(out));
  EXPECT_EQ(j["inputs"]["trajectory"]["samples"], 3601);
  EXPECT_EQ(j["inputs"]["duration_s"], 3600.0);
  const std::string bad = temp("bad_trajectory.json");
  write(bad, R"({"schema": "isu.trajectory/1", "legs": [{"duration": "1 min", "speed": "-3 m/s"}]})");
  const CommandRun refused = run("navigate --trajectory " + bad);
  EXPECT_EQ(refused.status, 2) << refused.out;
  EXPECT_NE(refused.out.find("legs[0].speed"), std::string::npos) << refused.out;
}

TEST(NavigateCommand, NauticalMilesAndChosenTimes) {
  const CommandRun r = run("navigate --units nmi --times 0,42.2min,60");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("horizontal nmi"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n   42 "), std::string::npos) << r.out;  // the output point nearest 42.2 min
}

TEST(NavigateCommand, BadInputNamesTheOptionAndWritesNothing) {
  const std::string out = temp("nav_bad.json");
  std::filesystem::remove(out);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--method level,gyrocompass", "--method"},
      {"--orientation all", "--orientation"},
      {"--duration -5", "--duration"},
      {"--duration 40days", "--duration"},
      {"--output-interval 2h", "--output-interval"},
      {"--vertical-time-constant 50", "--vertical-time-constant"},
      {"--vertical up", "--vertical"},
      {"--initial aligne", "--initial"},
      {"--units km", "--units"},
      {"--times 90", "--times"},
      {"--set gyro.bias=-1deg/h", "--set"},
      {"--trajectory /nonexistent/legs.json", "--trajectory"},
      {"--trajectory " + std::string(ISU_SOURCE_DIR) + "/cases/trajectories/drive-east-and-turn.json --duration 5", "--duration"},
  };
  for (const auto& [args, option] : cases) {
    const CommandRun r = run("navigate " + args + " --out " + out);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(option), std::string::npos) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << ": one line\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
}

}  // namespace
