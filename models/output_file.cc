#include "models/output_file.h"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <random>

#include "models/input_error.h"
#include "models/units.h"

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

// --- The temporary files of the writes in progress, for the signal handler. ---
// A run stages all its outputs before renaming any (write_outputs), so there may be several.
constexpr int kMaxTemporaries = 16;
char g_temporary[kMaxTemporaries][4096];
std::atomic<bool> g_has_temporary[kMaxTemporaries];

int remember_temporary(const fs::path& tmp) {
  const std::string s = tmp.string();
  if (s.size() >= sizeof g_temporary[0]) return -1;  // too long to keep: the handler leaves it
  for (int i = 0; i < kMaxTemporaries; ++i) {
    if (g_has_temporary[i].load()) continue;
    std::memcpy(g_temporary[i], s.c_str(), s.size() + 1);
    g_has_temporary[i].store(true);
    return i;
  }
  return -1;
}

void forget_temporary(int slot) {
  if (slot >= 0) g_has_temporary[slot].store(false);
}

extern "C" void remove_temporary_and_reraise(int sig) {
  for (int i = 0; i < kMaxTemporaries; ++i)
    if (g_has_temporary[i].load()) ::unlink(g_temporary[i]);  // async-signal-safe
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// A reader that stopped reading standard output (head, a pager): the process ends quietly as the
// standard tools do, by SIGPIPE's default action (status 141 in a shell), its temporary files removed.
[[noreturn]] void end_by_closed_pipe() {
  remove_temporary_and_reraise(SIGPIPE);
  std::_Exit(128 + SIGPIPE);
}

// A complete temporary file beside its target, not yet renamed over it.
struct Staged {
  fs::path tmp, target;
  std::string path;
  int slot = -1;
};

void discard(const Staged& s) {
  ::unlink(s.tmp.c_str());
  forget_temporary(s.slot);
}

Staged stage_regular(const Resolved& r, std::string_view contents, const std::string& path) {
  std::random_device rd;
  Staged s{{}, r.target, path, -1};
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    // A short hidden name of its own (".isu-89abcdef.tmp"), not the target's name and more: a target
    // name near the file system's limit (255 bytes) must still get a temporary beside it.
    char name[32];
    std::snprintf(name, sizeof name, ".isu-%08x.tmp", unsigned(rd()));
    s.tmp = folder_of(r.target) / name;
    fd = ::open(s.tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt == 10)) fail(path, "cannot create the temporary file " + quoted(s.tmp.string()), errno);
  }
  s.slot = remember_temporary(s.tmp);
  try {
    // A replaced file keeps its permission bits; a new one gets the umask's, as the shell gives.
    if (r.kind == Kind::kRegularFile && ::fchmod(fd, r.st.st_mode & 07777) != 0) fail(path, "cannot set permissions", errno);
    write_all(fd, contents, path);
    close_checked(fd, path);
  } catch (...) {
    discard(s);
    throw;
  }
  return s;
}

void commit(const Staged& s) {
  if (::rename(s.tmp.c_str(), s.target.c_str()) != 0) {
    const int error = errno;
    discard(s);
    fail(s.path, "cannot rename " + quoted(s.tmp.string()) + " over it", error);
  }
  forget_temporary(s.slot);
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
  // Every name within the file system's limit (255 bytes), as the folder and its staging need.
  for (const auto& part : p)
    if (part.string().size() > 255)
      throw InputError(field_of(option), quoted(path) + " has a name of " + std::to_string(part.string().size()) + " bytes; " + kAllowedFolder +
                                             " (names of at most 255 bytes)");
  std::error_code ec;
  const auto status = fs::status(p, ec);  // follows links
  const auto missing = [](const std::error_code& e) { return e == std::errc::no_such_file_or_directory || e == std::errc::not_a_directory; };
  if (ec && !missing(ec)) throw InputError(field_of(option), quoted(path) + " cannot be used: " + ec.message() + "; " + kAllowedFolder);
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      throw InputError(field_of(option), quoted(path) + " is not a folder; " + kAllowedFolder);
    if (::access(p.c_str(), W_OK | X_OK) != 0)
      throw InputError(field_of(option), quoted(path) + " is a folder that is not writable; " + kAllowedFolder);
    return;
  }
  // A new folder: its nearest existing ancestor must be a writable folder.
  fs::path ancestor = fs::absolute(p, ec).parent_path();
  while (!ancestor.empty() && !fs::exists(fs::status(ancestor, ec)) && ancestor != ancestor.root_path()) {
    if (ec && !missing(ec))
      throw InputError(field_of(option), quoted(path) + " cannot be created: " + quoted(ancestor.string()) + ": " + ec.message() + "; " +
                                             kAllowedFolder);
    ancestor = ancestor.parent_path();
  }
  if (!fs::is_directory(fs::status(ancestor, ec)))
    throw InputError(field_of(option), quoted(path) + " cannot be created: " + quoted(ancestor.string()) + " is not a folder; " + kAllowedFolder);
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0)
    throw InputError(field_of(option), quoted(path) + " cannot be created: " + quoted(ancestor.string()) + " is not writable; " + kAllowedFolder);
}

void write_output(const std::string& path, std::string_view contents, const std::string& option) {
  write_output(path, std::string(contents), option);
}

void write_output(const std::string& path, std::string&& contents, const std::string& option) {
  std::vector<OutputItem> items;
  items.push_back({path, std::move(contents), option});
  write_outputs(items);
}

void write_outputs(const std::vector<OutputItem>& items) {
  std::vector<Resolved> resolved;
  for (const auto& item : items) resolved.push_back(resolve(item.path, item.option));
  // Every file first, complete, beside its target; then the streams; then the renames. A failure
  // before the renames leaves every target as it was.
  std::vector<Staged> staged;
  try {
    for (std::size_t i = 0; i < items.size(); ++i)
      if (resolved[i].kind == Kind::kNewFile || resolved[i].kind == Kind::kRegularFile)
        staged.push_back(stage_regular(resolved[i], items[i].contents, items[i].path));
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (resolved[i].kind == Kind::kStream) write_stream(resolved[i], items[i].contents, items[i].path);
      if (resolved[i].kind == Kind::kStandardOutput) {
        std::cout.flush();
        const auto& c = items[i].contents;
        if (std::fwrite(c.data(), 1, c.size(), stdout) != c.size() || std::fflush(stdout) != 0) {
          if (errno == EPIPE) end_by_closed_pipe();
          fail("standard output", "write failed", errno);
        }
      }
    }
  } catch (...) {
    for (const auto& st : staged) discard(st);
    throw;
  }
  for (std::size_t i = 0; i < staged.size(); ++i) {
    try {
      commit(staged[i]);
    } catch (...) {
      for (std::size_t k = i + 1; k < staged.size(); ++k) discard(staged[k]);
      throw;
    }
  }
}

namespace {
// What a path names, as a key that is equal for two paths of the same thing: the device and inode
// of what exists (links followed), the absolute, normalised path of what does not yet.
std::string identity_of(const std::string& path) {
  if (path == "-") return "standard output";
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return "new " + (ec ? path : p.string());
}
}  // namespace

void check_distinct_paths(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  std::vector<std::string> ids;  // each path examined once
  for (const auto& o : outputs) ids.push_back(identity_of(o.path));
  std::vector<std::string> input_ids;
  for (const auto& in : inputs) input_ids.push_back(in.path.empty() ? std::string() : identity_of(in.path));
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const std::string& id = ids[i];
    for (std::size_t k = 0; k < i; ++k)
      if (ids[k] == id)
        throw InputError(field_of(outputs[i].option), quoted(outputs[i].path) + " is also the output of " + outputs[k].option +
                                                          " " + quoted(outputs[k].path) + "; allowed: a different path for each output");
    if (outputs[i].path == "-") continue;  // reading standard input is not a thing isu does
    for (std::size_t k = 0; k < inputs.size(); ++k)
      if (!input_ids[k].empty() && input_ids[k] == id)
        throw InputError(field_of(outputs[i].option), quoted(outputs[i].path) + " is the input of " + inputs[k].option + " " +
                                                          quoted(inputs[k].path) + " (it would be replaced); allowed: an output apart from every input");
  }
}


StagedFolder::StagedFolder(const std::string& target, const std::string& option, const std::string& marker) : option_(option) {
  check_output_directory(target, option);
  std::error_code ec;
  // A link to a folder: the folder it leads to is the one replaced; the link stays. "rep/" is "rep".
  fs::path named = fs::absolute(fs::path(target)).lexically_normal();
  if (named.filename().empty()) named = named.parent_path();
  target_ = fs::weakly_canonical(named, ec);
  if (ec) target_ = named;
  if (fs::is_directory(target_, ec) && !fs::is_empty(target_, ec)) {
    const bool earlier_report = fs::exists(target_ / marker, ec) ||
                                (fs::exists(target_ / "index.html", ec) && fs::exists(target_ / "budget.json", ec));
    if (!earlier_report)
      throw InputError(field_of(option), quoted(target) + " is a folder with other files in it, not an earlier isu report; "
                                         "allowed: a new folder, an empty one, or an earlier report (it is replaced whole)");
    const fs::path cwd = fs::current_path(ec);
    if (!ec && (cwd == target_ || cwd.string().rfind(target_.string() + "/", 0) == 0))
      throw InputError(field_of(option), quoted(target) + " is the current folder or holds it; allowed: a folder elsewhere");
  }
  const fs::path parent = target_.parent_path();
  // Missing parents are made (report --dir a/b/c/rep), as the docs promise.
  if (!fs::is_directory(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec) throw OutputError("cannot write " + quoted(target) + ": cannot create the folder " + quoted(parent.string()) + ": " + ec.message());
  }
  // A short staging name of its own (".isu-tmp.PID"), not the target's name and more: a name near the
  // file system's limit must still get one beside it.
  const std::string prefix = ".isu-tmp.";
  // Also the staging folders of isu before 0.4, ".NAME.isu-tmp.PID", that a killed run left.
  std::string legacy(1, '.');  // appended, not operator+ (GCC 12 warns falsely, -Wrestrict, on that)
  legacy.append(target_.filename().string()).append(".isu-tmp.");
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    const std::size_t at = name.rfind(prefix, 0) == 0 ? prefix.size() : name.rfind(legacy, 0) == 0 ? legacy.size() : std::string::npos;
    if (at == std::string::npos) continue;
    const auto pid = parse_decimal(name.substr(at));
    if (pid && *pid > 0 && ::kill(pid_t(*pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
  }
  temporary_ = parent / (prefix + std::to_string(::getpid()));
  fs::remove_all(temporary_, ec);
  if (!fs::create_directory(temporary_, ec))
    throw OutputError("cannot write " + quoted(target) + ": cannot create the folder " + quoted(temporary_.string()) + ": " + ec.message());
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(temporary_, ec);
}

void StagedFolder::commit() {
  std::error_code ec;
  fs::path old;
  if (fs::exists(fs::symlink_status(target_, ec))) {
    old = target_.parent_path() / (".isu-old." + std::to_string(::getpid()));
    fs::remove_all(old, ec);
    if (::rename(target_.c_str(), old.c_str()) != 0)
      fail(target_.string(), "cannot move the earlier folder aside to " + quoted(old.string()), errno);
  }
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) {
    const int error = errno;
    if (!old.empty()) ::rename(old.c_str(), target_.c_str());  // put the earlier one back
    fail(target_.string(), "cannot rename " + quoted(temporary_.string()) + " over it", error);
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

void flush_standard_output() {
  errno = 0;
  std::cout.flush();  // synchronised with stdio: this is where a buffered write fails
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  if (!flushed || std::ferror(stdout) || !std::cout) {
    std::clearerr(stdout);
    // A reader that stopped reading (head, a pager): end quietly as the standard tools do, by the
    // default action of SIGPIPE (status 141 in a shell). Any temporary file is removed first.
    if (error == EPIPE) end_by_closed_pipe();
    throw OutputError(std::string("cannot write standard output: ") +
                      (error ? std::strerror(error) : "an earlier write failed"));
  }
}

void install_output_signal_cleanup() {
  std::signal(SIGINT, remove_temporary_and_reraise);
  std::signal(SIGTERM, remove_temporary_and_reraise);
  // A closed pipe is an error to report (EPIPE), not a silent death by SIGPIPE; a file size limit
  // (ulimit -f) likewise EFBIG, reported with exit 5 and the temporary file removed, not SIGXFSZ.
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);
  std::signal(SIGHUP, remove_temporary_and_reraise);
  std::signal(SIGQUIT, remove_temporary_and_reraise);
}

}  // namespace isu
