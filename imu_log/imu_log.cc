#include "imu_log/imu_log.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <exception>
#include <memory>
#include <thread>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr std::size_t kMiB = std::size_t(1) << 20;
// Nanosecond clocks since 1970 (robot logs) read 1.7e18; 1e19 is beyond any sensor or clock.
constexpr double kMaxLogValue = 1e19;

// The whole file, refused beyond the log limit or when it cannot be read. Read, never mapped: a
// logger still writing, rotating or truncating its file must give a shorter text, not SIGBUS on a
// page that no longer exists. A regular file is read into one buffer of its size (not zeroed
// first); anything else (a FIFO, a pipe) in chunks. A FIFO is opened without waiting for a writer
// and given kFifoWriterWaitMs for one to send something: a named pipe nothing writes would
// otherwise hold isu for ever.
constexpr int kFifoWriterWaitMs = 10000;
class FileText {
 public:
  FileText(const std::string& path, const std::string& field) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) throw_cannot_open(field, path, errno);
    struct Closer {
      int fd;
      ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) throw InputError(field, "\"" + excerpt(path) + "\" is a folder; allowed: a log file");
    if (S_ISFIFO(st.st_mode)) {
      pollfd p{fd, POLLIN, 0};
      int ready;
      do ready = ::poll(&p, 1, kFifoWriterWaitMs);
      while (ready < 0 && errno == EINTR);
      if (ready == 0)
        throw InputError(field, "\"" + excerpt(path) + "\" is a FIFO that nothing wrote to in " + std::to_string(kFifoWriterWaitMs / 1000) +
                                    " s; allowed: a log file, or a pipe or FIFO a program is writing");
    }
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);  // from here on, read as it comes
    const std::size_t limit = max_log_bytes();
    const auto too_large = [&] {
      return InputError(field, "file \"" + excerpt(path) + "\" is larger than " + std::to_string(limit / kMiB) +
                                   " MiB; allowed: at most that (set ISU_MAX_LOG_MB for a larger log)");
    };
    const auto read_error = [&] {
      return InputError(field, "cannot read file \"" + excerpt(path) + "\": " + std::strerror(errno));
    };
    if (S_ISREG(st.st_mode)) {
      if (std::size_t(st.st_size) > limit) throw too_large();
      const std::size_t capacity = std::size_t(st.st_size);
      if (capacity == 0) return;
      buffer_.reset(new char[capacity]);
      ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
      // Up to the size fstat gave: a file that grows meanwhile is read as it was then, one that
      // shrinks as far as it still goes.
      while (size_ < capacity) {
        const ssize_t n = ::read(fd, buffer_.get() + size_, capacity - size_);
        if (n < 0) {
          if (errno == EINTR) continue;
          throw read_error();
        }
        if (n == 0) break;
        size_ += std::size_t(n);
      }
      data_ = buffer_.get();
      return;
    }
    char chunk[1 << 16];
    for (;;) {
      const ssize_t n = ::read(fd, chunk, sizeof chunk);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw read_error();
      }
      if (n == 0) break;
      if (owned_.size() + std::size_t(n) > limit) throw too_large();
      owned_.append(chunk, std::size_t(n));
    }
    data_ = owned_.data();
    size_ = owned_.size();
  }
  FileText(const FileText&) = delete;
  FileText& operator=(const FileText&) = delete;
  std::string_view view() const { return {data_ ? data_ : "", size_}; }

 private:
  std::string owned_;
  std::unique_ptr<char[]> buffer_;
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

// Field separators: blanks, commas, semicolons (a table: this is the innermost loop of reading).
constexpr std::array<bool, 256> kSeparator = [] {
  std::array<bool, 256> t{};
  for (const unsigned char c : {' ', '\t', ',', ';', '\r'}) t[c] = true;
  return t;
}();
inline bool is_separator(char c) { return kSeparator[static_cast<unsigned char>(c)]; }

// A strict decimal: digits, sign, point, exponent; not inf, nan or hexadecimal.
bool parse_field(const char* b, const char* e, double& v) {
  if (b == e) return false;
  const char c = *b;
  if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.')) return false;
  if (c == '+') {
    ++b;  // "+1.5", never "+-1.5" (from_chars would read the minus)
    if (b == e || !(std::isdigit(static_cast<unsigned char>(*b)) || *b == '.')) return false;
  }
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(v);
}

// The rows of one text: each a vector of `expected` numbers (after the header, if any). `names`
// receives the header's names.
struct Table {
  std::vector<double> values;  // row-major
  std::size_t columns = 0;
  std::vector<std::size_t> line_of_row;
  std::vector<std::string> header;
};

// Lines [begin, end) of a text, the first numbered first_line; only the text's first chunk may hold
// the header.
void parse_chunk(const char* begin, const char* end, std::size_t first_line, bool may_have_header, const std::string& path,
                 std::size_t expected, Table& t) {
  t.columns = expected;
  // One allocation: a value per field of every line.
  const std::size_t lines = std::size_t(std::count(begin, end, '\n')) + 1;
  t.values.reserve(lines * expected);
  t.line_of_row.reserve(lines);
  const char* p = begin;
  std::size_t line = first_line - 1;
  while (p < end) {
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p)));
    if (!eol) eol = end;
    const char* q = p;
    p = eol + 1;
    while (q < eol && is_separator(*q)) ++q;
    if (q == eol || *q == '#') continue;  // blank or comment
    const auto where = [&] { return excerpt(path) + ": line " + std::to_string(line); };
    double v = 0.0;
    if (may_have_header && t.line_of_row.empty() && t.header.empty()) {
      const char* f = q;
      while (f < eol && !is_separator(*f)) ++f;
      if (!parse_field(q, f, v)) {  // a header naming the columns
        for (const char* h = q; h < eol;) {
          const char* hs = h;
          while (h < eol && !is_separator(*h)) ++h;
          t.header.emplace_back(hs, h);
          while (h < eol && is_separator(*h)) ++h;
        }
        if (t.header.size() != expected)
          throw InputError(where(), "the header names " + std::to_string(t.header.size()) + " columns; allowed: " + std::to_string(expected) +
                                        " (time and the channels)");
        continue;
      }
    }
    // The fields parsed where they lie, straight into the table.
    std::size_t count = 0;
    while (q < eol) {
      const char* fs = q;
      while (q < eol && !is_separator(*q)) ++q;
      if (!parse_field(fs, q, v))
        throw InputError(where(), "\"" + excerpt(std::string(fs, q)) + "\" is not a decimal number; allowed: numbers such as 0.01, -3.2e4");
      // Beyond any sensor's output or clock (and where the moving variance would overflow).
      if (std::abs(v) > kMaxLogValue)
        throw InputError(where(), "\"" + excerpt(std::string(fs, q)) + "\" is out of range; allowed: magnitudes up to 1e19");
      if (++count <= expected) t.values.push_back(v);
      while (q < eol && is_separator(*q)) ++q;
    }
    if (count != expected)
      throw InputError(where(), std::to_string(count) + " fields; allowed: " + std::to_string(expected) + " (time and the channels)");
    t.line_of_row.push_back(line);
  }
}

// The text in chunks at line ends, parsed on as many threads as the machine has (up to 8, a chunk of
// at least 4 MiB each), joined in order; an error is the first chunk's that has one.
Table parse_table(std::string_view text, const std::string& path, std::size_t expected) {
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t chunks = std::max<std::size_t>(1, std::min<std::size_t>({hw, 8, text.size() / (std::size_t(4) << 20)}));
  std::vector<const char*> cut = {text.data()};
  for (std::size_t c = 1; c < chunks; ++c) {
    const char* at = text.data() + c * text.size() / chunks;
    const char* nl = static_cast<const char*>(std::memchr(at, '\n', std::size_t(text.data() + text.size() - at)));
    cut.push_back(nl ? std::max(cut.back(), nl + 1) : text.data() + text.size());
  }
  cut.push_back(text.data() + text.size());
  std::vector<std::size_t> first_line(chunks, 1);
  for (std::size_t c = 1; c < chunks; ++c) first_line[c] = first_line[c - 1] + std::size_t(std::count(cut[c - 1], cut[c], '\n'));
  std::vector<Table> parts(chunks);
  std::vector<std::exception_ptr> errors(chunks);
  const auto work = [&](std::size_t c) {
    try {
      parse_chunk(cut[c], cut[c + 1], first_line[c], c == 0, path, expected, parts[c]);
    } catch (...) {
      errors[c] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t c = 1; c < chunks; ++c) threads.emplace_back(work, c);
  work(0);
  for (auto& th : threads) th.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  Table t = std::move(parts[0]);
  for (std::size_t c = 1; c < chunks; ++c) {
    t.values.insert(t.values.end(), parts[c].values.begin(), parts[c].values.end());
    t.line_of_row.insert(t.line_of_row.end(), parts[c].line_of_row.begin(), parts[c].line_of_row.end());
  }
  if (t.line_of_row.size() < 2)
    throw InputError(excerpt(path), std::to_string(t.line_of_row.size()) + " samples; allowed: a log of at least 2 samples");
  return t;
}

// Column positions of t and three (or six) channels: from the format, the header, or the default order.
std::vector<int> column_map(const LogFormat& f, const Table& t, const std::vector<std::string>& wanted, const std::string& path) {
  std::vector<std::string> names = !f.columns.empty() && wanted.size() == 7 ? f.columns : t.header;
  std::vector<int> pos(wanted.size(), -1);
  if (names.empty()) {
    for (std::size_t i = 0; i < wanted.size(); ++i) pos[i] = int(i);
    return pos;
  }
  // Header names: accept common spellings (time, timestamp; gx, gyro_x, wx; ax, acc_x, accel_x; x, y, z).
  auto canonical = [](std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (s == "time" || s == "timestamp" || s == "t_s" || s == "time_s" || s == "t") return std::string("t");
    for (const char* pre : {"gyro_", "gyr_", "gyro", "w", "omega_"})
      for (const char axis : {'x', 'y', 'z'})
        if (s == std::string(pre) + axis) return std::string("g") + axis;
    for (const char* pre : {"acc_", "accel_", "acc", "accel", "a"})
      for (const char axis : {'x', 'y', 'z'})
        if (s == std::string(pre) + axis) return std::string("a") + axis;
    return s;
  };
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string n = canonical(names[c]);
    if (n == "-") continue;
    for (std::size_t i = 0; i < wanted.size(); ++i)
      if (n == wanted[i] || (wanted.size() == 4 && n.size() == 2 && n[1] == wanted[i][0] && i > 0)) pos[i] = int(c);
  }
  for (std::size_t i = 0; i < wanted.size(); ++i)
    if (pos[i] < 0)
      throw InputError(excerpt(path), "no column \"" + wanted[i] + "\" among the column names; allowed: a header or --log-format columns "
                                                                  "naming t and every channel (t gx gy gz ax ay az)");
  return pos;
}

void fill(const Table& t, const std::vector<int>& pos, const std::string& path, const LogFormat& f, bool gyro_part, bool accel_part,
          ImuLog& log, bool set_time) {
  const std::size_t n = t.line_of_row.size();
  if (set_time) {
    log.t_s.resize(n);
    for (std::size_t r = 0; r < n; ++r) {
      log.t_s[r] = t.values[r * t.columns + std::size_t(pos[0])] * f.time_unit_s;
      if (r > 0 && !(log.t_s[r] > log.t_s[r - 1]))
        throw InputError(excerpt(path) + ": line " + std::to_string(t.line_of_row[r]),
                         "time " + format_number(log.t_s[r]) + " s does not increase (the row before: " + format_number(log.t_s[r - 1]) +
                             " s); allowed: strictly increasing times");
    }
  }
  const auto channels = [&](const ChannelFormat& cf, int first, Eigen::Matrix<double, Eigen::Dynamic, 3>& out) {
    out.resize(Eigen::Index(n), 3);
    for (std::size_t r = 0; r < n; ++r)
      for (int k = 0; k < 3; ++k) {
        double v = t.values[r * t.columns + std::size_t(pos[std::size_t(first + k)])];
        if (!cf.counts) v *= cf.unit_si;
        if (cf.kind == ChannelKind::kIncrement) {
          // An increment over the interval that ends at this sample; the first sample takes the next interval.
          const double dt = r > 0 ? log.t_s[r] - log.t_s[r - 1] : log.t_s[1] - log.t_s[0];
          v /= dt;
        }
        out(Eigen::Index(r), k) = v;
      }
  };
  if (gyro_part) channels(f.gyro, 1, log.gyro);
  if (accel_part) channels(f.accel, gyro_part ? 4 : 1, log.accel);
}

std::string unit_label(const ChannelFormat& c, bool gyro) {
  if (c.counts) return c.kind == ChannelKind::kIncrement ? "counts/s" : "counts";
  return gyro ? "rad/s" : "m/s^2";
}

}  // namespace

LogFormat::LogFormat() { gyro.unit_text = "rad/s"; }

std::size_t max_log_bytes() {
  const char* env = std::getenv("ISU_MAX_LOG_MB");
  if (env == nullptr || *env == '\0') return std::size_t(2048) * kMiB;
  const auto mb = parse_decimal(env);
  if (!mb || *mb < 1 || *mb > 65536 || *mb != std::floor(*mb))
    throw InputError("ISU_MAX_LOG_MB", "got \"" + excerpt(env) + "\"; allowed: a whole number of MiB from 1 to 65536");
  return std::size_t(*mb) * kMiB;
}

double ImuLog::sample_time_s() const {
  if (t_s.size() < 2) return 0.0;
  std::vector<double> d(t_s.size() - 1);
  for (std::size_t i = 1; i < t_s.size(); ++i) d[i - 1] = t_s[i] - t_s[i - 1];
  std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(d.size() / 2), d.end());
  return d[d.size() / 2];
}

namespace {

// Sample intervals a recorded log can have: 1 us (1 MHz) to one day; times in the wrong unit
// (nanoseconds read as seconds) give 1e-11 s, which no IMU samples at.
void check_sample_time(const ImuLog& log, const std::string& path) {
  if (log.size() < 2) return;
  const double ts = log.sample_time_s();
  if (!(ts >= 1e-6) || ts > 86400.0)
    throw InputError(excerpt(path), "a median sample interval of " + format_number(ts, 3) +
                                        " s; allowed: 1e-6 s to 1 day (is the time unit right? --log-format time=s, ms, us or ns)");
}

}  // namespace

ImuLog read_imu_log(const std::string& path, const LogFormat& f) {
  if (std::string why; !f.IsValid(&why)) throw InputError("--log-format", why);
  const FileText text(path, "--log");
  const Table t = parse_table(text.view(), path, 7);
  ImuLog log;
  log.source = path;
  fill(t, column_map(f, t, {"t", "gx", "gy", "gz", "ax", "ay", "az"}, path), path, f, true, true, log, true);
  log.gyro_unit = unit_label(f.gyro, true);
  log.accel_unit = unit_label(f.accel, false);
  log.gyro_counts = f.gyro.counts;
  log.accel_counts = f.accel.counts;
  check_sample_time(log, path);
  return log;
}

ImuLog read_imu_log_pair(const std::string& gyro_path, const std::string& accel_path, const LogFormat& f) {
  if (std::string why; !f.IsValid(&why)) throw InputError("--log-format", why);
  // The two files read and parsed side by side (each below the size that parse_table splits across
  // threads); an error is the gyro file's first, as one thread would give it.
  Table g, a;
  std::exception_ptr gyro_error;
  std::thread gyro_thread([&] {
    try {
      const FileText gtext(gyro_path, "--log-gyro");
      g = parse_table(gtext.view(), gyro_path, 4);
    } catch (...) {
      gyro_error = std::current_exception();
    }
  });
  std::exception_ptr accel_error;
  try {
    const FileText atext(accel_path, "--log-accel");
    a = parse_table(atext.view(), accel_path, 4);
  } catch (...) {
    accel_error = std::current_exception();
  }
  gyro_thread.join();
  if (gyro_error) std::rethrow_exception(gyro_error);
  if (accel_error) std::rethrow_exception(accel_error);
  ImuLog log;
  log.source = gyro_path + " and " + accel_path;
  fill(g, column_map(f, g, {"t", "x", "y", "z"}, gyro_path), gyro_path, f, true, false, log, true);
  if (a.line_of_row.size() != g.line_of_row.size())
    throw InputError(excerpt(accel_path), std::to_string(a.line_of_row.size()) + " samples against " + std::to_string(g.line_of_row.size()) +
                                             " in " + excerpt(gyro_path) + "; allowed: the same samples in both files");
  const auto apos = column_map(f, a, {"t", "x", "y", "z"}, accel_path);
  const double half = 0.5 * log.sample_time_s();
  for (std::size_t r = 0; r < a.line_of_row.size(); ++r) {
    const double ta = a.values[r * a.columns + std::size_t(apos[0])] * f.time_unit_s;
    if (std::abs(ta - log.t_s[r]) > half)
      throw InputError(excerpt(accel_path) + ": line " + std::to_string(a.line_of_row[r]),
                       "time " + format_number(ta) + " s against " + format_number(log.t_s[r]) + " s on line " +
                           std::to_string(g.line_of_row[r]) + " of " + excerpt(gyro_path) +
                           "; allowed: the same times in both files (within half a sample)");
  }
  std::vector<int> pos = {apos[0], apos[1], apos[2], apos[3]};
  fill(a, pos, accel_path, f, false, true, log, false);
  log.gyro_unit = unit_label(f.gyro, true);
  log.accel_unit = unit_label(f.accel, false);
  log.gyro_counts = f.gyro.counts;
  log.accel_counts = f.accel.counts;
  check_sample_time(log, gyro_path);
  return log;
}

}  // namespace isu
