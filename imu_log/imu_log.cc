#include "imu_log/imu_log.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

constexpr std::size_t kMiB = std::size_t(1) << 20;

// The whole file, refused beyond the log limit or when it cannot be read.
std::string read_whole(const std::string& path, const std::string& field) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(field, "cannot open file \"" + excerpt(path) + "\": " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) throw InputError(field, "\"" + excerpt(path) + "\" is a folder; allowed: a log file");
  const std::size_t limit = max_log_bytes();
  std::string text;
  if (S_ISREG(st.st_mode)) {
    if (std::size_t(st.st_size) > limit)
      throw InputError(field, "file \"" + excerpt(path) + "\" is " + format_number(double(st.st_size) / kMiB, 4) + " MiB; allowed: at most " +
                                  std::to_string(limit / kMiB) + " MiB (set ISU_MAX_LOG_MB for a larger log)");
    text.reserve(std::size_t(st.st_size));
  }
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(field, "cannot read file \"" + excerpt(path) + "\": " + std::strerror(errno));
    }
    if (n == 0) break;
    if (text.size() + std::size_t(n) > limit)
      throw InputError(field, "file \"" + excerpt(path) + "\" is larger than " + std::to_string(limit / kMiB) +
                                  " MiB; allowed: at most that (set ISU_MAX_LOG_MB for a larger log)");
    text.append(chunk, std::size_t(n));
  }
  return text;
}

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r'; }

// A strict decimal: digits, sign, point, exponent; not inf, nan or hexadecimal.
bool parse_field(const char* b, const char* e, double& v) {
  if (b == e) return false;
  const char c = *b;
  if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.')) return false;
  if (c == '+') ++b;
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

Table parse_table(const std::string& text, const std::string& path, std::size_t expected) {
  Table t;
  t.columns = expected;
  t.values.reserve(text.size() / 8);
  const char* p = text.data();
  const char* end = p + text.size();
  std::size_t line = 0;
  std::vector<std::pair<const char*, const char*>> fields;
  while (p < end) {
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p)));
    if (!eol) eol = end;
    fields.clear();
    for (const char* q = p; q < eol;) {
      while (q < eol && is_separator(*q)) ++q;
      if (q >= eol) break;
      const char* s = q;
      while (q < eol && !is_separator(*q)) ++q;
      fields.emplace_back(s, q);
    }
    const char* next = eol + 1;
    if (fields.empty() || *fields[0].first == '#') {
      p = next;
      continue;
    }
    double v = 0.0;
    const bool numeric = parse_field(fields[0].first, fields[0].second, v);
    if (!numeric && t.line_of_row.empty() && t.header.empty()) {  // a header naming the columns
      for (const auto& [s, e] : fields) t.header.emplace_back(s, e);
      if (t.header.size() != expected)
        throw InputError(excerpt(path) + ": line " + std::to_string(line),
                         "the header names " + std::to_string(t.header.size()) + " columns; allowed: " + std::to_string(expected) +
                             " (time and the channels)");
      p = next;
      continue;
    }
    if (fields.size() != expected)
      throw InputError(excerpt(path) + ": line " + std::to_string(line),
                       std::to_string(fields.size()) + " fields; allowed: " + std::to_string(expected) + " (time and the channels)");
    for (const auto& [s, e] : fields) {
      if (!parse_field(s, e, v))
        throw InputError(excerpt(path) + ": line " + std::to_string(line),
                         "\"" + excerpt(std::string(s, e)) + "\" is not a decimal number; allowed: numbers such as 0.01, -3.2e4");
      t.values.push_back(v);
    }
    t.line_of_row.push_back(line);
    p = next;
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

ImuLog read_imu_log(const std::string& path, const LogFormat& f) {
  if (std::string why; !f.IsValid(&why)) throw InputError("--log-format", why);
  const Table t = parse_table(read_whole(path, "--log"), path, 7);
  ImuLog log;
  log.source = path;
  fill(t, column_map(f, t, {"t", "gx", "gy", "gz", "ax", "ay", "az"}, path), path, f, true, true, log, true);
  log.gyro_unit = unit_label(f.gyro, true);
  log.accel_unit = unit_label(f.accel, false);
  log.gyro_counts = f.gyro.counts;
  log.accel_counts = f.accel.counts;
  return log;
}

ImuLog read_imu_log_pair(const std::string& gyro_path, const std::string& accel_path, const LogFormat& f) {
  if (std::string why; !f.IsValid(&why)) throw InputError("--log-format", why);
  const Table g = parse_table(read_whole(gyro_path, "--log-gyro"), gyro_path, 4);
  const Table a = parse_table(read_whole(accel_path, "--log-accel"), accel_path, 4);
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
  return log;
}

}  // namespace isu
