// Bad input, round two (issue 13): one TEST per kind the hostile rerun found mishandled, each
// through the command line as a user meets it. Every refusal is one line naming the field, the
// value and what is allowed, with the exit status of docs/hardening.md.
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
using isu_test::Case;
using isu_test::expect_one_clear_message;
using isu_test::file;
using isu_test::read;
using isu_test::run;
using isu_test::temp;
using isu_test::write;

const std::string kSpec = R"({"gyro": {"pulse_weight": "12 arcsec/pulse", "quantization": "1 pulse"},
                               "accelerometer": {"pulse_weight": "254 pulses/s/g", "quantization": "2 pulses"})";
std::string spec_with(const std::string& more) { return kSpec + ", " + more + "}"; }
const std::string kRun = R"("runs": [{"estimators": ["A"], "windows": [{"K": 5, "dt": "30 s"}]}])";

nlohmann::json readings_seed() { return nlohmann::json::parse(read(std::string(ISU_SOURCE_DIR) + "/fuzz/seeds/readings/small.json")); }

TEST(BadInput2, InputsAreReadWithALimitAndStopAtTheFirstInvalidByte) {
  const std::string big = temp("big.json");
  {
    std::ofstream out(big);
    out << "{\"comment\": \"" << std::string(2u << 20, 'x') << "\"}";
  }
  const std::string folder = temp("a_folder");
  fs::create_directories(folder);
  expect_one_clear_message({
      {"budget --spec " + file("nul.json", std::string("{\0}", 3)), {"nul.json", "control byte 0x00 at byte 1", "allowed"}},
      {"budget --spec " + file("star.json", "*{}"), {"star.json", "starts with byte 0x2a", "starting with '{'"}},
      {"budget --spec " + folder, {"--spec", "a_folder", "is a folder", "allowed: a JSON file"}},
      {"budget --spec " + temp("no_such.json"), {"--spec", "no_such.json", "No such file"}},
      {"budget --spec " + big, {"--spec", "big.json", "at most 1 MiB", "ISU_MAX_INPUT_MB"}, 2, "ISU_MAX_INPUT_MB=1"},
      {"budget --spec " + big, {"ISU_MAX_INPUT_MB", "\"0x10\"", "from 1 to 65536"}, 2, "ISU_MAX_INPUT_MB=0x10"},
  });
  // Within a raised limit the same file is read (and refused only for what it holds).
  const auto r = isu_test::run_with_env("ISU_MAX_INPUT_MB=8", "budget --spec " + big);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("missing required field"), std::string::npos) << r.out;

  // An endless stream of zeros (what /dev/zero gives) is refused at its first byte, not read to the end.
  const std::string fifo = temp("zeros.fifo");
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::atomic<bool> stop{false};
  // The writer sees EPIPE when isu stops reading, instead of this test dying of SIGPIPE.
  const auto previous = std::signal(SIGPIPE, SIG_IGN);
  std::thread writer([&] {
    std::FILE* f = std::fopen(fifo.c_str(), "w");
    if (!f) return;
    const std::string zeros(65536, '\0');
    while (!stop && std::fwrite(zeros.data(), 1, zeros.size(), f) == zeros.size()) {
    }
    std::fclose(f);
  });
  const auto z = run("budget --spec " + fifo);
  stop = true;
  writer.join();
  std::signal(SIGPIPE, previous);
  EXPECT_EQ(z.status, 2) << z.out;
  EXPECT_NE(z.out.find("control byte 0x00 at byte 0"), std::string::npos) << z.out;
}

TEST(BadInput2, QuantitiesOutsideTheirPhysicalRangeAreExitTwoNamingTheField) {
  // Each of these passed validation once and failed as exit 4 at the output writer.
  const std::string plan = file("range_plan.json", R"({"schema": "isu.plan/1", "positions": [{"T": [[1,0,0],[0,1,0],[0,0,1]], "data_time": "1e300 s"}]})");
  expect_one_clear_message({
      {"budget --set gyro.bias=1e300deg/h", {"--set gyro.bias=1e300deg/h", "\"1e300deg/h\"", "rad/s", "out of range", "10000 rad/s"}},
      {"budget --spec " + file("range_nominal.json", R"({"gyro": {"pulse_weight": "12 arcsec/pulse", "quantization": "1 pulse"},
           "accelerometer": {"pulse_weight": "254 pulses/s/g", "quantization": "2 pulses", "nominal": {"bias": "1e300 g"}}})"),
       {"range_nominal.json", "accelerometer.nominal.bias", "\"1e300 g\"", "m/s^2", "allowed"}},
      {"budget --dt 1e-320", {"--dt", "\"1e-320\"", "from 0.001 to 1e6 minutes"}},
      // Misaligned by 1 rad each, two gyro input axes coincided (exit 4 at the writer).
      {"budget --set gyro.misalignment.nominal=1rad", {"--set", "gyro1.misalignment_S.nominal", "1 rad", "up to 0.1 rad"}},
      {"simulate-calibration --out - --plan " + plan, {"range_plan.json", "positions[0].data_time", "\"1e300 s\"", "1e+10 s"}},
      {"budget --orientation " + file("range_or.json", R"({"yaw_pitch_roll_deg": [1e308, 0, 0]})"),
       {"range_or.json", "yaw_pitch_roll_deg[0]", "1e+308 deg", "from -3600 to 3600 deg"}},
      {"caltime --plan " + file("range_count.json", R"({"schema": "isu.caltime-plan/1", "positions": [{"sensor": "gyro", "axis": "vertical", "target": "beta1=0.01 deg/h", "count": 1e15}]})"),
       {"range_count.json", "count", "1e+15", "from 1 to 1e6"}},
  });
  // A finite but extreme spec that is allowed gives a table without nan or inf.
  const auto r = run("budget --set gyro.bias=1e4rad/s");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;
}

TEST(BadInput2, EchoedValuesAreCutTo80Characters) {
  const std::string long_key(100000, 'k'), long_unit = "1 " + std::string(50000, 'u');
  for (const auto& args : {"budget --spec " + file("long_key.json", "{\"" + long_key + "\": 1}"),
                           "budget --set gyro." + std::string(50000, 't') + "=1deg/h", "budget --set \"gyro.bias=" + long_unit + "\"",
                           "budget --orientation " + std::string(50000, 'o')}) {
    const auto r = run(args);
    EXPECT_EQ(r.status, 2) << args.substr(0, 100);
    EXPECT_LT(r.out.size(), 1200u) << r.out.substr(0, 300);
    EXPECT_NE(r.out.find("..."), std::string::npos) << r.out.substr(0, 300);
  }
}

TEST(BadInput2, FieldPathsAreNamedApartFromTheFile) {
  const std::string spec = file("glued.json", R"({"gyro": {"pulse_weight": "12 arcsec/pulse", "quantization": "1 pulse",
      "instruments": [{"mounting": {"input": [1,0,0], "spin": [0,1,0], "output": [0,0,2]}}, {}, {}]},
      "accelerometer": {"pulse_weight": "254 pulses/s/g", "quantization": "2 pulses"}})");
  expect_one_clear_message({{"budget --spec " + spec, {"glued.json: gyro.instruments[0].mounting", "not orthonormal"}}});
  const auto r = run("budget --spec " + spec);
  EXPECT_EQ(r.out.find("json.gyro"), std::string::npos) << r.out;
}

TEST(BadInput2, ReadingsMustMatchTheirPlan) {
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

TEST(BadInput2, AChiSquareFarBeyondItsExpectationIsWarned) {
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
  const auto misfit = run("calibrate --quiet --readings " + bad + " --out " + out);
  EXPECT_EQ(misfit.status, 0) << misfit.out;  // a warning, not a refusal: the solve is still the best fit
  EXPECT_NE(misfit.out.find("warning: the chi-square"), std::string::npos) << misfit.out;
  EXPECT_NE(misfit.out.find("far beyond its expectation"), std::string::npos) << misfit.out;
  const auto warnings = nlohmann::json::parse(read(out))["warnings"];
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].get<std::string>().find("degrees of freedom"), std::string::npos);
}

TEST(BadInput2, SpectraAreCheckedAndADivergentOneIsExitTwo) {
  auto spectra = [](const std::string& name, const std::string& body) {
    return "caltime --spectra " + file(name, R"({"schema": "isu.spectra/1", )" + body + "}");
  };
  const std::string seg = R"("angular_displacement": {"unit": "rad^2/Hz", "segments": [)";
  expect_one_clear_message({
      {spectra("sp_rw.json", R"x("gyro_noise": {"datasheet": {"random_walk": "-0.002 deg/sqrt(h)"}})x"),
       {"sp_rw.json", "gyro_noise.datasheet.random_walk", "-0.002 deg/sqrt(h)", "zero or more"}},
      {spectra("sp_bw.json", R"("sensor_dynamics": {"enabled": true, "gyro_bandwidth": "0 Hz"})"),
       {"sp_bw.json", "sensor_dynamics.gyro_bandwidth", "0 Hz", "above 0 Hz"}},
      {spectra("sp_exp.json", seg + R"({"from": "0 Hz", "to": "1 Hz", "coefficient": 1e-12}]})"),
       {"sp_exp.json", "segments[0].exponent", "missing required field"}},
      {spectra("sp_overlap.json", seg + R"({"from": "0 Hz", "to": "1 Hz", "coefficient": 1e-12, "exponent": 0},
                                           {"from": "0.5 Hz", "to": "2 Hz", "coefficient": 1e-12, "exponent": 0}]})"),
       {"sp_overlap.json", "segments[1].from", "0.5 Hz to 2 Hz", "overlaps segments[0]", "meet end to end"}},
      {spectra("sp_dense.json", seg + R"({"from": "1e-30 Hz", "to": "1 Hz", "coefficient": 1e30, "exponent": -10}]})"),
       {"sp_dense.json", "segments[0].coefficient", "the density at 1e-30 Hz", "beyond a double", "at most 1e+30"}},
      {spectra("sp_diverge.json", seg + R"({"from": "0 Hz", "to": "1 Hz", "coefficient": 1e-12, "exponent": -1}]})"),
       {"sp_diverge.json", "angular_displacement", "f^-1", "infinite", "allowed"}},
  });
}

TEST(BadInput2, CorrelationsMustFormACorrelationMatrix) {
  const std::string three = R"("correlations": [{"a": "gyro1.bias", "b": "gyro2.bias", "rho": 0.9},
      {"a": "gyro2.bias", "b": "gyro3.bias", "rho": 0.9}, {"a": "gyro1.bias", "b": "gyro3.bias", "rho": -0.9}])";
  const std::string pair_twice = R"("correlations": [{"a": "gyro1.bias", "b": "gyro2.bias", "rho": 0.5},
      {"a": "gyro2.bias", "b": "gyro1.bias", "rho": 0.1}])";
  expect_one_clear_message({
      {"budget --spec " + file("c_psd.json", spec_with(three)), {"c_psd.json", "correlations", "negative eigenvalue", "gyro", "positive semi-definite"}},
      {"budget --spec " + file("c_twice.json", spec_with(pair_twice)), {"c_twice.json", "correlations[1]", "also correlated by [0]", "each pair once"}},
  });
  // A set that is a correlation matrix is taken.
  const std::string fine = R"("correlations": [{"a": "gyro1.bias", "b": "gyro2.bias", "rho": 0.6}, {"a": "gyro2.bias", "b": "gyro3.bias", "rho": 0.6}])";
  EXPECT_EQ(run("budget --quiet --spec " + file("c_fine.json", spec_with(fine))).status, 0);
}

TEST(BadInput2, LeftHandedGyroMounting) {
  const std::string left = R"({"gyro": {"pulse_weight": "12 arcsec/pulse", "quantization": "1 pulse",
      "instruments": [{}, {}, {"mounting": {"input": [0,0,1], "spin": [0,1,0], "output": [1,0,0]}}]},
      "accelerometer": {"pulse_weight": "254 pulses/s/g", "quantization": "2 pulses"}})";
  expect_one_clear_message({{"budget --spec " + file("left.json", left), {"left.json", "gyro.instruments[2].mounting", "left-handed", "output = input x spin"}}});
  std::string right = left;
  right.replace(right.find("[1,0,0]"), 7, "[-1,0,0]");
  EXPECT_EQ(run("budget --quiet --spec " + file("right.json", right)).status, 0);
}

TEST(BadInput2, ASimulationBeyondItsMemoryOrWorkLimitIsRefusedBeforeItStarts) {
  const std::string huge = file("sim_huge.json", R"({"trials": 100000000, "runs": [{"estimators": ["A", "B"], "steps": 100000,
      "windows": [{"K": 5, "dt": "30 s"}]}]})");
  const std::string tiny_step = file("sim_step.json", R"({"laboratory": {"nongaussian": {"step": "1e-12 s"}},
      "runs": [{"estimators": ["A"], "noise": ["nongaussian"], "windows": [{"K": 5, "dt": "30 s"}]}]})");
  expect_one_clear_message({
      {"simulate --config " + huge, {"SimConfig.trials", "100000000 trials", "MiB", "allowed: at most", "shards"}},
      {"simulate --config " + tiny_step, {"SimConfig.lab.nongaussian.step_s", "1e-12 s", "substeps", "at most 1e+06"}},
  });
}

TEST(BadInput2, AnOutputMustDifferFromTheOtherOutputsAndTheInputs) {
  const std::string spec = temp("same_spec.json"), readings = std::string(ISU_SOURCE_DIR) + "/fuzz/seeds/readings/small.json";
  ASSERT_EQ(run("budget --quiet --out " + temp("same_budget.json")).status, 0);
  write(spec, read(std::string(ISU_SOURCE_DIR) + "/cases/instruments/chart6-10.json"));
  const std::string link = temp("same_link.json");
  ::unlink(link.c_str());
  ASSERT_EQ(::symlink(spec.c_str(), link.c_str()), 0);
  const std::string out = temp("same_out.json");
  expect_one_clear_message({
      {"budget --spec " + spec + " --out " + link, {"--out", "same_link.json", "is the input of --spec", "apart from every input"}},
      {"calibrate --readings " + readings + " --out " + out + " --spec-out " + out, {"--spec-out", "same_out.json", "also the output of --out", "a different path"}},
      {"calibrate --readings " + readings + " --out - --spec-out -", {"--spec-out", "\"-\"", "also the output of --out"}},
      {"simulate --merge " + temp("same_budget.json") + " --out " + temp("same_budget.json"), {"--out", "is the input of --merge"}},
  });
  EXPECT_EQ(read(spec), read(std::string(ISU_SOURCE_DIR) + "/cases/instruments/chart6-10.json"));
}

TEST(BadInput2, AReportIsBuiltBesideItsFolderAndNeverReplacesOtherFiles) {
  const fs::path mine = temp("not_a_report");
  fs::remove_all(mine);
  fs::create_directories(mine);
  write((mine / "thesis.tex").string(), "precious");
  expect_one_clear_message({{"report --no-simulation --gnuplot none --dir " + mine.string(), {"--dir", "not_a_report", "not an earlier isu report"}}});
  EXPECT_EQ(read((mine / "thesis.tex").string()), "precious");

  const fs::path dir = temp("report_staged");
  fs::remove_all(dir);
  ASSERT_EQ(run("report --quiet --no-simulation --gnuplot none --dir " + dir.string()).status, 0);
  const std::string page = read((dir / "index.html").string());
  ASSERT_FALSE(page.empty());
  EXPECT_TRUE(fs::exists(dir / ".isu-report"));
  // A rerun that fails midway (gnuplot fails) leaves the earlier report whole and no temporary folder.
  const auto failed = run("report --quiet --no-simulation --gnuplot false --dir " + dir.string());
  EXPECT_NE(failed.status, 0) << failed.out;
  EXPECT_EQ(read((dir / "index.html").string()), page);
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".report_staged.isu-"), std::string::npos) << e.path();
  // A rerun that succeeds replaces it.
  EXPECT_EQ(run("report --quiet --no-simulation --gnuplot none --dir " + dir.string()).status, 0);
  EXPECT_TRUE(fs::exists(dir / "index.html"));
}

}  // namespace
