#pragma once
/// \file
/// The table-less calibration as isu.calibration/1 (docs/lab-data.md): the parameters with their
/// one-sigmas and covariance, the intervals found and rejected, the residual per interval, the
/// gravity-magnitude error before and after, and the "triads" block that any other tool's
/// calibration can be compared with.
#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "calibration/tableless_calibration.h"

namespace isu {

/// The table-less calibration as isu.calibration/1 (docs/lab-data.md).
nlohmann::json tableless_to_json(const ImuLog& log, const TablelessOptions& options, const TablelessResult& result);
/// One triad's calibration as the document's object.
nlohmann::json triad_to_json(const TriadCalibration& t);

}  // namespace isu
