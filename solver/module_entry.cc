// The solver module's one exported symbol: its table (calibration/solver_module.h).
#include <glog/logging.h>

#include "calibration/solver_module.h"
#include "solver/ceres_solvers.h"

extern "C" __attribute__((visibility("default"))) const isu::SolverModule* isu_solver_module_v1() {
  static const isu::SolverModule table = [] {
    isu::SolverModule t;
    t.calibrate = &isu::solver::calibrate;
    t.calibrate_without_table = &isu::solver::calibrate_without_table;
    t.calibrate_from_intervals = &isu::solver::calibrate_from_intervals;
    t.set_min_log_level = [](int level) { FLAGS_minloglevel = level; };
    return t;
  }();
  return &table;
}
