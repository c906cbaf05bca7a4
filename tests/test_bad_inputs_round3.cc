// Issue 31, bad input round three: what changes under isu while it reads (a log truncated by its
// logger, a truncated copy of the solver module, a FIFO named as the module) is a clear refusal,
// never a signal or a hang.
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
#include "cli_run.h"
#include "imu_log/imu_log.h"
#include "models/input_error.h"

namespace isu {
namespace {

using isu_test::run_with_env;
using isu_test::temp;

const std::string kXsensGyro = std::string(ISU_XSENS_DIR) + "/xsens_gyro.txt";
const std::string kXsensAccel = std::string(ISU_XSENS_DIR) + "/xsens_acc.txt";
const std::string kXsensFormat = "time=s,gyro=rate:counts,accelerometer=acceleration:counts";

// A shell command line (sh -c), its output and exit status.
isu_test::CommandRun run_shell(const std::string& command) {
  isu_test::CommandRun r;
  FILE* p = ::popen(("(" + command + ") 2>&1").c_str(), "r");
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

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
    const std::string path = temp("round3_readings.json");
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

// A logger still writing, rotating or truncating its file while isu reads it: every read either
// gives rows or one clear InputError; a mapped file would end in SIGBUS on the pages cut away.
TEST(LogReading, ALogTruncatedWhileItIsReadIsNeverASignal) {
  const std::string path = temp("shrinking_log.txt");
  std::string full;
  for (int i = 0; i < 200000; ++i) full += std::to_string(0.01 * i) + " 0.001 0.002 0.003 0.1 0.2 9.8\n";
  std::atomic<bool> stop{false};
  isu_test::write(path, full);
  std::thread cutter([&] {
    while (!stop) {
      ::truncate(path.c_str(), off_t(full.size() / 7));
      std::ofstream(path, std::ios::binary) << full;
    }
  });
  int read_whole = 0, refused = 0, shorter = 0;
  for (int k = 0; k < 40; ++k) {
    try {
      const ImuLog log = read_imu_log(path, LogFormat{});
      (log.size() == 200000 ? read_whole : shorter)++;
    } catch (const InputError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find("shrinking_log.txt"), std::string::npos) << e.what();
    }
  }
  stop = true;
  cutter.join();
  EXPECT_EQ(read_whole + refused + shorter, 40);
}

// A named pipe is opened without waiting for its writer (that would hang for ever when none comes);
// a logger that starts writing a little later is read whole. (A FIFO nothing writes to is refused
// after 10 s, in the hostile suite.)
TEST(LogReading, AFifoWhoseWriterComesLateIsReadWhole) {
  const std::string fifo = temp("late_writer.fifo");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string text;
  for (int i = 0; i < 5000; ++i) text += std::to_string(0.01 * i) + " 0.001 0.002 0.003 0.1 0.2 9.8\n";
  std::thread writer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    std::ofstream(fifo, std::ios::binary) << text;
  });
  const ImuLog log = read_imu_log(fifo, LogFormat{});
  writer.join();
  EXPECT_EQ(log.size(), 5000u);
  std::filesystem::remove(fifo);
}

// Swapped --log-gyro/--log-accel, one file for both, and counts read as SI: refused before the solve
// (exit 2 at once, not after a 12 s calibration), each naming the option and the fix.
TEST(TablelessBadInput, SwappedOrRepeatedLogFilesAndCountsAsSIAreRefused) {
  const std::string f = " --log-format " + kXsensFormat;
  const struct {
    std::string args, words;
  } cases[] = {
      {"calibrate --log-gyro " + kXsensGyro + " --log-accel " + kXsensGyro + f, "--log-accel: \"" + kXsensGyro + "\" is the same file as --log-gyro"},
      {"calibrate --log-gyro " + kXsensAccel + " --log-accel " + kXsensGyro + f, "they look swapped"},
      {"calibrate --log-gyro " + kXsensGyro + " --log-accel " + kXsensAccel, "these look like raw counts: pass --log-format gyro=rate:counts"},
      {"calibrate --log-gyro " + kXsensGyro + " --log-accel " + kXsensAccel + f + " --sigma-from both", "--sigma-from: \"both\"; allowed: prior, fit, larger"},
  };
  for (const auto& c : cases) {
    const auto r = isu_test::run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.words), std::string::npos) << r.out;
  }
  // A second name of the same file (a link) is the same file.
  const std::string link = temp("xsens_gyro_link.txt");
  ::unlink(link.c_str());
  ASSERT_EQ(::symlink(kXsensGyro.c_str(), link.c_str()), 0);
  const auto r = isu_test::run("calibrate --log-gyro " + kXsensGyro + " --log-accel " + link + f);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("is the same file as --log-gyro"), std::string::npos) << r.out;
}

// An output name of 255 bytes (the file system's limit) is written: the temporary beside it has a
// short name of its own, not NAME.tmp.N.
TEST(OutputFiles, ANameOfTheFileSystemsLimitIsWritten) {
  const std::string folder = temp(std::string("long-name") + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string name = std::string(250, 'b') + ".json";
  ASSERT_EQ(name.size(), 255u);
  const auto r = isu_test::run("budget --quiet --out " + folder + "/" + name);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(folder + "/" + name));
  for (const auto& e : std::filesystem::directory_iterator(folder)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

// Under a file size limit (ulimit -f) a write that reaches it is EFBIG: exit 5 with the reason, the
// temporary file removed, the old output intact; not death by SIGXFSZ with NAME.tmp.N left behind.
TEST(OutputFiles, AFileSizeLimitIsAnOutputErrorNotASignal) {
  const std::string folder = temp(std::string("size-limit") + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const std::string out = folder + "/budget.json";
  isu_test::write(out, "old");
  // 8 blocks of 512 bytes: the default budget's JSON (about 300 kB with --dt) does not fit.
  const auto r = run_shell("ulimit -f 8; exec " + std::string(ISU_BINARY) + " budget --quiet --dt 10 --out " + out);
  EXPECT_EQ(r.status, 5) << r.out;
  EXPECT_NE(r.out.find("File too large"), std::string::npos) << r.out;
  EXPECT_EQ(isu_test::read(out), "old");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    ++files;
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
  EXPECT_EQ(files, 1);
}

// What was accepted silently or refused wrongly: "+-2", sample intervals of 1e-12 s, time=h, a key
// twice in --log-format; time=us and time=ns (robot logs) are read; messages name the options a user
// typed, and a long path keeps its file name.
TEST(LogBadInput, SignsUnitsAndTimesAreReadAsTheyMustBe) {
  const std::string dir = temp(std::string("round3-logs") + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto log_of = [&](const std::string& name, const std::string& text) {
    isu_test::write(dir + "/" + name, text);
    return dir + "/" + name;
  };
  std::string rows;
  for (int i = 0; i < 50; ++i) rows += std::to_string(i) + " 1 2 3 4 5 6\n";
  const std::string ns_log = log_of("ns.txt", [&] {
    std::string r;
    for (int i = 0; i < 50; ++i) r += std::to_string(1700000000000000000LL + 10000000LL * i) + " 1 2 3 4 5 9.8\n";
    return r;
  }());
  const struct {
    std::string args, words;
  } refused[] = {
      {"allan --log " + log_of("plusminus.txt", "0 1 2 3 4 5 6\n1 1 +-2 3 4 5 6\n"), "\"+-2\" is not a decimal number"},
      {"allan --log " + log_of("pico.txt", "0 1 2 3 4 5 6\n1e-12 1 2 3 4 5 6\n2e-12 1 2 3 4 5 6\n"), "a median sample interval of 1e-12 s"},
      {"allan --log " + log_of("rows.txt", rows) + " --log-format time=h", "--log-format time: \"h\"; allowed: s, ms, us, ns"},
      {"allan --log " + log_of("rows2.txt", rows) + " --log-format time=s,time=ms", "--log-format time: given twice"},
      {"calibrate --log " + log_of("rows3.txt", rows) + " --static-window 0", "--static-window: 0; allowed: above 0 s"},
      {"calibrate --log " + log_of("rows4.txt", rows) + " --static-window 40 --initial-static 30", "--static-window: 40; allowed: at most the initial rest"},
  };
  for (const auto& c : refused) {
    const auto r = isu_test::run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.words), std::string::npos) << c.args << "\n" << r.out;
  }
  // Nanoseconds and microseconds are time units a log may have: read, and the interval found.
  ImuLog ns = read_imu_log(ns_log, parse_log_format("time=ns", "--log-format"));
  EXPECT_NEAR(ns.sample_time_s(), 0.01, 1e-6);  // a double holds 1.7e18 ns to 256 ns
  ImuLog us = read_imu_log(log_of("us.txt", "0 1 2 3 4 5 6\n10000 1 2 3 4 5 6\n20000 1 2 3 4 5 6\n"), parse_log_format("time=us", "--log-format"));
  EXPECT_NEAR(us.sample_time_s(), 0.01, 1e-15);
  // A long path keeps its file name in the message.
  const std::string deep = dir + "/" + std::string(120, 'd');
  std::filesystem::create_directories(deep);
  const auto r = isu_test::run("allan --log " + deep + "/the-missing-log.txt");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("the-missing-log.txt"), std::string::npos) << r.out;
}

// report --dir: missing parents are made (the docs promise it), "rep/" is "rep", a name of 255 bytes
// is staged under a short name; a name of 256 bytes and a loop of links are bad input (exit 2), not
// an output error found after the work.
TEST(ReportDir, ParentsTrailingSlashesLongNamesAndLinkLoops) {
  const std::string base = temp(std::string("report-dirs") + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  const std::string report = "report --quiet --no-simulation --gnuplot none --dir ";
  auto r = isu_test::run(report + base + "/a/b/c/rep");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(base + "/a/b/c/rep/index.html"));
  r = isu_test::run(report + base + "/slash/");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(base + "/slash/index.html"));
  r = isu_test::run(report + base + "/" + std::string(255, 'r'));
  EXPECT_EQ(r.status, 0) << r.out;
  r = isu_test::run(report + base + "/" + std::string(256, 'r'));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("has a name of 256 bytes"), std::string::npos) << r.out;
  ::unlink((base + "/loop1").c_str());
  ::unlink((base + "/loop2").c_str());
  ASSERT_EQ(::symlink((base + "/loop1").c_str(), (base + "/loop2").c_str()), 0);
  ASSERT_EQ(::symlink((base + "/loop2").c_str(), (base + "/loop1").c_str()), 0);
  r = isu_test::run(report + base + "/loop1/rep");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("Too many levels of symbolic links"), std::string::npos) << r.out;
  for (const auto& e : std::filesystem::directory_iterator(base))
    EXPECT_EQ(e.path().filename().string().find(".isu-"), std::string::npos) << e.path();  // no staging left behind
}

// Accepted silently before: a key twice in a noise YAML, one coefficient targeted twice in design-plan,
// one --set key twice; and a stuck channel in allan ended in exit 4 on a non-finite number.
TEST(SilentlyAccepted, DuplicatesAreRefusedAndAStuckChannelIsNamed) {
  const std::string dir = temp(std::string("round3-silent") + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  isu_test::write(dir + "/imu.yaml", "gyroscope_noise_density: 1e-4\ngyroscope_noise_density: 2e-4\nupdate_rate: 100\n");
  std::string stuck;
  for (int i = 0; i < 4000; ++i)
    stuck += std::to_string(0.01 * i) + " 5 " + std::to_string(1e-3 * ((i * 7919) % 13 - 6)) + " 0.001 0.01 0.02 " +
             std::to_string(9.8 + 1e-3 * ((i * 104729) % 11 - 5)) + "\n";
  isu_test::write(dir + "/stuck.txt", stuck);
  const struct {
    std::string args, words;
  } cases[] = {
      {"import-noise " + dir + "/imu.yaml --out " + dir + "/spec.json", "gyroscope_noise_density: given twice (line 2)"},
      {"design-plan --target gyro.bias=0.01deg/h --target gyro2.bias=0.02deg/h", "gyro2.bias targeted twice"},
      {"budget --set gyro.bias=0.1deg/h --set gyro.bias=0.2deg/h", "\"gyro.bias\" is set twice"},
      {"caltime --set accelerometer.bias=1ug --set accelerometer.bias=2ug", "is set twice"},
      {"allan --log " + dir + "/stuck.txt", "channel gx reads 5 in every sample"},
  };
  for (const auto& c : cases) {
    const auto r = isu_test::run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.words), std::string::npos) << c.args << "\n" << r.out;
  }
  // A kind's key and one instrument's are different keys: the instrument's overrides.
  EXPECT_EQ(isu_test::run("budget --quiet --set gyro.bias=0.1deg/h --set gyro2.bias=0.2deg/h --out " + dir + "/b.json").status, 0);
  EXPECT_EQ(isu_test::run("allan --quiet --channels gy,az --log " + dir + "/stuck.txt --out " + dir + "/a.json").status, 0);
}

// A --gnuplot that fails is bad input named as such (exit 2), not an internal error (exit 4); a
// relative --gnuplot ./script is found from where isu was started, not from the staging folder.
TEST(ReportGnuplot, AFailingOrRelativeGnuplot) {
  const std::string base = temp(std::string("report-gnuplot") + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  isu_test::write(base + "/fail.sh", "#!/bin/sh\nexit 1\n");
  isu_test::write(base + "/wrap.sh", "#!/bin/sh\nexec gnuplot \"$@\"\n");
  ::chmod((base + "/fail.sh").c_str(), 0755);
  ::chmod((base + "/wrap.sh").c_str(), 0755);
  const std::string report = "report --quiet --no-simulation --dir ";
  auto r = run_shell("cd " + base + " && " + ISU_BINARY + " " + report + "r1 --gnuplot ./fail.sh");
  EXPECT_EQ(r.status, 2) << r.out;
  const std::string script = std::filesystem::path(base + "/fail.sh").lexically_normal().string();
  EXPECT_NE(r.out.find("--gnuplot: \"" + script + "\" failed on the report's scripts"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(base + "/r1"));
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    r = run_shell("cd " + base + " && " + ISU_BINARY + " " + report + "r2 --gnuplot ./wrap.sh");
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_TRUE(std::filesystem::exists(base + "/r2/index.html"));
  }
}

}  // namespace
}  // namespace isu
