#pragma once
// Reading an input file with a size limit. Every JSON input goes through here, so that
// `--spec /dev/zero`, `/dev/urandom` or a 300 MB file is refused at once, by the first byte that cannot
// start or continue a JSON text or by the limit, instead of growing until memory runs out.
#include <cstddef>
#include <string>

namespace isu {

// The default limit on the size of one input file: 64 MiB. Our largest inputs (the readings of a
// 200-position plan) are under 1 MiB.
inline constexpr std::size_t kDefaultMaxInputBytes = std::size_t(64) << 20;

// The limit in force: ISU_MAX_INPUT_MB (a whole number of MiB from 1 to 65536) when set, else the
// default. A malformed ISU_MAX_INPUT_MB is an InputError naming it.
std::size_t max_input_bytes();

// The whole of the file at `path` as text. Throws InputError(field, ...) for a missing or unreadable
// file (with the system's reason), a folder, a file beyond the limit, or a byte that no JSON text may
// hold: a control character other than tab, line feed and carriage return (a NUL of /dev/zero), or a
// first non-blank byte other than '{' or '['. Reading stops at the first such byte.
std::string read_json_input_file(const std::string& path, const std::string& field);
// The same limits and control-byte check for a YAML text (a Kalibr imu.yaml), which may start with any
// printable byte.
std::string read_yaml_input_file(const std::string& path, const std::string& field);

}  // namespace isu
