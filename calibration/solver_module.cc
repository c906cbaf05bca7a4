// Loads the solver module (solver_module.h) on the first solve.
#include "calibration/solver_module.h"

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "calibration/solver_module_file.h"
#include "models/cases_dir.h"
#include "models/input_error.h"

#ifndef ISU_SOLVER_MODULE_NAME
#define ISU_SOLVER_MODULE_NAME "isu_solver.so"
#endif

namespace isu {
namespace fs = std::filesystem;
namespace {

std::mutex load_mutex;
std::atomic<const SolverModule*> loaded{nullptr};
int min_log_level = -1;  // -1: leave glog's state alone; under load_mutex

// The module at `path`, or nullptr with why it is not usable appended to `tried`.
const SolverModule* try_load(const std::string& path, std::string& tried) {
  tried += (tried.empty() ? " " : "; ") + path + ": ";
  if (const std::string why = check_solver_module_file(path); !why.empty()) {
    tried += why;
    return nullptr;
  }
  // RTLD_LOCAL: the module's Ceres and its copy of isu's code stay its own.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = ::dlerror();
    tried += e ? e : "dlopen failed";
    return nullptr;
  }
  using Entry = const SolverModule* (*)();
  auto entry = reinterpret_cast<Entry>(::dlsym(handle, "isu_solver_module_v1"));
  const SolverModule* m = entry ? entry() : nullptr;
  const SolverModule expected;
  if (!m || m->abi != expected.abi || !std::equal(std::begin(m->sizes), std::end(m->sizes), std::begin(expected.sizes)) ||
      !m->build_marker || m->build_marker != solver_module_build_marker()) {
    tried += "not this build's solver module (another version of isu)";
    ::dlclose(handle);
    return nullptr;
  }
  return m;  // never closed: the process keeps it
}

std::vector<std::string> candidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("ISU_SOLVER_MODULE"); env && *env) return {env};
  for (const std::string& prefix : prefixes_beside_this_binary()) {
    out.push_back((fs::path(prefix) / "lib" / "isu" / ISU_SOLVER_MODULE_NAME).string());
#ifdef ISU_INSTALL_LIBDIR
    if (std::string(ISU_INSTALL_LIBDIR) != "lib") out.push_back((fs::path(prefix) / ISU_INSTALL_LIBDIR / "isu" / ISU_SOLVER_MODULE_NAME).string());
#endif
  }
  return out;
}

}  // namespace

const SolverModule& solver_module() {
  if (const SolverModule* m = loaded.load(std::memory_order_acquire)) return *m;
  std::lock_guard<std::mutex> lock(load_mutex);
  if (const SolverModule* m = loaded.load(std::memory_order_relaxed)) return *m;
  std::string tried;
  for (const std::string& path : candidates())
    if (const SolverModule* m = try_load(path, tried)) {
      if (min_log_level >= 0) m->set_min_log_level(min_log_level);
      loaded.store(m, std::memory_order_release);
      return *m;
    }
  throw InputError("ISU_SOLVER_MODULE", std::string("the solver module ") + ISU_SOLVER_MODULE_NAME +
                                            " (Ceres) was not found or not usable; tried:" + tried +
                                            "; allowed: the path of this build's " ISU_SOLVER_MODULE_NAME
                                            " (an installed isu: PREFIX/lib/isu/" ISU_SOLVER_MODULE_NAME ")");
}

bool solver_module_loaded() { return loaded.load() != nullptr; }

void set_solver_min_log_level(int level) {
  std::lock_guard<std::mutex> lock(load_mutex);
  min_log_level = level;
  if (const SolverModule* m = loaded.load()) m->set_min_log_level(level);
}

}  // namespace isu
