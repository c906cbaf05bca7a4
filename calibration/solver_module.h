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
// A module from another build of isu (another table layout) is refused, and the next one tried.
#include "calibration/calibration_solve.h"
#include "calibration/tableless_calibration.h"

namespace isu {

// The module's table. kAbi changes whenever this table or a type it passes changes; the sizes
// catch a build whose types differ.
struct SolverModule {
  static constexpr int kAbi = 1;
  int abi = kAbi;
  std::size_t sizes[4] = {sizeof(CalibrationReadings), sizeof(CalibrationResult), sizeof(TablelessResult), sizeof(SolveOptions)};
  CalibrationResult (*calibrate)(const CalibrationReadings&, const SolveOptions&) = nullptr;
  TablelessResult (*calibrate_without_table)(const ImuLog&, const TablelessOptions&) = nullptr;
  TablelessResult (*calibrate_from_intervals)(const ImuLog&, StaticDetection, const TablelessOptions&) = nullptr;
  // glog's minimum level for Ceres's own log lines (3: none).
  void (*set_min_log_level)(int) = nullptr;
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
