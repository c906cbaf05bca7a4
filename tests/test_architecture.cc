// The dependency rule of docs/architecture.md, checked against the code: the table there says
// which parts each part may include, and every `#include "part/..."` in the tree must obey it.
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
  const std::set<std::string> allowed = {"budget/sensitivity.cc", "caltime/noise_integral.cc", "calibration/calibration_solve.cc",
                                         "calibration/tableless_calibration.cc", "calibration/plan_information.cc"};
  for (const char* part : {"models", "imu_log", "budget", "caltime", "calibration", "simulate", "verify", "reports", "cli"})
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

TEST(Architecture, EveryPartSaysWhatItIsFor) {
  for (const char* part : {"models", "imu_log", "budget", "caltime", "calibration", "simulate", "verify", "reports", "cli"})
    EXPECT_TRUE(fs::exists(fs::path(ISU_SOURCE_DIR) / part / "README.md")) << part << "/README.md";
}

}  // namespace
