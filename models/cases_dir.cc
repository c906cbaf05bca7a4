#include "models/cases_dir.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

#include "models/input_error.h"

namespace isu {
namespace fs = std::filesystem;
namespace {

bool holds_cases(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "cases", ec);
}

// The file (program or shared library) this function was loaded from.
fs::path this_binary() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&this_binary), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  fs::path p = fs::canonical(info.dli_fname, ec);
  if (ec) p = fs::canonical("/proc/self/exe", ec);  // a program's dli_fname may be its bare argv[0]
  return ec ? fs::path() : p;
}

}  // namespace

std::string data_dir() {
  if (const char* env = std::getenv("ISU_DATA_DIR"); env && *env) {
    if (!holds_cases(env))
      throw InputError("ISU_DATA_DIR", "\"" + excerpt(env) + "\" has no cases/ folder; allowed: the folder that holds isu's cases/ "
                                       "(an installed isu: PREFIX/share/isu)");
    return env;
  }
  const std::vector<std::string> prefixes = prefixes_beside_this_binary();
  for (const std::string& prefix : prefixes)
    if (holds_cases(fs::path(prefix) / "share" / "isu")) return (fs::path(prefix) / "share" / "isu").string();
  if (holds_cases(".")) return ".";
  // Never a path compiled in: a package moved to another prefix, or a build whose source tree is
  // gone, must not read another tree's data (or none) unseen.
  const std::string where = prefixes.empty() ? std::string("(the program's own path is unknown)") : "beside " + excerpt(this_binary().string());
  throw InputError("ISU_DATA_DIR", "isu's data (share/isu/cases) was not found " + where +
                                       "; allowed: set ISU_DATA_DIR to the folder that holds isu's cases/ (an installed isu: PREFIX/share/isu)");
}

std::vector<std::string> prefixes_beside_this_binary() {
  std::vector<std::string> out;
  const fs::path binary = this_binary();
  if (binary.empty()) return out;
  // From the binary's own folder up five levels: a pip-installed package holds its data and module
  // in its own folder (site-packages/isu/share/isu), an installed program one level up
  // (PREFIX/bin/isu -> PREFIX), the Python module of an installed prefix four levels up
  // (PREFIX/lib/python3/dist-packages/isu/_isu.so).
  fs::path up = binary.parent_path();
  for (int level = 0; level < 5 && !up.empty() && up != up.root_path(); ++level, up = up.parent_path()) out.push_back(up.string());
  return out;
}

std::string cases_dir(const std::string& sub) { return (fs::path(data_dir()) / "cases" / sub).string(); }

}  // namespace isu
