// isu allocate as a user runs it: the table, isu.allocation/1, the allowable spec that isu budget
// reads back and meets the targets with, and one clear message naming the option for bad input.
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace {

using namespace isu_test;

TEST(AllocateCommand, TheSpecItWritesMeetsTheTargetsThroughIsuBudget) {
  const std::string out = temp("alloc.json"), spec = temp("alloc-spec.json"), budget = temp("alloc-budget.json");
  const CommandRun r = run("allocate --target all.gyrocompass.azimuth=1mrad --target case2.level.up=30arcsec --out " + out + " --spec-out " + spec);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("KKT residuals"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("most squeezed"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(read(out));
  EXPECT_EQ(j["schema"], "isu.allocation/1");
  EXPECT_EQ(j["targets"].size(), 5u);
  EXPECT_LT(j["kkt"]["stationarity"].get<double>(), 1e-5);
  ASSERT_EQ(run("budget --spec " + spec + " --method level,gyrocompass --quiet --out " + budget).status, 0);
  const nlohmann::json b = nlohmann::json::parse(read(budget));
  for (const auto& res : b["results"]) {
    const double azimuth = res["one_sigma"]["azimuth_rad"].get<double>();
    if (res["method"] == "gyrocompass") {
      EXPECT_LE(std::abs(azimuth), 1e-3 * (1.0 + 1e-3)) << res["orientation"];
    }
  }
}

TEST(AllocateCommand, BadInputNamesTheOption) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "--target"},
      {"--target case1.azimuth=1mrad", "--target"},
      {"--target case5.level.up=1arcsec", "--target"},
      {"--target case1.level.sideways=1arcsec", "--target"},
      {"--target case1.level.up=-1arcsec", "--target"},
      {"--target case1.gyrocompass.azimuth=0.01arcsec --dt 1", "--target"},
      {"--target case1.level.up=1arcsec --weight gyro.bias", "--weight"},
      {"--target case1.level.up=1arcsec --weight gyro.bias=-1", "--weight"},
      {"--target case1.level.up=1arcsec --weight gyro.bias=1 --weight gyro.bias=2", "--weight"},
  };
  for (const auto& [args, option] : cases) {
    const CommandRun r = run("allocate " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(option), std::string::npos) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << ": one line\n" << r.out;
  }
}

}  // namespace
