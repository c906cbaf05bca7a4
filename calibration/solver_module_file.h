#pragma once
// The checks a solver module's file passes before dlopen sees it (solver_module.cc): dlopen maps the
// file, so a truncated copy ends in SIGBUS and a FIFO blocks forever; both must be a clear refusal.
#include <string>

namespace isu {

// The marker every solver module of this build holds in its bytes: "isu-solver-build-id:" and the
// build tree's identifier (ISU_BUILD_ID, made once per build tree at configure time).
std::string solver_module_build_marker();

// "" when `path` is a regular file holding a complete ELF shared object for this machine whose
// headers, program segments and sections all lie inside the file, and that holds this build's
// marker; else why not, in words for the refusal ("a FIFO, not a regular file", "truncated: ...").
// The file is read, never mapped, and never opened unless it is a regular file.
std::string check_solver_module_file(const std::string& path);

}  // namespace isu
