// An instrument's description and its noise as bad input: spectra that diverge, correlations that are
// no correlation matrix, a left-handed gyro mounting; each refused in one line naming the field.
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

const std::string kSpec = R"({"gyro": {"pulse_weight": "12 arcsec/pulse", "quantization": "1 pulse"},
                               "accelerometer": {"pulse_weight": "254 pulses/s/g", "quantization": "2 pulses"})";
std::string spec_with(const std::string& more) { return kSpec + ", " + more + "}"; }

TEST(InstrumentInputs, SpectraAreCheckedAndADivergentOneIsExitTwo) {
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

TEST(InstrumentInputs, CorrelationsMustFormACorrelationMatrix) {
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

TEST(InstrumentInputs, LeftHandedGyroMounting) {
  const std::string left = R"({"gyro": {"pulse_weight": "12 arcsec/pulse", "quantization": "1 pulse",
      "instruments": [{}, {}, {"mounting": {"input": [0,0,1], "spin": [0,1,0], "output": [1,0,0]}}]},
      "accelerometer": {"pulse_weight": "254 pulses/s/g", "quantization": "2 pulses"}})";
  expect_one_clear_message({{"budget --spec " + file("left.json", left), {"left.json", "gyro.instruments[2].mounting", "left-handed", "output = input x spin"}}});
  std::string right = left;
  right.replace(right.find("[1,0,0]"), 7, "[-1,0,0]");
  EXPECT_EQ(run("budget --quiet --spec " + file("right.json", right)).status, 0);
}

}  // namespace
