// The solver module as what may change under isu: this build's module passes its check; a truncated
// copy, a FIFO, a folder or another library named by ISU_SOLVER_MODULE is a clear refusal before
// dlopen, never a signal or a hang.

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "calibration/solver_module_file.h"
#include "imu_log/imu_log.h"
#include "models/input_error.h"
#include "tests/cli_run.h"

namespace isu {
namespace {

using namespace isu_test;  // run, run_shell, temp, read, write, ... (tests/cli_run.h)

std::string build_module() {
  // The build tree's module sits at build/lib/isu beside build/cli/isu.
  const std::string bin = ISU_BINARY;
  return bin.substr(0, bin.rfind("/cli/")) + "/lib/isu/isu_solver.so";
}

void copy_prefix(const std::string& from, const std::string& to, std::size_t bytes) {
  std::ifstream in(from, std::ios::binary);
  std::string data(bytes, '\0');
  in.read(data.data(), std::streamsize(bytes));
  std::ofstream(to, std::ios::binary).write(data.data(), in.gcount());
}

// A calibration that needs the solver module (a rate table's readings; the table-less one does not load it).
std::string calibrate_readings() {
  static const std::string readings = [] {
    const std::string path = temp("solver_module_readings.json");
    const auto r = isu_test::run("simulate-calibration --quiet --plan " + std::string(ISU_SOURCE_DIR) +
                                 "/cases/plans/standard-24-with-rotations.json --out " + path);
    EXPECT_EQ(r.status, 0) << r.out;
    return path;
  }();
  return "calibrate --quiet --readings " + readings;
}

TEST(SolverModuleFile, ThisBuildsModulePassesAndATruncatedCopyIsRefusedBeforeDlopen) {
  EXPECT_EQ(check_solver_module_file(build_module()), "");
  struct stat st {};
  ASSERT_EQ(::stat(build_module().c_str(), &st), 0);
  for (const double fraction : {0.0, 0.01, 0.5, 0.999}) {
    const std::string cut = temp("isu_solver_cut.so");
    copy_prefix(build_module(), cut, std::size_t(double(st.st_size) * fraction));
    const std::string why = check_solver_module_file(cut);
    EXPECT_FALSE(why.empty()) << fraction;
    // Through the program: exit 2 naming the variable and the reason, no SIGBUS (which gives -1 here).
    const auto r = run_with_env("ISU_SOLVER_MODULE=" + cut, calibrate_readings());
    EXPECT_EQ(r.status, 2) << fraction << r.out;
    EXPECT_NE(r.out.find("ISU_SOLVER_MODULE"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(why), std::string::npos) << r.out;
  }
}

TEST(SolverModuleFile, AFifoAFolderAndAnotherLibraryAreRefusedWithoutBlocking) {
  const std::string fifo = temp("isu_solver_fifo.so");
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(check_solver_module_file(fifo), "a FIFO, not a regular file");
  // `timeout`: a hang would be exit 124, not the refusal's 2.
  const isu_test::CommandRun r = run_shell("ISU_SOLVER_MODULE=" + fifo + " timeout 20 " + std::string(ISU_BINARY) + " " + calibrate_readings());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("a FIFO, not a regular file"), std::string::npos) << r.out;
  EXPECT_EQ(check_solver_module_file(::testing::TempDir()), "a folder, not a regular file");
  const std::string text = temp("isu_solver_text.so");
  isu_test::write(text, "not an ELF file\n");
  EXPECT_EQ(check_solver_module_file(text), "not an ELF shared object");
  // A complete ELF shared object without this build's id: refused before dlopen runs its constructors.
  for (const char* other : {"/lib/x86_64-linux-gnu/libm.so.6", "/usr/lib/x86_64-linux-gnu/libm.so.6"}) {
    if (::access(other, R_OK) != 0) continue;
    EXPECT_NE(check_solver_module_file(other).find("not this build's solver module"), std::string::npos);
    break;
  }
}

}  // namespace
}  // namespace isu
