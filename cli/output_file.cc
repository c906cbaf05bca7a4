#include "cli/output_file.h"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <random>

#include "models/input_error.h"

namespace isu {
namespace fs = std::filesystem;
namespace {

constexpr const char* kAllowed =
    "allowed: a file in an existing, writable folder, a character device, a FIFO, a socket, a link to one of them, or - "
    "for standard output";

constexpr const char* kAllowedFolder = "allowed: a writable folder, or a new folder inside one";

enum class Kind { kStandardOutput, kNewFile, kRegularFile, kStream };

struct Resolved {
  Kind kind = Kind::kNewFile;
  fs::path target;  // after following every symbolic link
  struct stat st {};
};

// Built by appending: GCC 12 warns falsely (-Wrestrict) on "\"" + std::string&&.
std::string quoted(const std::string& path) {
  std::string q(1, '"');
  q += excerpt(path);
  q += '"';
  return q;
}

std::string field_of(const std::string& option) { return option.empty() ? "output" : option; }

[[noreturn]] void refuse(const std::string& option, const std::string& path, const std::string& why) {
  throw InputError(field_of(option), quoted(path) + " " + why + "; " + kAllowed);
}

fs::path folder_of(const fs::path& p) { return p.has_parent_path() ? p.parent_path() : fs::path("."); }

// The folder must exist and take new files (the temporary file, then the rename).
void require_writable_folder(const fs::path& folder, const std::string& option, const std::string& path) {
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0)
    refuse(option, path, "cannot be written: its folder " + quoted(folder.string()) + " does not exist");
  if (!S_ISDIR(st.st_mode)) refuse(option, path, "cannot be written: " + quoted(folder.string()) + " is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    refuse(option, path, "cannot be written: its folder " + quoted(folder.string()) + " is not writable");
}

// Follows symbolic links (at most 40, as the kernel does) to the path that will be written, and
// says what it is.
Resolved resolve(const std::string& path, const std::string& option) {
  Resolved r;
  if (path == "-") {
    r.kind = Kind::kStandardOutput;
    return r;
  }
  if (path.empty()) throw InputError(field_of(option), "an empty path; " + std::string(kAllowed));
  // A device, FIFO or socket is opened by the path as given: the kernel follows the links, the
  // /proc "magic" ones too (/dev/stdout -> /proc/self/fd/1 -> "pipe:[N]", which names no file).
  if (::stat(path.c_str(), &r.st) == 0 && (S_ISCHR(r.st.st_mode) || S_ISFIFO(r.st.st_mode) || S_ISSOCK(r.st.st_mode))) {
    r.kind = Kind::kStream;
    r.target = path;
    if (::access(path.c_str(), W_OK) != 0) refuse(option, path, "is not writable");
    return r;
  }
  // A file is replaced by renaming over it, so the links are followed here, to the name to rename over.
  fs::path p(path);
  for (int depth = 0;; ++depth) {
    if (::lstat(p.c_str(), &r.st) != 0) {
      if (errno != ENOENT) refuse(option, path, std::string("cannot be examined: ") + std::strerror(errno));
      r.kind = Kind::kNewFile;
      r.target = p;
      require_writable_folder(folder_of(p), option, path);
      return r;
    }
    if (!S_ISLNK(r.st.st_mode)) break;
    if (depth == 40) refuse(option, path, "is a chain of more than 40 symbolic links");
    std::error_code ec;
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) refuse(option, path, "is a symbolic link that cannot be read: " + ec.message());
    p = next.is_absolute() ? next : folder_of(p) / next;
  }
  r.target = p;
  const mode_t m = r.st.st_mode;
  if (S_ISDIR(m)) refuse(option, path, "is a folder");
  if (S_ISBLK(m)) refuse(option, path, "is a block device");
  if (S_ISREG(m)) {
    r.kind = Kind::kRegularFile;
    if (::access(p.c_str(), W_OK) != 0) refuse(option, path, "is not writable");
    require_writable_folder(folder_of(p), option, path);
    return r;
  }
  refuse(option, path, "is neither a file, a character device, a FIFO nor a socket");
}

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
  throw OutputError("cannot write " + quoted(path) + ": " + what + ": " + std::strerror(error));
}

// Writes all of `contents` to `fd`, through short writes and interrupted calls.
void write_all(int fd, std::string_view contents, const std::string& path) {
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      fail(path, "write failed", error);
    }
    done += std::size_t(n);
  }
}

void close_checked(int fd, const std::string& path) {
  if (::close(fd) != 0 && errno != EINTR) fail(path, "close failed", errno);
}

// --- The temporary file of the write in progress, for the signal handler. ---
char g_temporary[4096];
std::atomic<bool> g_has_temporary{false};

void forget_temporary() { g_has_temporary.store(false); }

void remember_temporary(const fs::path& tmp) {
  const std::string s = tmp.string();
  if (s.size() >= sizeof g_temporary) return;  // too long to keep: the handler leaves it
  std::memcpy(g_temporary, s.c_str(), s.size() + 1);
  g_has_temporary.store(true);
}

extern "C" void remove_temporary_and_reraise(int sig) {
  if (g_has_temporary.load()) ::unlink(g_temporary);  // async-signal-safe
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void write_regular(const Resolved& r, std::string_view contents, const std::string& path) {
  std::random_device rd;
  fs::path tmp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    tmp = folder_of(r.target) / (r.target.filename().string() + ".tmp." + std::to_string(rd()));
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt == 10)) fail(path, "cannot create the temporary file " + quoted(tmp.string()), errno);
  }
  remember_temporary(tmp);
  auto discard = [&] {
    ::unlink(tmp.c_str());
    forget_temporary();
  };
  try {
    // A replaced file keeps its permission bits; a new one gets the umask's, as the shell gives.
    if (r.kind == Kind::kRegularFile && ::fchmod(fd, r.st.st_mode & 07777) != 0) fail(path, "cannot set permissions", errno);
    write_all(fd, contents, path);
    close_checked(fd, path);
  } catch (...) {
    discard();
    throw;
  }
  if (::rename(tmp.c_str(), r.target.c_str()) != 0) {
    const int error = errno;
    discard();
    fail(path, "cannot rename " + quoted(tmp.string()) + " over it", error);
  }
  forget_temporary();
}

int open_socket(const fs::path& target, const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string s = target.string();
  if (s.size() >= sizeof addr.sun_path) throw OutputError("cannot write " + quoted(path) + ": the socket's path is too long");
  std::memcpy(addr.sun_path, s.c_str(), s.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) fail(path, "cannot create a socket", errno);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int error = errno;
    ::close(fd);
    fail(path, "cannot connect to the socket", error);
  }
  return fd;
}

void write_stream(const Resolved& r, std::string_view contents, const std::string& path) {
  int fd = -1;
  if (S_ISSOCK(r.st.st_mode)) {
    fd = open_socket(r.target, path);
  } else {
    // No O_CREAT, no O_TRUNC: a device or FIFO is written as it is. Opening a FIFO waits for its reader.
    do fd = ::open(r.target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    while (fd < 0 && errno == EINTR);
    if (fd < 0) fail(path, "cannot open", errno);
  }
  write_all(fd, contents, path);
  close_checked(fd, path);
}

}  // namespace

void check_output_path(const std::string& path, const std::string& option) { resolve(path, option); }

void check_output_directory(const std::string& path, const std::string& option) {
  if (path.empty()) throw InputError(field_of(option), "an empty path; " + std::string(kAllowedFolder));
  fs::path p(path);
  std::error_code ec;
  const auto status = fs::status(p, ec);  // follows links
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      throw InputError(field_of(option), quoted(path) + " is not a folder; " + kAllowedFolder);
    if (::access(p.c_str(), W_OK | X_OK) != 0)
      throw InputError(field_of(option), quoted(path) + " is a folder that is not writable; " + kAllowedFolder);
    return;
  }
  // A new folder: its nearest existing ancestor must be a writable folder.
  fs::path ancestor = fs::absolute(p, ec).parent_path();
  while (!ancestor.empty() && !fs::exists(fs::status(ancestor, ec)) && ancestor != ancestor.root_path()) ancestor = ancestor.parent_path();
  if (!fs::is_directory(fs::status(ancestor, ec)))
    throw InputError(field_of(option), quoted(path) + " cannot be created: " + quoted(ancestor.string()) + " is not a folder; " + kAllowedFolder);
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0)
    throw InputError(field_of(option), quoted(path) + " cannot be created: " + quoted(ancestor.string()) + " is not writable; " + kAllowedFolder);
}

void write_output(const std::string& path, std::string_view contents, const std::string& option) {
  const Resolved r = resolve(path, option);
  switch (r.kind) {
    case Kind::kStandardOutput:
      std::cout.flush();
      if (std::fwrite(contents.data(), 1, contents.size(), stdout) != contents.size() || std::fflush(stdout) != 0)
        fail("standard output", "write failed", errno);
      return;
    case Kind::kNewFile:
    case Kind::kRegularFile:
      write_regular(r, contents, path);
      return;
    case Kind::kStream:
      write_stream(r, contents, path);
      return;
  }
}

void flush_standard_output() {
  errno = 0;
  std::cout.flush();  // synchronised with stdio: this is where a buffered write fails
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  if (!flushed || std::ferror(stdout) || !std::cout) {
    std::clearerr(stdout);
    throw OutputError(std::string("cannot write standard output: ") +
                      (error ? std::strerror(error) : "an earlier write failed"));
  }
}

void install_output_signal_cleanup() {
  std::signal(SIGINT, remove_temporary_and_reraise);
  std::signal(SIGTERM, remove_temporary_and_reraise);
  // A closed pipe is an error to report (EPIPE), not a silent death by SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
}

}  // namespace isu
