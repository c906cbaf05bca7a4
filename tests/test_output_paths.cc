// What each kind of output path gets (models/output_file.h, docs/hardening.md "Output paths"): a
// regular file is replaced atomically, a FIFO, socket or character device is written through and
// never replaced, a link is followed and stays a link, a folder or a missing folder is refused
// before any computation, and a lost output is an error, not exit 0. None of these tests touches
// the machine's /dev: the devices are FIFOs, sockets, pipes and a private node in a temporary folder.
#include <chrono>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <sstream>
#include <fstream>
#include <iterator>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/output_file.h"
#include "models/input_error.h"
#include "tests/cli_run.h"
#include "tests/bad_input_cases.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using isu_test::read;
using isu_test::run;
using isu_test::write;

// A fresh folder of the test's own.
fs::path fresh_folder(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("output-paths-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Reads everything from a FIFO in a background thread (as a user's `cat fifo` would).
class FifoReader {
 public:
  explicit FifoReader(const fs::path& fifo) : fifo_(fifo), thread_([this, fifo] {
      const int fd = ::open(fifo.c_str(), O_RDONLY);
      if (fd < 0) return;
      char buf[65536];
      for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) text_.append(buf, std::size_t(n));
      ::close(fd);
    }) {}
  // Called after the writer has ended: a reader still waiting for a writer (the run failed before
  // opening the FIFO) is released by an empty write end.
  std::string finish() {
    const int fd = ::open(fifo_.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
    thread_.join();
    return text_;
  }

 private:
  fs::path fifo_;
  std::string text_;
  std::thread thread_;
};

bool names_fifo(const fs::path& p) { return fs::is_fifo(fs::symlink_status(p)); }

// Runs isu with its standard output on `stdout_fd` and its standard error into a file; returns
// the exit status and the error text.
std::pair<int, std::string> run_with_stdout(const std::vector<std::string>& args, int stdout_fd, const fs::path& err) {
  std::vector<std::string> words = {ISU_BINARY};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, stdout_fd, 1);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, ISU_BINARY, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return {-1, "spawn failed"};
  int st = 0;
  ::waitpid(pid, &st, 0);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, read(err.string())};
}

TEST(OutputPaths, AFifoIsWrittenThroughToItsReaderAndStaysAFifo) {
  const fs::path d = fresh_folder("fifo");
  const fs::path fifo = d / "budget.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  FifoReader reader(fifo);
  const auto r = run("budget --quiet --orientation case1 --method level --out " + fifo.string());
  const std::string text = reader.finish();
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(names_fifo(fifo)) << "the FIFO was replaced";
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["results"].size(), 1u);
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1) << "no temporary file beside it";
}

TEST(OutputPaths, ALinkToAFileIsFollowedAndStaysALink) {
  const fs::path d = fresh_folder("link-file");
  write((d / "real.json").string(), "old\n");
  fs::create_symlink("real.json", d / "link.json");  // relative, resolved against the link's folder
  const auto r = run("budget --quiet --orientation case1 --method level --out " + (d / "link.json").string());
  EXPECT_EQ(r.status, 0) << r.out;
  ASSERT_TRUE(fs::is_symlink(d / "link.json")) << "the link was replaced by a file";
  EXPECT_EQ(fs::read_symlink(d / "link.json"), "real.json");
  EXPECT_EQ(nlohmann::json::parse(read((d / "real.json").string()))["results"].size(), 1u);
}

TEST(OutputPaths, AChainOfLinksToAFifoIsWrittenThrough) {
  const fs::path d = fresh_folder("link-fifo");
  ASSERT_EQ(::mkfifo((d / "pipe").c_str(), 0600), 0);
  fs::create_symlink(d / "pipe", d / "first");
  fs::create_symlink("first", d / "second");
  FifoReader reader(d / "pipe");
  const auto r = run("caltime --quiet --sensor gyro --axis vertical --dt 10 --out " + (d / "second").string());
  const std::string text = reader.finish();
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::is_symlink(d / "second") && fs::is_symlink(d / "first") && names_fifo(d / "pipe"));
  EXPECT_TRUE(nlohmann::json::parse(text).contains("curves"));
}

TEST(OutputPaths, ADanglingLinkCreatesItsTargetAndStaysALink) {
  const fs::path d = fresh_folder("dangling");
  fs::create_symlink(d / "new.json", d / "link.json");
  const auto r = run("budget --quiet --orientation case2 --method gyrocompass --out " + (d / "link.json").string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::is_symlink(d / "link.json"));
  EXPECT_EQ(nlohmann::json::parse(read((d / "new.json").string()))["results"].size(), 1u);
}

TEST(OutputPaths, AReplacedFileKeepsItsPermissionsAndNoTemporaryIsLeft) {
  const fs::path d = fresh_folder("regular");
  const fs::path out = d / "budget.json";
  write(out.string(), "old\n");
  fs::permissions(out, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  struct stat old {};
  ASSERT_EQ(::stat(out.c_str(), &old), 0);
  EXPECT_EQ(run("budget --quiet --orientation case1 --method level --out " + out.string()).status, 0);
  struct stat st {};
  ASSERT_EQ(::stat(out.c_str(), &st), 0);
  EXPECT_NE(st.st_ino, old.st_ino) << "a regular file is replaced by rename, not rewritten in place";
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1) << "a temporary file was left";
}

TEST(OutputPaths, AFolderOrAMissingFolderIsRefusedBeforeAnyComputation) {
  const fs::path d = fresh_folder("refused");
  const std::string missing = (d / "no-such-folder" / "x.json").string();
  write((d / "file").string(), "a file\n");
  const std::string readings = (d / "readings.json").string();
  ASSERT_EQ(run("simulate-calibration --quiet --plan " + std::string(ISU_SOURCE_DIR) +
                "/cases/plans/small-bias-scale-misalignment.json --out " + readings)
                .status,
            0);
  struct Case {
    std::string args, option, path, why;
  };
  const std::vector<Case> cases = {
      // A gyrocompass at the pole is exit 3 once computed: exit 2 shows the path was refused first.
      {"budget --method gyrocompass --latitude 90 --out " + d.string(), "--out", d.string(), "is a folder"},
      {"budget --method gyrocompass --latitude 90 --out " + missing, "--out", missing, "does not exist"},
      {"caltime --out " + missing, "--out", missing, "does not exist"},
      {"simulate --trials 100000000 --out " + d.string(), "--out", d.string(), "is a folder"},
      {"simulate --merge a.json b.json --out " + missing, "--out", missing, "does not exist"},
      {"simulate-calibration --plan no-such-plan.json --out " + missing, "--out", missing, "does not exist"},
      {"calibrate --readings " + readings + " --out " + (d / "c.json").string() + " --spec-out " + missing, "--spec-out", missing,
       "does not exist"},
      {"report --no-simulation --dir " + (d / "file").string(), "--dir", (d / "file").string(), "is not a folder"},
      {"report --no-simulation --dir " + (d / "file" / "sub").string(), "--dir", (d / "file" / "sub").string(), "is not a folder"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    for (const std::string& s : {c.option, "\"" + c.path + "\"", c.why, std::string("allowed")})
      EXPECT_NE(r.out.find(s), std::string::npos) << c.args << ": no \"" << s << "\" in\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.args << "\n" << r.out;
  }
  EXPECT_TRUE(fs::is_directory(d));
  EXPECT_FALSE(fs::exists(d / "c.json")) << "calibrate wrote --out although --spec-out cannot be written";
}

TEST(OutputPaths, ASocketIsWrittenThrough) {
  const fs::path d = fresh_folder("socket");
  const fs::path path = d / "s";
  const int server = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(path.string().size(), sizeof addr.sun_path);
  std::strcpy(addr.sun_path, path.c_str());
  ASSERT_EQ(::bind(server, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(server, 1), 0);
  std::string text;
  std::thread reader([&] {
    const int c = ::accept(server, nullptr, nullptr);
    char buf[65536];
    for (ssize_t n; (n = ::read(c, buf, sizeof buf)) > 0;) text.append(buf, std::size_t(n));
    ::close(c);
  });
  const auto r = run("budget --quiet --orientation case1 --method level --out " + path.string());
  reader.join();
  ::close(server);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::is_socket(fs::symlink_status(path)));
  EXPECT_EQ(nlohmann::json::parse(text)["results"].size(), 1u);
}

TEST(OutputPaths, APrivateCharacterDeviceIsWrittenThroughNotReplaced) {
  // A null device node of the test's own (not the machine's /dev/null): a rename over it would
  // turn it into a regular file holding the budget.
  const fs::path d = fresh_folder("device");
  const fs::path node = d / "null";
  if (::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) GTEST_SKIP() << "mknod: " << std::strerror(errno);
  const auto r = run("budget --quiet --out " + node.string());
  EXPECT_EQ(r.status, 0) << r.out;
  struct stat st {};
  ASSERT_EQ(::lstat(node.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device node was replaced";
  EXPECT_EQ(st.st_rdev, makedev(1, 3));
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
}

TEST(OutputPaths, AProcFileDescriptorLinkWritesThroughToTheProcessOutput) {
  // What `--out /dev/stdout` resolves to, without touching /dev: /proc/self/fd/1 is a link to
  // "pipe:[N]", which names no file; the pipe is opened through it and written.
  const auto r = run("budget --quiet --orientation case1 --method level --out /proc/self/fd/1");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["results"].size(), 1u);
}

TEST(OutputPaths, LostStandardOutputEndsQuietlyBySigpipeNotExitZero) {
  // A pipe whose reader has gone: every write gets EPIPE, as `isu budget | head -c0` can. isu ends as
  // the standard tools do, by SIGPIPE's default action and without a message (issue 35); never with
  // exit 0 as if the output had been read.
  const fs::path d = fresh_folder("stdout");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"budget"}, {"budget", "--out", "-"}, {"caltime", "--dt", "10"}, {"help"}}) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    ::close(fds[0]);
    const auto [status, err] = run_with_stdout(args, fds[1], d / "err.txt");
    ::close(fds[1]);
    EXPECT_EQ(status, -1) << args[0] << ": ended by a signal, not an exit: " << err;
    EXPECT_EQ(err, "") << args[0];
  }
}

TEST(OutputPaths, AFifoWhoseReaderClosesEarlyIsAWriteError) {
  isu::install_output_signal_cleanup();  // EPIPE, not death by SIGPIPE, as in isu
  const fs::path d = fresh_folder("early-close");
  const fs::path fifo = d / "f";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread reader([&] {
    const int fd = ::open(fifo.c_str(), O_RDONLY);
    char c;
    (void)::read(fd, &c, 1);  // one byte, then gone: the rest of the 4 MiB has nowhere to go
    ::close(fd);
  });
  const std::string big(4 << 20, 'x');
  try {
    isu::write_output(fifo.string(), big, "--out");
    ADD_FAILURE() << "a write to a FIFO without a reader succeeded";
  } catch (const isu::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(fifo.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(EPIPE)), std::string::npos) << e.what();
  }
  reader.join();
  EXPECT_TRUE(names_fifo(fifo));
}

TEST(OutputPaths, SeveralOutputsAreAllWrittenOrNone) {
  // calibrate --out A --spec-out B: B fails (its FIFO's reader leaves), so A must stay as it was,
  // and no temporary file is left beside it.
  isu::install_output_signal_cleanup();
  const fs::path d = fresh_folder("all-or-none");
  const fs::path a = d / "a.json", fifo = d / "b.fifo";
  { std::ofstream(a) << "old"; }
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread reader([&] {
    const int fd = ::open(fifo.c_str(), O_RDONLY);
    char c;
    (void)::read(fd, &c, 1);
    ::close(fd);
  });
  EXPECT_THROW(isu::write_outputs({{a.string(), "new", "--out"}, {fifo.string(), std::string(4 << 20, 'x'), "--spec-out"}}),
               isu::OutputError);
  reader.join();
  std::ifstream in(a);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "old");
  for (const auto& e : fs::directory_iterator(d)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  // Both writable: both written.
  const fs::path b = d / "b.json";
  isu::write_outputs({{a.string(), "new", "--out"}, {b.string(), "spec", "--spec-out"}});
  std::ifstream ina(a), inb(b);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(ina)), std::istreambuf_iterator<char>()), "new");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(inb)), std::istreambuf_iterator<char>()), "spec");
}

TEST(OutputPaths, TheLibraryRefusesWhatCannotBeAnOutput) {
  const fs::path d = fresh_folder("library");
  EXPECT_THROW(isu::check_output_path(d.string(), "--out"), isu::InputError);
  EXPECT_THROW(isu::check_output_path("", "--out"), isu::InputError);
  EXPECT_THROW(isu::check_output_path((d / "a" / "b").string(), "--out"), isu::InputError);
  fs::create_symlink("loop", d / "loop");
  EXPECT_THROW(isu::check_output_path((d / "loop").string(), "--out"), isu::InputError);
  EXPECT_NO_THROW(isu::check_output_path((d / "new.json").string(), "--out"));
  EXPECT_NO_THROW(isu::check_output_path("-", "--out"));
  EXPECT_NO_THROW(isu::check_output_directory((d / "new" / "deeper").string(), "--dir"));
  isu::write_output((d / "new.json").string(), "{}\n");
  EXPECT_EQ(read((d / "new.json").string()), "{}\n");
}

}  // namespace

// Outputs as bad input: an output that names another output or an input, a name at the file
// system's limit, a file-size limit (an OutputError, not a signal).
namespace {
using namespace isu_test;  // run, file, temp, expect_one_clear_message, ... (tests/cli_run.h, bad_input_cases.h)

TEST(OutputPaths, AnOutputMustDifferFromTheOtherOutputsAndTheInputs) {
  const std::string spec = temp("same_spec.json"), readings = std::string(ISU_SOURCE_DIR) + "/fuzz/seeds/readings/small.json";
  ASSERT_EQ(run("budget --quiet --out " + temp("same_budget.json")).status, 0);
  write(spec, read(std::string(ISU_SOURCE_DIR) + "/cases/instruments/chart6-10.json"));
  const std::string link = temp("same_link.json");
  ::unlink(link.c_str());
  ASSERT_EQ(::symlink(spec.c_str(), link.c_str()), 0);
  const std::string out = temp("same_out.json");
  expect_one_clear_message({
      {"budget --spec " + spec + " --out " + link, {"--out", "same_link.json", "is the input of --spec", "apart from every input"}},
      {"calibrate --readings " + readings + " --out " + out + " --spec-out " + out, {"--spec-out", "same_out.json", "also the output of --out", "a different path"}},
      {"calibrate --readings " + readings + " --out - --spec-out -", {"--spec-out", "\"-\"", "also the output of --out"}},
      {"simulate --merge " + temp("same_budget.json") + " --out " + temp("same_budget.json"), {"--out", "is the input of --merge"}},
  });
  EXPECT_EQ(read(spec), read(std::string(ISU_SOURCE_DIR) + "/cases/instruments/chart6-10.json"));
}

}  // namespace

namespace isu {
namespace {
using namespace isu_test;  // run, run_shell, temp, read, write, ... (tests/cli_run.h)

// An output name of 255 bytes (the file system's limit) is written: the temporary beside it has a
// short name of its own, not NAME.tmp.N.
TEST(OutputPaths, ANameOfTheFileSystemsLimitIsWritten) {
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
TEST(OutputPaths, AFileSizeLimitIsAnOutputErrorNotASignal) {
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

}  // namespace
}  // namespace isu

namespace {

// A reader that stops reading (head): isu ends quietly as the standard tools do, by SIGPIPE (141 in a
// shell), with no message; the table's own flush and a JSON stream to "-" alike. A file stays a file.
TEST(OutputPaths, AClosedPipeEndsQuietlyAsTheStandardToolsDo) {
  const std::string isu = ISU_BINARY;
  for (const std::string& args : {std::string("budget --out -"), std::string("simulate --trials 2000 --out -")}) {
    const isu_test::CommandRun r =
        isu_test::run_shell("(" + isu + " " + args + "; echo \"status $?\" >&2) | head -c 1 > " + isu_test::temp("head-read.txt"));
    EXPECT_NE(r.out.find("status 141"), std::string::npos) << args << ": " << r.out;
    EXPECT_EQ(r.out.find("Broken pipe"), std::string::npos) << args << ": " << r.out;
    EXPECT_EQ(r.out.find("isu "), std::string::npos) << args << ": no message: " << r.out;
  }
}

}  // namespace
