// Raw IMU logs as bad input and as files that change while isu reads them: a log truncated by its
// logger is a clear error, never a signal; a FIFO whose writer comes late is read whole; signs, units
// and times are read as they must be; duplicates are refused and a stuck channel is named.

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

const std::string kXsensGyro = std::string(ISU_XSENS_DIR) + "/xsens_gyro.txt";
const std::string kXsensAccel = std::string(ISU_XSENS_DIR) + "/xsens_acc.txt";
const std::string kXsensFormat = "time=s,gyro=rate:counts,accelerometer=acceleration:counts";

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

// What was accepted silently or refused wrongly: "+-2", sample intervals of 1e-12 s, time=h, a key
// twice in --log-format; time=us and time=ns (robot logs) are read; messages name the options a user
// typed, and a long path keeps its file name.
TEST(LogInputs, SignsUnitsAndTimesAreReadAsTheyMustBe) {
  const std::string dir = temp(std::string("log-inputs") + "-" + std::to_string(::getpid()));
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

// Accepted silently before: a key twice in a noise YAML, one coefficient targeted twice in design-plan,
// one --set key twice; and a stuck channel in allan ended in exit 4 on a non-finite number.
TEST(LogInputs, DuplicatesAreRefusedAndAStuckChannelIsNamed) {
  const std::string dir = temp(std::string("log-inputs-silent") + "-" + std::to_string(::getpid()));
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

}  // namespace
}  // namespace isu
