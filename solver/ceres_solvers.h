#pragma once
// The solves that need Ceres at run time, compiled only into the solver module (isu_solver.so):
// calibration/solver_module.cc loads it on the first solve and calls these through the table in
// solver_module.h. They take and return the same types as isu::calibrate and the table-less
// calibration, whose declarations (calibration_solve.h, tableless_calibration.h) document them.
// Their options are validated by those (before the module is loaded), not again here.
#include "calibration/calibration_solve.h"
#include "calibration/tableless_calibration.h"

namespace isu::solver {

CalibrationResult calibrate(const CalibrationReadings& readings, const SolveOptions& options);
TablelessResult calibrate_without_table(const ImuLog& log, const TablelessOptions& options);
TablelessResult calibrate_from_intervals(const ImuLog& log, StaticDetection detection, const TablelessOptions& options);

}  // namespace isu::solver
