// The programs isu starts end before isu goes on, whatever they start themselves
// (reports/child_process.h): the exit status, the output files, the descriptors given, and a
// process that escaped into a session of its own, gone when run_child returns.
#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "reports/child_process.h"
#include "tests/cli_run.h"

namespace {

namespace fs = std::filesystem;
using isu::ChildRun;
using isu::run_child;

std::string scratch(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("isu-child-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return (d / name).string();
}

bool process_exists(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

TEST(ChildProcess, GivesTheExitStatusAndWritesItsOutputWhereAsked) {
  ChildRun r;
  r.argv = {"sh", "-c", "echo out; echo err >&2; exit 3"};
  r.stdout_path = scratch("out.txt");
  r.stderr_path = scratch("err.txt");
  EXPECT_EQ(run_child(r), 3);
  EXPECT_EQ(isu_test::read(r.stdout_path), "out\n");
  EXPECT_EQ(isu_test::read(r.stderr_path), "err\n");
  r.argv = {"sh", "-c", "echo one; echo two >&2"};
  r.stderr_path = r.stdout_path;  // one file for both
  EXPECT_EQ(run_child(r), 0);
  EXPECT_EQ(isu_test::read(r.stdout_path), "one\ntwo\n");
}

TEST(ChildProcess, AProgramThatIsMissingOrKilledSaysSo) {
  ChildRun r;
  r.argv = {"isu-no-such-program-anywhere"};
  EXPECT_EQ(run_child(r), 127);
  r.argv = {"sh", "-c", "kill -TERM $$"};
  EXPECT_EQ(run_child(r), 128 + SIGTERM);
  r.argv = {"pwd"};
  r.cwd = fs::path(scratch("x")).parent_path().string();
  r.stdout_path = scratch("pwd.txt");
  EXPECT_EQ(run_child(r), 0);
  EXPECT_EQ(isu_test::read(r.stdout_path), fs::canonical(r.cwd).string() + "\n");
}

TEST(ChildProcess, TheDescriptorsGivenAreTheProgramsOwn) {
  int p[2];
  ASSERT_EQ(::pipe2(p, O_CLOEXEC), 0);
  ChildRun r;
  r.argv = {"sh", "-c", "echo through-four >&4"};
  r.fds = {{4, p[1]}};
  EXPECT_EQ(run_child(r), 0);
  ::close(p[1]);
  char buf[64] = {};
  const ssize_t n = ::read(p[0], buf, sizeof buf - 1);
  ::close(p[0]);
  EXPECT_EQ(std::string(buf, n > 0 ? std::size_t(n) : 0), "through-four\n");
}

// A daemon in a session of its own (as Chromium's crash handler makes itself) is re-parented to
// the keeper, which ends it: nothing the program started outlives run_child.
TEST(ChildProcess, WhatTheProgramLeavesBehindHasEndedWhenItReturns) {
  const std::string pidfile = scratch("daemon.pid");
  fs::remove(pidfile);
  ChildRun r;
  r.argv = {"sh", "-c", "setsid sh -c 'echo $$ > " + pidfile + "; exec sleep 300' & while [ ! -s " + pidfile + " ]; do sleep 0.05; done; exit 0"};
  EXPECT_EQ(run_child(r), 0);
  const pid_t daemon = pid_t(std::stol(isu_test::read(pidfile)));
  EXPECT_FALSE(process_exists(daemon)) << "pid " << daemon << " outlived run_child";
}

TEST(ChildProcess, ADestroyedProcessEndsWithEverythingItStarted) {
  const std::string pidfile = scratch("daemon2.pid");
  fs::remove(pidfile);
  {
    ChildRun r;
    r.argv = {"sh", "-c", "setsid sh -c 'echo $$ > " + pidfile + "; exec sleep 300' & exec sleep 300"};
    isu::ChildProcess p(r);
    for (int i = 0; i < 400 && !fs::exists(pidfile); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_FALSE(p.wait_for(0.1));  // still running
  }
  ASSERT_TRUE(fs::exists(pidfile));
  EXPECT_FALSE(process_exists(pid_t(std::stol(isu_test::read(pidfile)))));
}

}  // namespace
