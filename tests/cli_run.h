#pragma once
// Runs the isu program as a user does (ISU_BINARY, set by tests/CMakeLists.txt) and reads
// and writes the files around it; shared by the command-line tests.
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace isu_test {

struct CommandRun {
  int status = -1;
  std::string out;  // stdout and stderr together
};

// `env` ("NAME=value ...") is set for this run only.
inline CommandRun run_with_env(const std::string& env, const std::string& args) {
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + std::string(ISU_BINARY) + " " + args + " 2>&1";
  CommandRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), int(buf.size()), p)) r.out += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline CommandRun run(const std::string& args) { return run_with_env("", args); }

// A shell command line (sh -c), its output (standard error joined) and exit status.
inline CommandRun run_shell(const std::string& command) {
  CommandRun r;
  FILE* p = ::popen(("(" + command + ") 2>&1").c_str(), "r");
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), int(buf.size()), p)) r.out += buf.data();
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Today's date (UTC), YYYY-MM-DD: what a report's title page says. Computed here the C++20 calendar's
// way, not as the engine does (gmtime and strftime), so that the test is an independent reference.
inline std::string today_utc() {
  const std::chrono::year_month_day d{std::chrono::floor<std::chrono::days>(std::chrono::system_clock::now())};
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04d-%02u-%02u", int(d.year()), unsigned(d.month()), unsigned(d.day()));
  return buf;
}

inline std::string temp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

inline void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

inline std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace isu_test
