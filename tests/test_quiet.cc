// --quiet prints nothing but errors, in every command (issue 35): each command of `isu --help`
// run with --quiet on good input writes nothing to standard output or standard error, and a
// command added without an entry here fails the test.
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli_run.h"

namespace {

namespace fs = std::filesystem;

TEST(Quiet, EveryCommandPrintsNothingButErrors) {
  const fs::path d = fs::path(::testing::TempDir()) / ("isu-quiet-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string t = d.string() + "/", cases = std::string(ISU_SOURCE_DIR) + "/cases/", x = std::string(ISU_XSENS_DIR) + "/";
  const std::string counts = " --log-gyro " + x + "xsens_gyro.txt --log-accel " + x + "xsens_acc.txt --log-format "
                             "time=s,gyro=rate:counts,accelerometer=acceleration:counts";
  // In order: later runs read what earlier ones wrote.
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"budget", "budget --dt 10 --target azimuth=1mrad"},
      {"budget", "budget --dt 10 --out " + t + "b.csv"},
      {"navigate", "navigate --out " + t + "n.json"},
      {"allocate", "allocate --target all.gyrocompass.azimuth=1mrad --out " + t + "a.json"},
      {"caltime", "caltime --out " + t + "c.json"},
      {"import-noise", "import-noise --yaml " + cases + "noise/kalibr-imu.yaml --out " + t + "imported.json"},
      {"simulate-calibration", "simulate-calibration --plan " + cases + "plans/standard-24-with-rotations.json --noise source --out " + t + "r.json"},
      {"calibrate", "calibrate --readings " + t + "r.json --out " + t + "cal.json"},
      {"calibrate", "calibrate" + counts + " --out " + t + "tl.json"},
      {"apply-calibration", "apply-calibration" + counts + " --calibration " + t + "tl.json --out " + t + "si.txt"},
      {"allan", "allan" + counts + " --calibration " + t + "tl.json --end 40 --out " + t + "allan.json"},
      {"simulate", "simulate --trials 20 --out " + t + "s.json"},
      {"report", "report --set gyro.bias=0.1deg/h --gnuplot none --dir " + t + "rep"},
      {"design-plan", "design-plan --target gyro.bias=0.01deg/h --out " + t + "plan.json"},
      {"verify", "verify"},
  };
  std::set<std::string> covered;
  for (const auto& [command, args] : runs) {
    const auto r = isu_test::run(args + " --quiet");
    EXPECT_EQ(r.status, 0) << args << "\n" << r.out;
    EXPECT_EQ(r.out, "") << args;
    covered.insert(command);
  }
  // Every command isu lists.
  std::istringstream help(isu_test::run("--help").out);
  bool in_commands = false;
  for (std::string line; std::getline(help, line);) {
    if (line == "commands:") {
      in_commands = true;
      continue;
    }
    if (!in_commands || line.rfind("  ", 0) != 0) {
      if (in_commands && line.empty()) break;
      continue;
    }
    const std::string name = line.substr(2, line.find(' ', 2) - 2);
    if (name == "help" || name == "--version") continue;
    EXPECT_TRUE(covered.count(name)) << "isu " << name << " has no --quiet run here";
  }
  EXPECT_GE(covered.size(), 13u);
}

}  // namespace
