#include "reports/external_programs.h"

#include <cstdlib>

namespace isu {

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool program_exists(const std::string& program) {
  if (program == "none") return false;
  return std::system(("command -v " + shell_quoted(program) + " >/dev/null 2>&1").c_str()) == 0;
}

}  // namespace isu
