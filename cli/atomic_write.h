#pragma once
// Outputs are written whole or not at all: to a temporary file beside the target,
// then renamed over it, so an interrupted or failed run leaves the old file intact.
#include <string>

namespace isu {

// Writes `contents` to `path` ("-" writes to standard output). Throws
// std::runtime_error naming the path when the file cannot be written.
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace isu
