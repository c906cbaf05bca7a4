#include "reports/child_process.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "models/input_error.h"

namespace isu {
namespace {

// The keepers running now (0: a free slot), for the signal handler, which may only read them.
constexpr int kSlots = 64;
std::atomic<pid_t> g_keepers[kSlots];
std::mutex g_install_mutex;
int g_running = 0;  // keepers running; the handlers are installed while it is above zero
struct sigaction g_previous[3];
constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};

void on_signal(int sig) {
  const int saved = errno;
  for (auto& k : g_keepers)
    if (const pid_t p = k.load(); p > 0) kill(p, SIGTERM);
  for (auto& k : g_keepers)
    if (const pid_t p = k.load(); p > 0) waitpid(p, nullptr, 0);
  for (int i = 0; i < 3; ++i)
    if (kSignals[i] == sig) sigaction(sig, &g_previous[i], nullptr);
  errno = saved;
  raise(sig);
}

void install_handlers() {
  std::lock_guard<std::mutex> lock(g_install_mutex);
  if (g_running++ > 0) return;
  struct sigaction a {};
  a.sa_handler = on_signal;
  sigemptyset(&a.sa_mask);
  for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &a, &g_previous[i]);
}

void restore_handlers() {
  std::lock_guard<std::mutex> lock(g_install_mutex);
  if (--g_running > 0) return;
  for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &g_previous[i], nullptr);
}

// In the keeper (after fork: only system calls, no allocation).
volatile sig_atomic_t g_keeper_stop = 0, g_keeper_alarm = 0;
void keeper_on_term(int) { g_keeper_stop = 1; }
void keeper_on_alarm(int) { g_keeper_alarm = 1; }

// Kills every child of the keeper: its program's group and the processes re-parented to it
// (/proc/self/task/PID/children).
void kill_children(pid_t program) {
  kill(-program, SIGKILL);
  char path[64] = "/proc/self/task/";
  {
    char digits[24];
    int n = 0;
    for (pid_t p = getpid(); p > 0; p /= 10) digits[n++] = char('0' + p % 10);
    std::size_t at = std::strlen(path);
    while (n > 0) path[at++] = digits[--n];
    std::memcpy(path + at, "/children", 10);
  }
  const int fd = open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  char buf[4096];
  const ssize_t got = read(fd, buf, sizeof buf - 1);
  close(fd);
  if (got <= 0) return;
  pid_t p = 0;
  for (ssize_t i = 0; i <= got; ++i) {
    if (i < got && buf[i] >= '0' && buf[i] <= '9') {
      p = p * 10 + (buf[i] - '0');
    } else {
      if (p > 0) kill(p, SIGKILL);
      p = 0;
    }
  }
}

int open_output(const char* path) {
  return path ? open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644) : open("/dev/null", O_WRONLY | O_CLOEXEC);
}

[[noreturn]] void keeper(char* const* argv, const char* cwd, const char* out, const char* err, bool same, const int* fds, int nfds) {
  setpgid(0, 0);
  prctl(PR_SET_CHILD_SUBREAPER, 1);
  prctl(PR_SET_PDEATHSIG, SIGTERM);  // isu killed outright: end everything all the same
  struct sigaction a {};
  sigemptyset(&a.sa_mask);
  a.sa_handler = keeper_on_term;  // no SA_RESTART: waitpid returns EINTR
  for (int s : kSignals) sigaction(s, &a, nullptr);
  a.sa_handler = keeper_on_alarm;
  sigaction(SIGALRM, &a, nullptr);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  const pid_t program = fork();
  if (program == 0) {
    setpgid(0, 0);
    for (int s : kSignals) signal(s, SIG_DFL);
    signal(SIGALRM, SIG_DFL);
    signal(SIGPIPE, SIG_DFL);
    const int in = open("/dev/null", O_RDONLY);
    const int o = open_output(out);
    const int e = same ? o : open_output(err);
    if (in < 0 || o < 0 || e < 0 || (cwd && chdir(cwd) != 0)) _exit(127);
    // Ours first out of the way (above 100), so that no dup2 lands on a source not yet moved.
    int moved[8];
    for (int i = 0; i < nfds && i < 8; ++i) moved[i] = fcntl(fds[2 * i + 1], F_DUPFD_CLOEXEC, 100);
    dup2(in, 0);
    dup2(o, 1);
    dup2(e, 2);
    for (int i = 0; i < nfds && i < 8; ++i)
      if (moved[i] < 0 || dup2(moved[i], fds[2 * i]) < 0) _exit(127);
    execvp(argv[0], argv);
    _exit(127);
  }
  if (program < 0) _exit(127);
  // The keeper holds none of the program's pipes: their other ends see it end.
  for (int i = 0; i < nfds; ++i) close(fds[2 * i + 1]);
  int status = 127 << 8;
  bool program_ended = false;
  for (;;) {
    if (g_keeper_stop || g_keeper_alarm) {
      kill_children(program);
      g_keeper_alarm = 0;
      if (program_ended) alarm(1);
    }
    int st = 0;
    const pid_t r = waitpid(-1, &st, 0);
    if (r < 0 && errno == ECHILD) break;
    if (r == program) {
      status = st;
      program_ended = true;
      alarm(3);  // what it left behind has 3 s to end by itself
    }
  }
  if (WIFEXITED(status)) _exit(WEXITSTATUS(status));
  _exit(WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 127);
}

}  // namespace

ChildProcess::ChildProcess(const ChildRun& run) {
  if (run.argv.empty()) throw std::invalid_argument("ChildProcess: no program");
  if (run.fds.size() > 8) throw std::invalid_argument("ChildProcess: at most 8 more descriptors");
  // Everything the keeper needs is prepared before fork: it allocates nothing.
  std::vector<char*> argv;
  for (const auto& a : run.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const char* cwd = run.cwd.empty() ? nullptr : run.cwd.c_str();
  const char* out = run.stdout_path.empty() ? nullptr : run.stdout_path.c_str();
  const char* err = run.stderr_path.empty() ? nullptr : run.stderr_path.c_str();
  const bool same = out && err && run.stdout_path == run.stderr_path;
  std::vector<int> fds;
  for (const auto& [theirs, ours] : run.fds) fds.insert(fds.end(), {theirs, ours});

  install_handlers();
  // The signals are blocked while the keeper is made and entered in its slot, so that the
  // handler never misses one.
  sigset_t block, old;
  sigemptyset(&block);
  for (int sig : kSignals) sigaddset(&block, sig);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  const pid_t k = fork();
  if (k == 0) keeper(argv.data(), cwd, out, err, same, fds.data(), int(run.fds.size()));
  if (k > 0)
    for (int i = 0; i < kSlots && slot_ < 0; ++i) {
      pid_t expected = 0;
      if (g_keepers[i].compare_exchange_strong(expected, k)) slot_ = i;
    }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (k < 0) {
    restore_handlers();
    throw std::runtime_error(std::string("cannot start ") + run.argv[0] + ": " + std::strerror(errno));
  }
  keeper_ = k;
}

void ChildProcess::ended(int status) {
  if (slot_ >= 0) g_keepers[slot_].store(0);
  keeper_ = -1;
  restore_handlers();
  status_ = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 127;
}

int ChildProcess::wait() {
  if (keeper_ < 0) return status_;
  int status = 127 << 8;
  while (waitpid(keeper_, &status, 0) < 0 && errno == EINTR) {
  }
  ended(status);
  return status_;
}

bool ChildProcess::wait_for(double seconds) {
  if (keeper_ < 0) return true;
  for (double waited = 0.0;; waited += 0.01) {
    int status = 0;
    const pid_t r = waitpid(keeper_, &status, WNOHANG);
    if (r == keeper_) {
      ended(status);
      return true;
    }
    if (waited >= seconds) return false;
    usleep(10000);
  }
}

void ChildProcess::terminate() {
  if (keeper_ > 0) kill(keeper_, SIGTERM);
}

ChildProcess::~ChildProcess() {
  if (keeper_ < 0) return;
  terminate();
  wait();
}

int run_child(const ChildRun& run) { return ChildProcess(run).wait(); }

std::string log_tail(const std::string& path, const std::string& program) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(excerpt(line));
  std::string out;
  for (std::size_t i = lines.size() > 3 ? lines.size() - 3 : 0; i < lines.size(); ++i) out += (out.empty() ? "" : " | ") + lines[i];
  return out.empty() ? "(" + program + " wrote nothing to its log)" : out;
}

}  // namespace isu
