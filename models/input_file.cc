#include "models/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {

namespace {

constexpr std::size_t kMiB = std::size_t(1) << 20;

// Closes the descriptor on every way out of the reader.
struct FileDescriptor {
  int fd;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

std::string describe_byte(unsigned char c) {
  static const char* hex = "0123456789abcdef";
  return std::string("0x") + hex[c >> 4] + hex[c & 15];
}

}  // namespace

std::size_t max_input_bytes() {
  const char* env = std::getenv("ISU_MAX_INPUT_MB");
  if (env == nullptr || *env == '\0') return kDefaultMaxInputBytes;
  const auto mb = parse_decimal(env);
  if (!mb || *mb < 1 || *mb > 65536 || *mb != static_cast<double>(static_cast<long long>(*mb)))
    throw InputError("ISU_MAX_INPUT_MB", "got \"" + excerpt(env) + "\"; allowed: a whole number of MiB from 1 to 65536");
  return static_cast<std::size_t>(*mb) * kMiB;
}

namespace {

std::string read_limited(const std::string& path, const std::string& field, bool json) {
  const char* format = json ? "JSON" : "YAML";
  const std::size_t limit = max_input_bytes();
  FileDescriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) throw_cannot_open(field, path, errno);
  struct stat st {};
  if (::fstat(file.fd, &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError(field, "\"" + excerpt(path) + "\" is a folder; allowed: a " + format + " file");
  if (S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > limit)
    throw InputError(field, "file \"" + excerpt(path) + "\" is " + format_number(double(st.st_size) / kMiB, 4) +
                                " MiB; allowed: at most " + std::to_string(limit / kMiB) +
                                " MiB (set ISU_MAX_INPUT_MB to read a larger file)");

  std::string text;
  bool seen_start = false;
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(file.fd, chunk, sizeof chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(field, "cannot read file \"" + excerpt(path) + "\": " + std::strerror(errno));
    }
    if (n == 0) break;
    for (ssize_t i = 0; i < n; ++i) {
      const auto c = static_cast<unsigned char>(chunk[i]);
      const std::size_t at = text.size() + std::size_t(i);
      // JSON allows only these four blanks outside strings, and no raw control character inside one.
      const bool blank = c == ' ' || c == '\t' || c == '\n' || c == '\r';
      if (c < 0x20 && !blank)
        throw InputError(excerpt(path), std::string("malformed ") + format + ": control byte " + describe_byte(c) + " at byte " +
                                            std::to_string(at) + "; allowed: " + format +
                                            " text (control characters only as escapes inside strings)");
      if (json && !seen_start && !blank) {
        if (c != '{' && c != '[')
          throw InputError(excerpt(path), "malformed JSON: the text starts with byte " + describe_byte(c) + " at byte " +
                                      std::to_string(at) + "; allowed: a JSON object, starting with '{'");
        seen_start = true;
      }
    }
    if (text.size() + std::size_t(n) > limit)
      throw InputError(field, "file \"" + excerpt(path) + "\" is larger than " + std::to_string(limit / kMiB) +
                                  " MiB; allowed: at most " + std::to_string(limit / kMiB) +
                                  " MiB (set ISU_MAX_INPUT_MB to read a larger file)");
    text.append(chunk, std::size_t(n));
  }
  return text;
}

}  // namespace

std::string read_json_input_file(const std::string& path, const std::string& field) { return read_limited(path, field, true); }
std::string read_yaml_input_file(const std::string& path, const std::string& field) { return read_limited(path, field, false); }

}  // namespace isu
