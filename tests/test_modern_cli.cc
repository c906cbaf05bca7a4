// Issue 14 through the command line as a user drives it: the datasheet specs of cases/instruments,
// the Kalibr and allan_variance_ros YAMLs of cases/noise, --dt's parts, --target, --units, and tables
// that print no nan and keep their columns.
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace {

using isu_test::read;
using isu_test::run;
using isu_test::temp;
using isu_test::write;

const std::string kCases = std::string(ISU_SOURCE_DIR) + "/cases/";

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The rows of the first table (after its two header lines) all end in the same column as its header.
void expect_aligned_first_table(const std::string& out) {
  const auto ls = lines(out);
  std::size_t header = 0;
  while (header < ls.size() && ls[header].rfind("orientation", 0) != 0) ++header;
  ASSERT_LT(header, ls.size()) << out;
  int rows = 0;
  for (std::size_t i = header + 1; i < ls.size() && ls[i].rfind("case", 0) == 0; ++i, ++rows)
    EXPECT_EQ(ls[i].size(), ls[header].size()) << "row " << i << " is out of line:\n" << ls[header] << "\n" << ls[i];
  EXPECT_GT(rows, 0) << out;
}

TEST(ModernCli, TheTacticalMemsBudgetShowsItsPartsAndSaysTheGyrocompassCanNeverReachOneMilliradian) {
  const std::string json = temp("mems_budget.json");
  const auto r = run("budget --spec " + kCases + "instruments/tactical-mems.json --dt 10 --target azimuth=1mrad --target level=1mrad "
                     "--out " + json);
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* s : {"calibration", "quantization", "noise", "combined", "never", "calibration-error part alone",
                        "first-order analysis breaks down", "no quantization part"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << " missing in\n" << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  expect_aligned_first_table(r.out);
  const auto j = nlohmann::json::parse(read(json));
  ASSERT_EQ(j["targets"].size(), 2u);
  for (const auto& e : j["targets"][0]["results"])
    if (e["method"] == "gyrocompass") {
      EXPECT_FALSE(e["met"].get<bool>());
      EXPECT_GT(e["calibration_rad"].get<double>(), 0.25);  // 3 deg/h/g / (15 deg/h cos 45 deg) = 0.28 rad
    }
  for (const auto& e : j["targets"][1]["results"]) EXPECT_TRUE(e["met"].get<bool>()) << e.dump();
  const auto& first = j["results"][0];
  for (const char* block : {"noise", "quantization_one_sigma", "combined", "parts"}) EXPECT_TRUE(first.contains(block)) << block;
  for (const auto& res : j["results"]) {
    if (res["method"] == "gyrocompass") {
      EXPECT_TRUE(res["linearization_check"]["breaks_down"].get<bool>());
    }
  }
  EXPECT_EQ(j["inputs"]["noise"]["instruments"]["gyro1"], "the spec's datasheet terms");
}

TEST(ModernCli, UnitsChangeEveryAngleOfTheTableAndTheJsonKeepsRadians) {
  const std::string base = "budget --orientation case1 --method gyrocompass --dt 20";
  const auto as = run(base), mrad = run(base + " --units mrad"), deg = run(base + " --units deg");
  ASSERT_EQ(as.status, 0);
  ASSERT_EQ(mrad.status, 0) << mrad.out;
  ASSERT_EQ(deg.status, 0) << deg.out;
  EXPECT_NE(mrad.out.find("angles in mrad"), std::string::npos);
  // The gyrocompass one-sigma east cone angle, 3505.84 arcsec, is 16.9968 mrad and 0.97384 deg.
  EXPECT_NE(as.out.find("3505.84"), std::string::npos) << as.out;
  EXPECT_NE(mrad.out.find("16.9968"), std::string::npos) << mrad.out;
  EXPECT_NE(deg.out.find("0.97384"), std::string::npos) << deg.out;
  const auto bad = run(base + " --units furlong");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("--units"), std::string::npos);
  EXPECT_NE(bad.out.find("arcsec, mrad, deg"), std::string::npos);
  const auto target = run(base + " --target heading=1mrad");
  EXPECT_EQ(target.status, 2);
  EXPECT_NE(target.out.find("azimuth"), std::string::npos) << target.out;
}

TEST(ModernCli, EveryDatasheetSpecAndNoiseYamlOfTheCasesGivesABudgetWithoutNan) {
  for (const char* f : {"instruments/tactical-mems.json", "instruments/navigation-grade-rlg.json", "instruments/consumer-mems.json",
                        "noise/kalibr-imu.yaml", "noise/allan-variance-ros-imu.yaml", "noise/kalibr-imu-chain.yaml"}) {
    const auto r = run("budget --spec " + kCases + f + " --dt 5 --target total=1deg");
    EXPECT_EQ(r.status, 0) << f << "\n" << r.out;
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << f << "\n" << r.out;
    expect_aligned_first_table(r.out);
  }
}

TEST(ModernCli, ImportNoiseTurnsEachToolsYamlIntoTheSameTermsInASpec) {
  const std::string out = temp("imported.json");
  const auto r = run("import-noise " + kCases + "noise/kalibr-imu.yaml --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(read(out));
  // 1.7e-4 rad/s/sqrt(Hz) = 1.7e-4 rad/sqrt(s) = 1.7e-4 x 57.29578 x 60 deg/sqrt(h); 2e-6 x 206264.8 x 60 deg/h/sqrt(h).
  // In the compact form (one datasheet per kind), as a spec is written by hand (issue 29).
  EXPECT_FALSE(j["gyro"].contains("instruments")) << j.dump();
  const auto& g = j["gyro"]["datasheet"];
  EXPECT_EQ(g["angle_random_walk"], "0.584416951 deg/sqrt(h)") << g.dump();
  EXPECT_EQ(g["rate_random_walk"], "24.75177675 deg/h/sqrt(h)") << g.dump();
  const auto& a = j["accelerometer"]["datasheet"];
  EXPECT_EQ(a["velocity_random_walk"], "0.09 m/s/sqrt(h)") << a.dump();  // 1.5e-3 m/s/sqrt(s) x 60
  // The written spec reads back and budgets like the YAML itself.
  const auto from_json = run("budget --spec " + out + " --dt 5 --orientation case1 --out -");
  const auto from_yaml = run("budget --spec " + kCases + "noise/kalibr-imu.yaml --dt 5 --orientation case1 --out -");
  ASSERT_EQ(from_json.status, 0) << from_json.out;
  ASSERT_EQ(from_yaml.status, 0) << from_yaml.out;
  const auto bj = nlohmann::json::parse(from_json.out), by = nlohmann::json::parse(from_yaml.out);
  EXPECT_NEAR(bj["results"][1]["noise"]["azimuth_rad"].get<double>(), by["results"][1]["noise"]["azimuth_rad"].get<double>(),
              1e-9 * by["results"][1]["noise"]["azimuth_rad"].get<double>());
  // --base keeps the base's calibration terms and takes the YAML's noise.
  const std::string based = temp("imported_based.json");
  ASSERT_EQ(run("import-noise --yaml " + kCases + "noise/allan-variance-ros-imu.yaml --base " + kCases +
                "instruments/chart6-10.json --out " + based + " --quiet").status, 0);
  const auto jb = nlohmann::json::parse(read(based));
  EXPECT_EQ(jb["gyro"]["one_sigma"]["bias"], "0.1 deg/h");  // as the base wrote it
  EXPECT_TRUE(jb["gyro"]["datasheet"].contains("angle_random_walk"));  // for all three, in the kind's datasheet
  // The nested imu0 form with the OpenCV header.
  EXPECT_EQ(run("import-noise " + kCases + "noise/kalibr-imu-chain.yaml --out - --quiet").status, 0);
}

TEST(ModernCli, ABadYamlGetsOneMessageNamingTheKeyAndTheValue) {
  struct Bad {
    const char* name;
    const char* text;
    std::vector<const char*> words;
  };
  const std::vector<Bad> cases = {
      {"typo.yaml", "gyroscope_noise_densty: 1e-4\naccelerometer_noise_density: 1e-3\n",
       {"typo.yaml", "gyroscope_noise_densty", "unknown key", "did you mean \"gyroscope_noise_density\""}},
      {"negative.yaml", "gyroscope_noise_density: -1e-4\n", {"negative.yaml", "gyroscope_noise_density", "-1e-4", "negative"}},
      {"word.yaml", "gyroscope_noise_density: fast\n", {"word.yaml", "gyroscope_noise_density", "fast", "not a number"}},
      {"rate.yaml", "gyroscope_noise_density: 1e-4\nupdate_rate: 0\n", {"rate.yaml", "update_rate", "above 0 Hz"}},
      {"broken.yaml", "gyroscope_noise_density: [1e-4\n", {"broken.yaml", "malformed YAML", "line"}},
      {"empty.yaml", "rostopic: /imu0\n", {"empty.yaml", "no noise terms found"}},
  };
  for (const auto& c : cases) {
    const std::string path = temp(c.name);
    write(path, c.text);
    for (const std::string& cmd : std::vector<std::string>{"import-noise " + path + " --out " + temp("never.json"), "budget --spec " + path}) {
      const auto r = run(cmd);
      EXPECT_EQ(r.status, 2) << cmd << "\n" << r.out;
      EXPECT_EQ(lines(r.out).size(), 1u) << r.out;
      for (const char* w : c.words) EXPECT_NE(r.out.find(w), std::string::npos) << cmd << ": no \"" << w << "\" in\n" << r.out;
    }
  }
  EXPECT_FALSE(std::ifstream(temp("never.json")).good()) << "a refused import wrote its output";
}

TEST(ModernCli, ARateRandomWalkInASpectraFileAndAccelerometerNoiseAreAccepted) {
  const std::string spectra = temp("rrw_spectra.json");
  write(spectra, R"J({"schema": "isu.spectra/1",
    "gyro_noise": {"datasheet": {"random_walk": "0.01 deg/sqrt(h)", "rate_random_walk": "0.01 deg/h/sqrt(h)"}},
    "accelerometer_noise": {"datasheet": {"random_walk": "0.01 m/s/sqrt(h)", "rate_random_walk": "1 ug/sqrt(h)"}}})J");
  const auto c = run("caltime --spectra " + spectra + " --dt 1,10,100");
  EXPECT_EQ(c.status, 0) << c.out;
  EXPECT_EQ(c.out.find("nan"), std::string::npos) << c.out;
  const auto b = run("budget --spectra " + spectra + " --dt 10 --orientation case1");
  EXPECT_EQ(b.status, 0) << b.out;
  // The spec's own noise and the spectra file's may not both describe the gyros.
  const auto both = run("budget --spec " + kCases + "instruments/tactical-mems.json --spectra " + spectra + " --dt 10");
  EXPECT_EQ(both.status, 2) << both.out;
  EXPECT_NE(both.out.find("given twice"), std::string::npos) << both.out;
}

TEST(ModernCli, AHeldCoefficientKeepsItsPriorOneSigmaThroughTheCalibratedSpec) {
  const std::string readings = temp("mems_readings.json"), spec_out = temp("mems_calibrated.json");
  ASSERT_EQ(run("simulate-calibration --plan " + kCases + "plans/small-bias-scale-misalignment.json --spec " + kCases +
                "instruments/tactical-mems.json --noise source --out " + readings + " --quiet").status, 0);
  const auto cal = run("calibrate --readings " + readings + " --hold-unobservable --spec-out " + spec_out);
  ASSERT_EQ(cal.status, 0) << cal.out;
  EXPECT_NE(cal.out.find("keeps its prior one-sigma 3"), std::string::npos) << cal.out;
  const auto spec = nlohmann::json::parse(read(spec_out));
  EXPECT_EQ(spec["gyro"]["instruments"][0]["one_sigma"]["unbalance_O"], "3 deg/h/g");
  const auto held = spec["held"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(held.begin(), held.end(), "gyro1.unbalance_O"), held.end());
  const auto b = run("budget --spec " + spec_out + " --orientation case1 --method gyrocompass --out -");
  ASSERT_EQ(b.status, 0) << b.out;
  // About 58,000 arcsec as the datasheet spec gives, not the few thousand of a held term at zero.
  const double east = nlohmann::json::parse(b.out)["results"][0]["one_sigma"]["cone_angles_arcsec"]["east"].get<double>();
  EXPECT_GT(east, 55000.0);
  const auto table = run("budget --spec " + spec_out + " --orientation case1 --method gyrocompass");
  EXPECT_NE(table.out.find("held:"), std::string::npos) << table.out;
}

}  // namespace
