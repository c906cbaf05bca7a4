// The solver module's one exported symbol: its table (calibration/solver_module.h).
#include <glog/logging.h>

#include "calibration/solver_module.h"
#include "solver/ceres_solvers.h"

// This build's id in the module's bytes, where the loader looks for it before dlopen.
extern "C" __attribute__((used, visibility("hidden"))) const char isu_solver_build_marker[] = "isu-solver-build-id:" ISU_BUILD_ID;

extern "C" __attribute__((visibility("default"))) const isu::SolverModule* isu_solver_module_v1() {
  static const isu::SolverModule table = [] {
    isu::SolverModule t;
    t.calibrate = &isu::solver::calibrate;
    t.set_min_log_level = [](int level) { FLAGS_minloglevel = level; };
    t.build_marker = isu_solver_build_marker;
    return t;
  }();
  return &table;
}
