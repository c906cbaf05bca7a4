// The isu program end to end, as a user drives it.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli_run.h"

namespace {

using isu_test::CommandRun;
using isu_test::read;
using isu_test::run;
using isu_test::temp;
using isu_test::write;

TEST(Cli, DefaultBudgetPrintsAllCasesAndBothMethods) {
  const CommandRun r = run("budget");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* c : {"case1", "case2", "case3", "case4", "level", "gyrocompass", "gyro1.bias"})
    EXPECT_NE(r.out.find(c), std::string::npos) << c;
}

TEST(Cli, JsonBudgetHasTheContractFields) {
  const std::string path = temp("budget.json");
  const CommandRun r = run("budget --dt 10 --out " + path);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(read(path));
  EXPECT_EQ(j["schema"], "isu.budget/1");
  ASSERT_EQ(j["results"].size(), 8u);
  for (const auto& res : j["results"]) {
    for (const char* k : {"orientation", "method", "latitude_deg", "T", "sensitivity", "one_sigma", "worst_case", "quantization"})
      EXPECT_TRUE(res.contains(k)) << k;
    EXPECT_EQ(res["sensitivity"]["dT"].size(), 9u);
    EXPECT_EQ(res["sensitivity"]["dTTt"][0].size(), 6u);
    for (const char* block : {"one_sigma", "worst_case", "quantization"})
      for (const char* k : {"dT", "dTTt", "cone_angles_rad", "total_rotation_rad", "cone_angles_arcsec",
                            "total_rotation_arcsec", "component_sigma", "contributors"})
        EXPECT_TRUE(res[block].contains(k)) << block << "." << k;
  }
  // Section 3.3: east-gyro quantization dominates gyrocompass azimuth. Case 1 over 10 min:
  // (dT T^t)23 = x1 - sqrt(2) x4, so (sqrt(2) 1.3333e-2 + 1.3123e-4) / 10 rad = 391.6 arcsec
  // (the source's "on the order of 3700/dt" counts the east gyro alone).
  const auto& gc1 = j["results"][1];
  ASSERT_EQ(gc1["method"], "gyrocompass");
  EXPECT_NEAR(gc1["quantization"]["dTTt"][1][2].get<double>() / 4.84813681109536e-6, 391.64, 0.01);
  EXPECT_NE(j["inputs"]["bound_defaults"]["coefficients"].size(), 0u);
}

TEST(Cli, VersionIsPrintedAndInEveryJsonOutput) {
  const CommandRun v = run("--version");
  ASSERT_EQ(v.status, 0) << v.out;
  ASSERT_EQ(v.out.rfind("isu ", 0), 0u) << v.out;
  const std::string version = v.out.substr(4, v.out.size() - 5);
  const std::string src = ISU_SOURCE_DIR, b = temp("v_budget.json"), c = temp("v_caltime.json"), s = temp("v_sim.json"),
                    rd = temp("v_readings.json"), cal = temp("v_cal.json"), spec = temp("v_spec.json");
  ASSERT_EQ(run("budget --quiet --orientation case1 --method level --out " + b).status, 0);
  ASSERT_EQ(run("caltime --quiet --dt 10 --out " + c).status, 0);
  ASSERT_EQ(run("simulate --quiet --trials 5 --out " + s).status, 0);
  ASSERT_EQ(run("simulate-calibration --quiet --plan " + src + "/cases/plans/small-bias-scale-misalignment.json --out " + rd).status, 0);
  ASSERT_EQ(run("calibrate --quiet --readings " + rd + " --out " + cal + " --spec-out " + spec).status, 0);
  for (const auto& path : {b, c, s, rd, cal, spec})
    EXPECT_EQ(nlohmann::json::parse(read(path)).value("isu_version", ""), version) << path;
  // The outputs that are inputs again take the key: the calibrated spec, the readings, a shard.
  EXPECT_EQ(run("budget --quiet --spec " + spec).status, 0);
  EXPECT_EQ(run("simulate --merge " + s + " --quiet --out " + temp("v_merged.json")).status, 0);
  EXPECT_EQ(nlohmann::json::parse(read(temp("v_merged.json"))).value("isu_version", ""), version);
}

// The option names every script relies on (a contract: add freely, rename none).
const std::map<std::string, std::vector<std::string>> kContractOptions = {
    {"budget", {"spec", "orientation", "latitude", "method", "dt", "set", "earth-rate", "gravity", "aids", "out", "quiet"}},
    {"caltime", {"spec", "spectra", "sensor", "axis", "bubble", "kernel", "dt", "target", "plan", "latitude", "set", "out", "quiet"}},
    {"simulate-calibration", {"plan", "truth", "seed", "noise", "quantization", "spec", "out", "quiet"}},
    {"calibrate", {"readings", "out", "spec-out", "hold-unobservable", "robust", "reduced", "quiet"}},
    {"simulate", {"config", "preset", "trials", "threads", "seed", "shard", "out", "merge", "quiet", "list-presets"}},
    {"report", {"spec", "orientation", "latitude", "method", "dt", "set", "earth-rate", "gravity", "aids", "dir", "trials",
                "spectra", "gnuplot", "no-simulation", "quiet"}},
    {"verify", {"published", "quiet"}},
};

TEST(Cli, EveryCommandHasHelpListingEveryOptionWithItsDefault) {
  const CommandRun top = run("--help");
  ASSERT_EQ(top.status, 0) << top.out;
  for (const auto& [command, options] : kContractOptions) {
    EXPECT_NE(top.out.find("  " + command + " "), std::string::npos) << command;
    for (const std::string& how : {command + " --help", command + " -h", "help " + command}) {
      const CommandRun r = run(how);
      EXPECT_EQ(r.status, 0) << how << "\n" << r.out;
      for (const auto& o : options) EXPECT_NE(r.out.find("--" + o + " "), std::string::npos) << how << ": --" << o << "\n" << r.out;
      EXPECT_NE(r.out.find("exit status"), std::string::npos) << how;
    }
  }
  // Units and defaults are in the help, not only the names.
  const CommandRun b = run("budget --help");
  for (const char* s : {"--latitude DEG", "degrees", "default: 45", "--dt MINUTES", "--earth-rate VALUE", "default: 15 deg/h"})
    EXPECT_NE(b.out.find(s), std::string::npos) << s;
  EXPECT_EQ(run("help no-such-command").status, 2);
  EXPECT_EQ(run("simulate --merge --help").status, 0);
}

TEST(Cli, MisspeltOptionsSuggestTheNearestAndUnknownOnesListTheAllowed) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"budget --latitud 3", "--latitude"},       {"caltime --sensr gyro", "--sensor"},
      {"calibrate --readngs r.json", "--readings"}, {"simulate --trails 5", "--trials"},
      {"report --no-simulaton", "--no-simulation"}, {"verify --publishd x", "--published"},
      {"simulate-calibration --pla p.json", "--plan"}};
  for (const auto& [args, guess] : cases) {
    const CommandRun r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("unknown option (did you mean " + guess + "?)"), std::string::npos) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("allowed: "), std::string::npos) << args;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << "\n" << r.out;
  }
  EXPECT_EQ(run("budget stray").status, 2);
  EXPECT_NE(run("budget --out").out.find("--out"), std::string::npos);
}

TEST(Cli, NumbersAreStrictDecimals) {
  for (const char* args : {"budget --latitude 0x2d", "budget --latitude 45m", "budget --latitude ' 45'", "budget --latitude inf",
                                  "simulate --trials 0x10", "simulate --seed 1e", "budget --dt 1,5", "caltime --dt 10m/s",
                                  "budget --set gyro.bias=0x10deg/h", "budget --set 'gyro.bias=0X1p3 deg/h'"}) {
    const CommandRun r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << "\n" << r.out;
  }
  EXPECT_NE(run("budget --latitude 0x2d").out.find("not a number"), std::string::npos);
  EXPECT_NE(run("budget --set gyro.bias=0x10deg/h").out.find("hexadecimal"), std::string::npos);
  // A number with its unit (issue 29): 45deg is 45, 10min is 10.
  for (const char* args : {"budget --quiet --latitude -45.5", "budget --quiet --latitude=4.5e1", "budget --quiet --latitude +45",
                           "budget --quiet --latitude 45deg", "caltime --dt 10min,600s",
                                  "budget --quiet --set gyro.bias=.1deg/h", "budget --quiet --set gyro.bias=1e-1deg/h"})
    EXPECT_EQ(run(args).status, 0) << args;
}

TEST(Cli, WhatIfSpecAndSetChangeTheBudget) {
  const std::string spec = temp("whatif.json");
  std::string text = read(std::string(ISU_SOURCE_DIR) + "/cases/instruments/chart6-10.json");
  const auto pos = text.find("\"0.1 deg/h\"");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 11, "\"0.01 deg/h\"");
  write(spec, text);
  const std::string a = temp("a.json"), b = temp("b.json");
  ASSERT_EQ(run("budget --quiet --orientation case1 --method gyrocompass --out " + a).status, 0);
  ASSERT_EQ(run("budget --quiet --orientation case1 --method gyrocompass --spec " + spec + " --out " + b).status, 0);
  const auto ja = nlohmann::json::parse(read(a)), jb = nlohmann::json::parse(read(b));
  const double ta = ja["results"][0]["one_sigma"]["total_rotation_arcsec"], tb = jb["results"][0]["one_sigma"]["total_rotation_arcsec"];
  EXPECT_LT(tb, ta);
  // the same what-if through --set
  ASSERT_EQ(run("budget --quiet --orientation case1 --method gyrocompass --set gyro.bias=0.01deg/h --out " + a).status, 0);
  EXPECT_NEAR(nlohmann::json::parse(read(a))["results"][0]["one_sigma"]["total_rotation_arcsec"].get<double>(), tb, 1e-9 * tb);
}

TEST(Cli, MirrorMethodUsesTheAutocollimatorSigmas) {
  const std::string path = temp("mirror.json");
  const CommandRun r = run("budget --method all --orientation case2 --set autocollimator.azimuth=1arcsec "
                    "--set autocollimator.zenith=1arcsec --out " + path);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(read(path));
  ASSERT_EQ(j["results"].size(), 3u);
  EXPECT_EQ(j["results"][2]["method"], "mirror");
  EXPECT_EQ(j["results"][2]["sensitivity"]["dT"][0].size(), 4u);
  const double total = j["results"][2]["one_sigma"]["total_rotation_arcsec"];
  EXPECT_GT(total, 0.5);
  EXPECT_LT(total, 5.0);
}

TEST(Cli, OutDashWritesOnlyJsonToStdout) {
  const CommandRun r = run("budget --orientation case1 --method level --out -");
  ASSERT_EQ(r.status, 0);
  EXPECT_NO_THROW(nlohmann::json::parse(r.out));
}

struct BadInput {
  std::string args;
  int status;
  std::string message;  // a piece the one clear message must contain
};

// Each bad input gets its exit status and one message, on one line, that contains `message`.
void expect_clear_errors(const std::vector<BadInput>& cases) {
  for (const auto& c : cases) {
    const CommandRun r = run(c.args);
    EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one message, one line: " << c.args << "\n" << r.out;
  }
}

TEST(Cli, BadInputGetsOneClearMessageAndExitStatus) {
  const std::string bad_json = temp("bad.json"), bad_T = temp("badT.json"), unknown = temp("unknown.json");
  write(bad_json, "{\"gyro\": ");
  write(bad_T, "{\"T\": [[1,0,0],[0,1,0.01],[0,0,1]]}");
  write(unknown, "{\"gyro\": {\"pulse_weight\": \"12 arcsec/pulse\", \"quantization\": \"1 pulse\", \"bias\": \"1 deg/h\"},"
                 " \"accelerometer\": {\"pulse_weight\": \"254 pulses/s/g\", \"quantization\": \"2 pulses\"}}");
  const std::vector<BadInput> cases = {
      {"budget --bogus 1", 2, "unknown option"},
      {"budget --latitude 100", 2, "latitude"},
      {"budget --latitude north", 2, "not a number"},
      {"budget --method levle", 2, "allowed: level, gyrocompass, mirror"},
      {"budget --orientation case5", 2, "case5"},
      {"budget --spec " + bad_json, 2, "malformed JSON"},
      {"budget --spec /nonexistent/spec.json", 2, "cannot open"},
      {"budget --spec " + unknown, 2, "unknown key \"bias\""},
      {"budget --orientation " + bad_T, 2, "not orthonormal"},
      {"budget --set gyro.bias=0.1g", 2, "expected an angular rate"},
      {"budget --set accelerometer.scale_factor=-1e-5", 2, "must not be negative"},
      {"budget --dt 0", 2, "--dt"},
      {"budget --dt -5", 2, "--dt"},
      {"budget --method gyrocompass --latitude 90", 3, "parallel to the vertical"},
      {"frobnicate", 2, "unknown command"},
  };
  expect_clear_errors(cases);
}

TEST(Cli, AFailedRunLeavesTheOldOutputIntact) {
  const std::string path = temp("keep.json");
  write(path, "old contents\n");
  EXPECT_EQ(run("budget --set gyro.bias=oops --out " + path).status, 2);
  EXPECT_EQ(read(path), "old contents\n");
  EXPECT_EQ(run("budget --quiet --orientation case1 --method level --out " + path).status, 0);
  EXPECT_NE(read(path), "old contents\n");
}

TEST(Cli, CaltimeDefaultAndJson) {
  const CommandRun table = run("caltime");
  ASSERT_EQ(table.status, 0) << table.out;
  for (const char* w : {"gyro", "accelerometer", "vertical", "horizontal", "exact"}) EXPECT_NE(table.out.find(w), std::string::npos) << w;
  const std::string path = temp("caltime.json");
  const CommandRun r = run("caltime --bubble all --kernel both --target beta4=5e-6g --out " + path);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(read(path));
  EXPECT_EQ(j["schema"], "isu.caltime/1");
  ASSERT_EQ(j["curves"].size(), 2u * 2u * 3u * 2u);  // sensors x axes x bubble models x kernels
  for (const auto& c : j["curves"]) {
    for (const char* k : {"sensor", "axis", "bubble", "kernel", "dt_s", "quantization", "noise", "target"}) EXPECT_TRUE(c.contains(k)) << k;
    EXPECT_EQ(c["dt_s"].size(), 8u);  // 2, 5, 10, 15, 20, 30, 40, 50 minutes
    const bool gyro = c["sensor"] == "gyro";
    EXPECT_TRUE(c["quantization"].contains(gyro ? "beta1" : "beta3"));
    EXPECT_TRUE(c["noise"].contains(gyro ? "beta2" : "beta4"));
    EXPECT_FALSE(c["noise"]["variance_contributions"].empty());
  }
  // The accelerometer curves answer the beta4 target; the gyro curves cannot.
  EXPECT_TRUE(j["curves"].back()["target"]["dt_quantization_s"].is_number());
  EXPECT_TRUE(j["curves"].front()["target"]["dt_s"].is_null());
}

TEST(Cli, CaltimeBadInput) {
  const std::string bad = temp("badspectra.json");
  write(bad, R"({"gyro_noise": {"unit": "g^2/Hz", "segments": [{"from": "0 Hz", "to": "1 Hz", "coefficient": 1}]}})");
  const std::vector<BadInput> cases = {
      {"caltime --sensor gyroscope", 2, "allowed: gyro, accelerometer, both"},
      {"caltime --axis up", 2, "allowed: vertical, horizontal"},
      {"caltime --kernel fast", 2, "allowed: exact, report"},
      {"caltime --dt 0", 2, "--dt"},
      {"caltime --target beta1", 2, "TERM=VALUE"},
      {"caltime --target beta1=0.01g", 2, "expected an angular rate"},
      {"caltime --spectra " + bad, 2, "expected an angular-rate power spectral density"},
      {"caltime --plan " + bad, 2, "unknown key \"gyro_noise\""},
  };
  expect_clear_errors(cases);
}

TEST(Cli, DataToConstantsToBudgetInThreeCommands) {
  const std::string readings = temp("readings.json"), cal = temp("calibration.json"), spec = temp("calibrated-spec.json");
  const std::string plan = std::string(ISU_SOURCE_DIR) + "/cases/plans/standard-24-with-rotations.json";
  ASSERT_EQ(run("simulate-calibration --plan " + plan + " --noise source --seed 7 --quiet --out " + readings).status, 0);
  const auto rj = nlohmann::json::parse(read(readings));
  EXPECT_EQ(rj["schema"], "isu.readings/1");
  EXPECT_EQ(rj["positions"].size(), 24u);
  EXPECT_EQ(rj["truth"]["parameters"].size(), 60u);
  const CommandRun c = run("calibrate --readings " + readings + " --out " + cal + " --spec-out " + spec);
  ASSERT_EQ(c.status, 0) << c.out;
  EXPECT_NE(c.out.find("gyro1.bias"), std::string::npos);
  const auto cj = nlohmann::json::parse(read(cal));
  EXPECT_EQ(cj["parameters"].size(), 60u);
  for (const char* k : {"name", "unit", "estimate", "one_sigma"}) EXPECT_TRUE(cj["parameters"][0].contains(k)) << k;
  EXPECT_EQ(cj["covariance"].size(), 60u);
  EXPECT_EQ(cj["residuals"].size(), 24u * 6u);
  const CommandRun b = run("budget --spec " + spec + " --orientation case1 --method gyrocompass --quiet --out -");
  ASSERT_EQ(b.status, 0) << b.out;
  EXPECT_GT(nlohmann::json::parse(b.out)["results"][0]["one_sigma"]["total_rotation_arcsec"].get<double>(), 0.0);
  // The same truth back through --truth: the readings are identical.
  const std::string truth = temp("truth.json"), readings2 = temp("readings2.json");
  write(truth, rj["truth"].dump());
  ASSERT_EQ(run("simulate-calibration --plan " + plan + " --noise source --seed 7 --quiet --truth " + truth + " --out " + readings2).status, 0);
  EXPECT_EQ(nlohmann::json::parse(read(readings2))["positions"], rj["positions"]);
}

TEST(Cli, CalibrationBadInput) {
  const std::string plan = std::string(ISU_SOURCE_DIR) + "/cases/plans/source-sections-2-1.json";
  const std::string readings = temp("source-readings.json"), bad_plan = temp("badplan.json");
  ASSERT_EQ(run("simulate-calibration --plan " + plan + " --quiet --out " + readings).status, 0);
  write(bad_plan, R"({"positions": [{"T": [[1,0,0],[0,1,0],[0,0,1]], "rotation": {"rate": "12 deg/s", "turns": 2.5}}]})");
  const std::vector<BadInput> cases = {
      {"calibrate --readings " + readings, 3, "does not observe"},
      {"calibrate --readings " + readings, 3, "or set --hold-unobservable to hold them"},
      {"simulate-calibration --plan " + bad_plan + " --out " + temp("x.json"), 2, "whole turns only"},
      {"simulate-calibration --plan " + plan, 2, "--out: missing"},
      {"simulate-calibration --plan " + plan + " --noise loud --out " + temp("x.json"), 2, "allowed: none, source"},
      {"simulate-calibration --plan " + plan + " --noise /nonexistent/spectra.json --out " + temp("x.json"), 2, "cannot open"},
      {"calibrate", 2, "--readings: missing"},
  };
  expect_clear_errors(cases);
  EXPECT_EQ(run("calibrate --quiet --hold-unobservable --readings " + readings).status, 0);
  // Noise from a spectra file: embedded in the readings, and the solve whitens with it.
  const std::string spectra = std::string(ISU_SOURCE_DIR) + "/cases/spectra/modern-mems-and-quiet-lab.json";
  const std::string r2 = temp("spectra-readings.json");
  ASSERT_EQ(run("simulate-calibration --quiet --plan " + std::string(ISU_SOURCE_DIR) + "/cases/plans/standard-24-with-rotations.json --noise " +
                spectra + " --out " + r2).status, 0);
  EXPECT_EQ(nlohmann::json::parse(read(r2))["noise"], "spectra");
  EXPECT_EQ(run("calibrate --quiet --readings " + r2).status, 0);
}

TEST(Cli, VerifyFailsOnAMissedNumberAndOnAKnownDiscrepancyThatNowAgrees) {
  const std::string dir = temp("published");
  std::system(("mkdir -p " + dir).c_str());
  const std::string q = R"({"kind": "T", "orientation": "case1", "row": 1, "col": 3})";  // = 1
  auto write_record = [&](const std::string& status, double printed, const std::string& pinned = "") {
    write(dir + "/r.json", std::string(R"({"records": [{"id": "x", "chart": "3-2", "quantity": )") + q +
                               R"(, "printed": )" + std::to_string(printed) + R"(, "tolerance": 0.001, "status": ")" +
                               status + R"(", "reason": "test")" + pinned + "}]}");
  };
  write_record("reproduces", 1.0);
  EXPECT_EQ(run("verify --published " + dir).status, 0);
  write_record("reproduces", 0.9);
  EXPECT_EQ(run("verify --published " + dir).status, 1);
  write_record("known-discrepancy", 0.9, R"(, "ours": 1.0, "ours_tolerance": 1e-9)");
  EXPECT_EQ(run("verify --published " + dir).status, 0);
  write_record("known-discrepancy", 1.0, R"(, "ours": 1.0, "ours_tolerance": 1e-9)");
  const CommandRun r = run("verify --published " + dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("now agrees"), std::string::npos) << r.out;
}

// A reading (the printed value is isu's reading of illegible text) is counted apart from the
// reproductions, still fails when it leaves its tolerance, and is refused on a known discrepancy.
TEST(Cli, VerifyCountsAReadingApartAndStillChecksIt) {
  const std::string dir = temp("published-reading");
  std::system(("mkdir -p " + dir).c_str());
  const std::string q = R"({"kind": "T", "orientation": "case1", "row": 1, "col": 3})";  // = 1
  auto write_record = [&](const std::string& status, double printed, const std::string& more) {
    write(dir + "/r.json", std::string(R"({"records": [{"id": "x", "chart": "3-2", "quantity": )") + q + R"(, "printed": )" +
                               std::to_string(printed) + R"(, "tolerance": 0.001, "status": ")" + status + "\"" + more + "}]}");
  };
  write_record("reproduces", 1.0, R"(, "reading": "the digit taken from the math")");
  CommandRun r = run("verify --published " + dir);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("0 reproduce, 1 readings"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("reading"), std::string::npos) << r.out;
  r = run("verify --summary --published " + dir);
  EXPECT_NE(r.out.find("| all | 1 | 0 | 1 | 0 |"), std::string::npos) << r.out;
  write_record("reproduces", 0.9, R"(, "reading": "the digit taken from the math")");
  EXPECT_EQ(run("verify --published " + dir).status, 1);
  write_record("known-discrepancy", 0.9, R"(, "reason": "test", "ours": 1.0, "ours_tolerance": 1e-9, "reading": "x")");
  r = run("verify --published " + dir);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("records[0].reading"), std::string::npos) << r.out;
}

// A known discrepancy pins isu's own value: without "ours" it is refused, and a change of isu's
// number beyond "ours_tolerance" fails although the record still disagrees with the printed value.
TEST(Cli, VerifyFailsWhenIsusOwnValueOnAKnownDiscrepancyMoves) {
  const std::string dir = temp("published-pinned");
  std::system(("mkdir -p " + dir).c_str());
  const std::string q = R"({"kind": "T", "orientation": "case1", "row": 1, "col": 3})";  // = 1
  auto write_record = [&](const std::string& pinned) {
    write(dir + "/r.json", std::string(R"({"records": [{"id": "x", "chart": "3-2", "quantity": )") + q +
                               R"(, "printed": 0.5, "tolerance": 0.001, "status": "known-discrepancy", "reason": "test")" +
                               pinned + "}]}");
  };
  write_record("");
  CommandRun r = run("verify --published " + dir);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("records[0].ours: missing required field"), std::string::npos) << r.out;
  write_record(R"(, "ours": 1.0, "ours_tolerance": 1e-9)");
  EXPECT_EQ(run("verify --published " + dir).status, 0);
  write_record(R"(, "ours": 1.2, "ours_tolerance": 1e-3)");  // as if isu's number had moved by 0.2
  r = run("verify --published " + dir);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("isu's value moved from the recorded 1.2"), std::string::npos) << r.out;
  write_record(R"(, "ours": 1.0, "ours_tolerance": -1)");
  EXPECT_EQ(run("verify --published " + dir).status, 2);
}

// The source's Chart 6-4 coefficient of gyro 3 is G3.B1, minus isu's misalignment_O (its output axis is
// -B1): the record compares the source's coefficient, which differs from the printed -0.407 only in
// the last digit.
TEST(Cli, VerifyComparesGyroThreesOutputMisalignmentWithTheSourcesSign) {
  const std::string path = temp("verify-all.json");
  ASSERT_EQ(std::system((std::string(ISU_BINARY) + " verify --json --published " + std::string(ISU_SOURCE_DIR) +
                         "/cases/published > " + path).c_str()), 0);
  const auto j = nlohmann::json::parse(read(path));
  bool found = false;
  for (const auto& e : j)
    if (e["id"] == "chart6-4.case2.w3.gyro3.misalignment_O") {
      found = true;
      EXPECT_NEAR(e["ours"].get<double>(), -1.0 / std::sqrt(6.0), 1e-12);
      EXPECT_NEAR(e["difference"].get<double>(), -1.0 / std::sqrt(6.0) + 0.407, 1e-12);
    }
  EXPECT_TRUE(found);
  EXPECT_EQ(j.size(), 973u);
  for (const auto& e : j) EXPECT_TRUE(e["ok"].get<bool>()) << e.dump();
}

TEST(Cli, VerifyReproducesThePublishedNumbers) {
  const CommandRun r = run("verify --published " + std::string(ISU_SOURCE_DIR) + "/cases/published");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(" 0 failed"), std::string::npos) << r.out.size() << " bytes, ending " << r.out.substr(r.out.size() > 300 ? r.out.size() - 300 : 0);
  // --quiet prints nothing but errors: on success, nothing at all.
  const CommandRun quiet = run("verify --quiet --published " + std::string(ISU_SOURCE_DIR) + "/cases/published");
  EXPECT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.out, "");
}

}  // namespace

namespace {

TEST(CliSimulate, DefaultRunsTableFiveOneAndWritesTheContractFields) {
  const std::string path = temp("sim.json");
  const CommandRun r = run("simulate --trials 20 --out " + path);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("table5-1"), std::string::npos);
  const auto j = nlohmann::json::parse(read(path));
  EXPECT_EQ(j["schema"], "isu.simulate/1");
  EXPECT_EQ(j["inputs"]["trials"], 20);
  ASSERT_EQ(j["results"].size(), 30u);  // 5 estimators x 2 orientations x 3 windows
  for (const auto& res : j["results"]) {
    for (const char* k : {"method", "estimator", "orientation", "K", "dt_s", "quantization", "word_bits", "noise", "trials",
                          "rms_arcsec", "rms_ci95_arcsec", "per_trial_arcsec"})
      EXPECT_TRUE(res.contains(k)) << k;
    EXPECT_EQ(res["per_trial_arcsec"].size(), 20u);
    EXPECT_TRUE(res["method"] == "level" || res["method"] == "gyrocompass");
  }
}

TEST(CliSimulate, SummaryOnlyLeavesOutTheTrialsAndKeepsTheSummaries) {
  const std::string full = temp("sim_full.json"), summary = temp("sim_summary.json");
  ASSERT_EQ(run("simulate --preset table5-3 --trials 30 --quiet --out " + full).status, 0);
  ASSERT_EQ(run("simulate --preset table5-3 --trials 30 --summary-only --quiet --out " + summary).status, 0);
  auto a = nlohmann::json::parse(read(full)), b = nlohmann::json::parse(read(summary));
  EXPECT_EQ(a["inputs"]["per_trial"], true);
  EXPECT_EQ(b["inputs"]["per_trial"], false);
  ASSERT_EQ(a["results"].size(), b["results"].size());
  for (std::size_t i = 0; i < a["results"].size(); ++i) {
    EXPECT_FALSE(b["results"][i].contains("per_trial_arcsec"));
    EXPECT_FALSE(b["results"][i].contains("per_trial_east_gyro_count_error_quanta"));
    a["results"][i].erase("per_trial_arcsec");
    a["results"][i].erase("per_trial_east_gyro_count_error_quanta");
    EXPECT_EQ(a["results"][i], b["results"][i]);  // the summaries, the east-gyro event counts included
  }
  expect_clear_errors({{"simulate --trials 4 --shard 1/2 --summary-only --out " + temp("x.json"), 2, "--summary-only"},
                       {"simulate --merge " + summary + " --out " + temp("x.json"), 2, "per_trial_arcsec"}});
}

TEST(CliSimulate, ShardsMergeIntoTheSingleRun) {
  const std::string whole = temp("whole.json"), a = temp("s1.json"), b = temp("s2.json"), merged = temp("merged.json");
  ASSERT_EQ(run("simulate --preset table5-4 --trials 9 --threads 2 --quiet --out " + whole).status, 0);
  ASSERT_EQ(run("simulate --preset table5-4 --trials 9 --threads 1 --shard 1/2 --quiet --out " + a).status, 0);
  ASSERT_EQ(run("simulate --preset table5-4 --trials 9 --shard 2/2 --quiet --out " + b).status, 0);
  const CommandRun m = run("simulate --merge " + b + " " + a + " --out " + merged);
  ASSERT_EQ(m.status, 0) << m.out;
  EXPECT_EQ(nlohmann::json::parse(read(merged)), nlohmann::json::parse(read(whole)));
}

TEST(CliSimulate, BadInputGetsOneClearMessage) {
  const std::string unknown_key = temp("sim_unknown.json"), bad_unit = temp("sim_unit.json"), bad_est = temp("sim_est.json"),
                    neg = temp("sim_neg.json");
  write(unknown_key, R"({"runs": [{"estimators": ["A"], "windows": [{"K": 5, "dt": "30 s"}]}], "laboratry": {}})");
  write(bad_unit, R"({"runs": [{"estimators": ["A"], "windows": [{"K": 5, "dt": "30 ft"}]}]})");
  write(bad_est, R"({"runs": [{"estimators": ["Q"], "windows": [{"K": 5, "dt": "30 s"}]}]})");
  write(neg, R"({"runs": [{"estimators": ["A"], "windows": [{"K": 5, "dt": "30 s"}]}], "laboratory": {"hf_noise": {"rms": "-1 arcsec"}}})");
  const std::string a = temp("m1.json"), b = temp("m2.json");
  ASSERT_EQ(run("simulate --preset table5-4 --trials 4 --shard 1/2 --quiet --out " + a).status, 0);
  ASSERT_EQ(run("simulate --preset table5-3 --trials 4 --shard 2/2 --quiet --out " + b).status, 0);
  expect_clear_errors({
      {"simulate --preset table5-9", 2, "unknown preset \"table5-9\""},
      {"simulate --config " + unknown_key, 2, "did you mean \"laboratory\""},
      {"simulate --config " + bad_unit, 2, "windows[0].dt"},
      {"simulate --config " + bad_est, 2, "unknown estimator \"Q\""},
      {"simulate --config " + neg, 2, "hf_noise.rms"},
      {"simulate --trials 0", 2, "--trials"},
      {"simulate --shard 3/2", 2, "--shard"},
      {"simulate --quantization-mode round", 2, "--quantization-mode: \"round\"; allowed: per_interval"},
      {"simulate --shard x", 2, "--shard"},
      {"simulate --merge " + a, 2, "a shard is missing"},
      {"simulate --merge " + a + " " + b, 2, "differs"},
  });
}

}  // namespace
