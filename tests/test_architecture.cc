// The dependency rule of docs/architecture.md, checked against the code: the table there says
// which parts each part may include, and every `#include "part/..."` in the tree must obey it.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, sep);) {
    const auto b = item.find_first_not_of(" `"), e = item.find_last_not_of(" `");
    out.push_back(b == std::string::npos ? "" : item.substr(b, e - b + 1));
  }
  return out;
}

// part -> the parts it may include, from the table whose first column is "part".
std::map<std::string, std::set<std::string>> allowed_from_doc() {
  std::ifstream in(std::string(ISU_SOURCE_DIR) + "/docs/architecture.md");
  std::map<std::string, std::set<std::string>> allowed;
  bool in_table = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| part |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.rfind("|", 0) != 0) break;
    const auto cells = split(line, '|');  // "", part, target, source, may include, ""
    if (cells.size() < 5 || cells[1].rfind("---", 0) == 0) continue;
    for (const auto& p : split(cells[4], ',')) allowed[cells[1]].insert(p);
  }
  return allowed;
}

TEST(Architecture, NoIncludeRunsTheWrongWay) {
  const auto allowed = allowed_from_doc();
  ASSERT_GE(allowed.size(), 8u) << "the table of docs/architecture.md was not found";
  std::set<std::string> parts;
  for (const auto& [part, _] : allowed) parts.insert(part);
  const std::regex include(R"(^\s*#\s*include\s*"([a-z_]+)/)");
  int checked = 0;
  for (const auto& [part, may] : allowed) {
    const fs::path folder = fs::path(ISU_SOURCE_DIR) / part;
    ASSERT_TRUE(fs::is_directory(folder)) << part;
    for (const auto& entry : fs::directory_iterator(folder)) {
      const auto ext = entry.path().extension();
      if (ext != ".h" && ext != ".cc") continue;
      std::ifstream in(entry.path());
      int line_no = 0;
      for (std::string line; std::getline(in, line);) {
        ++line_no;
        std::smatch m;
        if (!std::regex_search(line, m, include) || !parts.count(m[1])) continue;
        ++checked;
        EXPECT_TRUE(may.count(m[1])) << entry.path().string() << ":" << line_no << ": " << part << " includes " << m[1]
                                     << ", which docs/architecture.md does not allow";
      }
    }
  }
  EXPECT_GT(checked, 100) << "too few includes seen: the scan is broken";
}

TEST(Architecture, CeresOnlyWhereItDifferentiatesOrSolves) {
  const std::set<std::string> allowed = {"budget/sensitivity.cc", "caltime/noise_integral.cc", "calibration/plan_information.cc",
                                         "solver/ceres_calibrate.cc", "calibration/tableless_solve.cc"};
  for (const char* part : {"models", "imu_log", "budget", "caltime", "calibration", "solver", "navigate", "allocate", "simulate", "verify", "reports", "cli"})
    for (const auto& entry : fs::directory_iterator(fs::path(ISU_SOURCE_DIR) / part)) {
      std::ifstream in(entry.path());
      std::stringstream s;
      s << in.rdbuf();
      const std::string name = std::string(part) + "/" + entry.path().filename().string();
      if (s.str().find("#include <ceres/") != std::string::npos) {
        EXPECT_TRUE(allowed.count(name)) << name << " includes Ceres";
      }
    }
}

// What the dynamic loader maps for `isu ARGS` (glibc's LD_DEBUG=files lists every object it loads).
std::string objects_loaded_by(const std::string& args) {
  const std::string cmd = "cd " + testing::TempDir() + " && LD_DEBUG=files " + ISU_BINARY + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  for (std::size_t n; p && (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  if (p) ::pclose(p);
  return out;
}

TEST(Architecture, ProgramDoesNotLoadTheSolver) {
  // A command that does not solve starts without Ceres and its shared libraries.
  // Nor does a table-less calibration, whose fits need no solver library (calibration/tableless_solve.cc).
  const std::string xsens = "calibrate --quiet --log-gyro " + std::string(ISU_XSENS_DIR) + "/xsens_gyro.txt --log-accel " + std::string(ISU_XSENS_DIR) +
                            "/xsens_acc.txt --log-format time=s,gyro=rate:counts,accelerometer=acceleration:counts --out arch_xsens.json";
  for (const std::string& args : {std::string("--version"), std::string("budget --out arch_budget.json --quiet"), xsens}) {
    const std::string loaded = objects_loaded_by(args);
    ASSERT_NE(loaded.find("libstdc++"), std::string::npos) << "LD_DEBUG listed nothing:\n" << loaded;
    for (const char* lib : {"isu_solver.so", "libglog", "libcholmod", "liblapack", "libgflags"})
      EXPECT_EQ(loaded.find(lib), std::string::npos) << "isu " << args << " loaded " << lib;
  }
  // The one that solves loads the module, and the module brings Ceres's dependencies.
  const std::string plan = std::string(ISU_SOURCE_DIR) + "/cases/plans/small-bias-scale-misalignment.json";
  ASSERT_EQ(std::system((std::string("cd ") + testing::TempDir() + " && " + ISU_BINARY + " simulate-calibration --plan " + plan +
                         " --out arch_readings.json --quiet").c_str()),
            0);
  const std::string loaded = objects_loaded_by("calibrate --readings arch_readings.json --out arch_calibration.json");
  EXPECT_NE(loaded.find("isu_solver.so"), std::string::npos) << loaded.substr(0, 2000);
  EXPECT_NE(loaded.find("libglog"), std::string::npos);
  EXPECT_NE(loaded.find("wrote"), std::string::npos) << "calibrate did not finish:\n" << loaded.substr(loaded.size() > 2000 ? loaded.size() - 2000 : 0);
}

TEST(Architecture, EveryPartSaysWhatItIsFor) {
  for (const char* part : {"models", "imu_log", "budget", "caltime", "calibration", "solver", "navigate", "allocate", "simulate", "verify", "reports", "cli"})
    EXPECT_TRUE(fs::exists(fs::path(ISU_SOURCE_DIR) / part / "README.md")) << part << "/README.md";
}

}  // namespace
