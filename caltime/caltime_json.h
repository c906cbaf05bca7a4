#pragma once
// The JSON of a calibration-time curve, as `isu caltime --out` writes it in "curves" (and the
// Python module returns): sensor, axis, bubble, kernel, dt_s, the quantization (worst case) and
// noise (one-sigma) coefficient errors beta1, beta2 (gyro; deg/h, 1) or beta3, beta4
// (accelerometer; 1, g), the variance contributions, the Allan deviation at tau = dt and, when
// asked, the shortest data time for a target (docs/caltime.md).
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "caltime/caltime.h"

namespace isu {

nlohmann::json target_to_json(const TargetResult& t);

nlohmann::json caltime_curve_to_json(const CaltimeCurve& curve, const std::vector<double>& allan_deviation,
                                     const std::optional<TargetResult>& target);

}  // namespace isu
