#pragma once
// The solver module: Ceres and what it brings (SuiteSparse, BLAS/LAPACK, glog, gflags: 27 shared
// libraries, 10 ms of every start-up) are linked into isu_solver.so alone, which the first solve
// loads. A command that does not solve (budget, caltime, simulate, ...) never loads it.
//
// Where it is found, in this order:
//   1. $ISU_SOLVER_MODULE, when set (the module's path);
//   2. LIBDIR/isu/isu_solver.so beside the program or library that holds this code: an installed isu
//      (PREFIX/bin/isu -> PREFIX/lib/isu), a build tree (build/cli/isu -> build/lib/isu), the Python
//      module (two and three levels up are tried as well), as cases_dir.h finds the data;
//   3. the install prefix the library was configured with, then the build tree it was built in.
// Before dlopen sees a file it must be a regular file holding a complete ELF shared object with this
// build's id (solver_module_file.h: a truncated copy would end in SIGBUS, a FIFO would block); a
// module from another build of isu is refused, and the next one tried.
#include "calibration/calibration_solve.h"

namespace isu {

// The module's table. kAbi changes whenever this table or a type it passes changes; the sizes
// catch a build whose types differ.
struct SolverModule {
  static constexpr int kAbi = 3;
  int abi = kAbi;
  std::size_t sizes[3] = {sizeof(CalibrationReadings), sizeof(CalibrationResult), sizeof(SolveOptions)};
  CalibrationResult (*calibrate)(const CalibrationReadings&, const SolveOptions&) = nullptr;
  // glog's minimum level for Ceres's own log lines (3: none).
  void (*set_min_log_level)(int) = nullptr;
  // solver_module_build_marker() of the build that made the module (solver_module_file.h).
  const char* build_marker = nullptr;
};

// The module, loaded on the first call (thread-safe); throws InputError naming ISU_SOLVER_MODULE and
// every path tried when none loads.
const SolverModule& solver_module();

// Whether the module is loaded (for the tests: a command that does not solve must not load it).
bool solver_module_loaded();

// glog's minimum level in the module, applied now if it is loaded, else when it loads. The program
// sets 3 (isu reports failures itself, in one message); a library user's glog state is left alone.
void set_solver_min_log_level(int level);

}  // namespace isu

// The module's one exported symbol.
extern "C" const isu::SolverModule* isu_solver_module_v1();
