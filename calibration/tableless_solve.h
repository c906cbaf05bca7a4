#pragma once
// The table-less calibration's fits (tableless_calibration.h documents them); the entry points
// there validate the options and check the log's plausibility, then call these.
#include "calibration/tableless_calibration.h"

namespace isu::tableless {

TablelessResult calibrate_without_table(const ImuLog& log, const TablelessOptions& options);
TablelessResult calibrate_from_intervals(const ImuLog& log, StaticDetection detection, const TablelessOptions& options);

}  // namespace isu::tableless
