// Every input file as a user meets it through the command line: read with a size limit and stopped at
// its first invalid byte, each quantity in its physical range, values echoed cut short, and the field's
// path named apart from the file's. One line naming the field, the value and what is allowed, with the
// exit status of docs/hardening.md.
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

TEST(InputFiles, InputsAreReadWithALimitAndStopAtTheFirstInvalidByte) {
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

TEST(InputFiles, QuantitiesOutsideTheirPhysicalRangeAreExitTwoNamingTheField) {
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

TEST(InputFiles, EchoedValuesAreCutTo80Characters) {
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

TEST(InputFiles, FieldPathsAreNamedApartFromTheFile) {
  const std::string spec = file("glued.json", R"({"gyro": {"pulse_weight": "12 arcsec/pulse", "quantization": "1 pulse",
      "instruments": [{"mounting": {"input": [1,0,0], "spin": [0,1,0], "output": [0,0,2]}}, {}, {}]},
      "accelerometer": {"pulse_weight": "254 pulses/s/g", "quantization": "2 pulses"}})");
  expect_one_clear_message({{"budget --spec " + spec, {"glued.json: gyro.instruments[0].mounting", "not orthonormal"}}});
  const auto r = run("budget --spec " + spec);
  EXPECT_EQ(r.out.find("json.gyro"), std::string::npos) << r.out;
}

}  // namespace
