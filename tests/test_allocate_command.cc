// isu allocate as a user runs it: the table, isu.allocation/1, the allowable spec that isu budget
// reads back and meets the targets with, and one clear message naming the option for bad input.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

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
      {"--target case1.level.up=1arcsec --plan-out x.json", "--plan-out"},
      {"--target case1.level.up=1arcsec --weight gyro.sideways=2", "--weight"},
      {"--target case1.level.up=1arcsec --at-least gyro.bias=1arcsec", "--at-least"},
      {"--target case1.level.up=1arcsec --weights " + temp("no-such-weights.json"), "--weights"},
      {"--target case1.level.up=1arcsec --plot x.svg", "--plot"},
      {"--target case1.level.up=1arcsec --catalogue " + temp("no-such-catalogue.json"), "--catalogue"},
      {"--target case1.level.up=1arcsec --at-most-baseline --catalogue " + std::string(ISU_SOURCE_DIR) + "/cases/trade/three-by-three-by-two.json",
       "--at-most-baseline"},
  };
  for (const auto& [args, option] : cases) {
    const CommandRun r = run("allocate " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(option), std::string::npos) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << ": one line\n" << r.out;
  }
}

TEST(AllocateCommand, TheAllowableLaboratoryAndSpecMeetTheTargetsThroughIsuBudget) {
  const std::string spec = temp("alloc-lab-spec.json"), lab = temp("alloc-lab.json"), budget = temp("alloc-lab-budget.json");
  const CommandRun r = run("allocate --target case1.level.up=20arcsec --target case1.gyrocompass.azimuth=2mrad --dt 10 --spec-out " + spec +
                           " --laboratory-out " + lab);
  ASSERT_EQ(r.status, 0) << r.out;
  ASSERT_EQ(run("budget --spec " + spec + " --spectra " + lab + " --dt 10 --orientation case1 --quiet --out " + budget).status, 0);
  const nlohmann::json b = nlohmann::json::parse(read(budget));
  for (const auto& res : b["results"]) {
    if (res["method"] == "level") {
      EXPECT_NEAR(res["combined"]["cone_angles_rad"]["up"].get<double>(), 20.0 * 4.84813681109536e-6, 1e-3 * 20.0 * 4.84813681109536e-6);
    } else {
      EXPECT_LE(res["combined"]["azimuth_rad"].get<double>(), 2e-3 * (1.0 + 1e-3));
    }
  }
  EXPECT_EQ(run("allocate --target case1.level.up=20arcsec --laboratory-out " + lab).status, 2);
}

TEST(AllocateCommand, AWeightsFileGivesWhatTheFlagsGive) {
  const std::string file = temp("weights.json"), a = temp("alloc-flags.json"), b = temp("alloc-file.json");
  std::ofstream(file) << R"({"schema": "isu.weights/1", "weights": {"gyro.bias": 3, "autocollimator": 0.5},
                            "at_least": {"accelerometer.bias": "40 ug"}})";
  const std::string target = "allocate --target all.gyrocompass.azimuth=1mrad --target all.level.up=20arcsec --quiet --out ";
  ASSERT_EQ(run(target + a + " --weight gyro.bias=3 --weight autocollimator=0.5 --at-least accelerometer.bias=40ug").status, 0);
  ASSERT_EQ(run(target + b + " --weights " + file).status, 0);
  nlohmann::json x = nlohmann::json::parse(read(a)), y = nlohmann::json::parse(read(b));
  EXPECT_EQ(x["terms"], y["terms"]);
  bool at_least = false;
  for (const auto& t : y["terms"]) at_least = at_least || t["at_least"].get<bool>();
  EXPECT_TRUE(at_least);
  // A name the allocation does not know, in the file: refused naming the file's field.
  std::ofstream(file) << R"({"schema": "isu.weights/1", "weights": {"gyro.biass": 3}})";
  const CommandRun bad = run(target + b + " --weights " + file);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("weights.gyro.biass"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("did you mean gyro.bias"), std::string::npos) << bad.out;
}

// A catalogue of the source's instruments and the navigation-grade RLG's, in the source's laboratory and
// an ideal one: fast enough for a test, and with a row refused on its laboratory.
std::string small_catalogue() {
  const std::string dir = std::string(ISU_SOURCE_DIR) + "/cases/instruments/";
  const std::string path = temp("small-catalogue.json");
  std::ofstream(path) << R"({"schema": "isu.catalogue/1", "name": "small", "currency": "EUR",
    "gyros": [{"name": "ERC", "spec": ")" << dir << R"(chart6-10.json", "cost": 100},
              {"name": "RLG", "spec": ")" << dir << R"(navigation-grade-rlg.json", "cost": 300}],
    "accelerometers": [{"name": "ERC", "spec": ")" << dir << R"(chart6-10.json", "cost": 50}],
    "laboratories": [{"name": "source pier", "laboratory": "source", "cost": 0,
                      "autocollimator": {"one_sigma": {"azimuth": "1 arcsec", "zenith": "1 arcsec"}}},
                     {"name": "ideal pier", "laboratory": "none", "cost": 1000,
                      "autocollimator": {"one_sigma": {"azimuth": "1 arcsec", "zenith": "1 arcsec"}}}],
    "cost_per_hour": {"calibration": 1000, "alignment": 600}})";
  return path;
}

TEST(AllocateCommand, TheTradeFindsTheCheapestAndItsSpecMeetsTheTargetsThroughIsuBudget) {
  const std::string out = temp("trade.json"), spec = temp("trade-spec.json"), budget = temp("trade-budget.json"), svg = temp("trade.svg");
  const CommandRun r = run("allocate --catalogue " + small_catalogue() +
                           " --target case1.gyrocompass.azimuth=3mrad --target case1.level.up=25arcsec --out " + out + " --spec-out " + spec +
                           " --plot " + svg);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("cheapest: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 rows miss a target on their hardware alone"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(read(out));
  EXPECT_EQ(j["schema"], "isu.trade/1");
  ASSERT_EQ(j["rows"].size(), 4u);
  const std::size_t best = j["best"]["row"].get<std::size_t>();
  double least = INFINITY;
  for (const auto& row : j["rows"])
    if (row["feasible"].get<bool>()) least = std::min(least, row["total_cost"].get<double>());
  EXPECT_EQ(j["rows"][best]["total_cost"].get<double>(), least);
  EXPECT_TRUE(j["rows"][best]["cheapest"].get<bool>());
  EXPECT_EQ(j["rows"][0]["failed_target"], "case1.level.up=25arcsec");
  // The cheapest spec in its laboratory over its alignment time: every target met.
  const double minutes = j["rows"][best]["alignment_time_s"].get<double>() / 60.0;
  const std::string lab = j["rows"][best]["laboratory"] == "ideal pier" ? "none" : "source";
  ASSERT_EQ(run("budget --spec " + spec + " --orientation case1 --method level,gyrocompass --laboratory " + lab + " --dt " +
                std::to_string(minutes * 1.0001) + " --quiet --out " + budget).status, 0);
  const nlohmann::json b = nlohmann::json::parse(read(budget));
  for (const auto& res : b["results"]) {
    if (res["method"] == "gyrocompass") {
      EXPECT_LE(std::abs(res["combined"]["azimuth_rad"].get<double>()), 3e-3 * (1.0 + 1e-3));
    } else {
      EXPECT_LE(std::abs(res["combined"]["cone_angles_rad"]["up"].get<double>()), 25.0 * 4.84813681109536e-6 * (1.0 + 1e-3));
    }
  }
  EXPECT_NE(read(svg).find("<svg"), std::string::npos);
}

}  // namespace
