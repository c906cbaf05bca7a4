#pragma once
// The programs isu starts (gnuplot, headless Chromium) end before isu goes on, whatever they
// started themselves. Each runs under a keeper: a child of isu that is its own process group and
// a child subreaper (prctl PR_SET_CHILD_SUBREAPER), so that every process the program leaves
// behind (Chromium's crash handler double-forks into a session of its own) is re-parented to the
// keeper, which waits for all of them and kills what is still running 3 s after the program
// itself ended. A SIGINT, SIGTERM or SIGHUP to isu while a program runs makes the keepers kill
// everything they hold and waits for them; then the signal takes its course.
#include <string>
#include <vector>

namespace isu {

struct ChildRun {
  std::vector<std::string> argv;  // argv[0] is looked up on PATH (a name with a '/' is taken as a path)
  std::string cwd;                // where it runs; empty: isu's own folder
  // Files for its standard output and error (created or truncated; the same path for both shares
  // one file); empty: discarded. Its standard input is empty.
  std::string stdout_path, stderr_path;
  // More descriptors for the program: {its number, ours}. Ours is dup2'd onto its number in the
  // program (headless Chromium's --remote-debugging-pipe reads 3 and writes 4).
  std::vector<std::pair<int, int>> fds{};
};

// A program running under its keeper.
class ChildProcess {
 public:
  explicit ChildProcess(const ChildRun& run);  // std::runtime_error when no process can be made
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  // Ends the program and everything it started, if wait() has not been called.
  ~ChildProcess();
  // The program's exit status (0..255), 128 + N when signal N ended it, 127 when it could not be
  // started. Returns only when the program and everything it started have ended.
  int wait();
  // wait() when the program and what it started end within `seconds`; false (still running) else.
  bool wait_for(double seconds);
  // Asks the keeper to kill the program and everything it started (wait() then returns).
  void terminate();

 private:
  void ended(int status);  // the keeper's wait status: frees its slot, keeps the program's status
  int keeper_ = -1, slot_ = -1, status_ = -1;
};

// ChildProcess(run).wait().
int run_child(const ChildRun& run);

// The last three non-empty lines of a program's log, joined by " | " (each as excerpt() shows it: control bytes escaped, long lines cut), for a
// message: "(PROGRAM wrote nothing to its log)" when there are none.
std::string log_tail(const std::string& path, const std::string& program);

}  // namespace isu
