#pragma once
// The solves that need Ceres at run time, compiled only into the solver module (isu_solver.so):
// calibration/solver_module.cc loads it on the first solve and calls these through the table in
// solver_module.h. It takes and returns the same types as isu::calibrate, whose declaration
// (calibration_solve.h) documents it. (The table-less calibration needs no solver: calibration/tableless_solve.cc.)
// Their options are validated by those (before the module is loaded), not again here.
#include "calibration/calibration_solve.h"

namespace isu::solver {

CalibrationResult calibrate(const CalibrationReadings& readings, const SolveOptions& options);

}  // namespace isu::solver
