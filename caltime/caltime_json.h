#pragma once
/// \file
/// The JSON of a calibration-time curve, as `isu caltime --out` writes it in "curves" (and the
/// Python module returns): sensor, axis, bubble, kernel, dt_s, the quantization (worst case) and
/// noise (one-sigma) coefficient errors beta1, beta2 (gyro; deg/h, 1) or beta3, beta4
/// (accelerometer; 1, g), the variance contributions, the Allan deviation at tau = dt and, when
/// asked, the shortest data time for a target (docs/caltime.md).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "caltime/caltime.h"

namespace isu {

/// A target's answer as the curves' "target" object.
nlohmann::json target_to_json(const TargetResult& t);

/// One curve as an object of "curves", with its Allan deviation and, when given, its target's answer.
nlohmann::json caltime_curve_to_json(const CaltimeCurve& curve, const std::vector<double>& allan_deviation,
                                     const std::optional<TargetResult>& target);

/// One curve of isu caltime: a sensor, axis, bubble and kernel over the data times, with its Allan
/// deviation and, when asked, the shortest data time for the target.
struct CaltimeRow {
  Sensor sensor;  ///< Gyro or accelerometer.
  SensorAxis axis;  ///< Vertical or horizontal.
  BubbleModel bubble;  ///< The bubble model.
  KernelChoice kernel;  ///< The kernel.
  CaltimeCurve curve;  ///< The curve.
  std::vector<double> allan_deviation;  ///< The Allan deviation at tau = each dt.
  std::optional<TargetResult> target;  ///< The target's answer, when a target was given.
};

/// Every combination of the lists, in that order (sensor, axis, bubble, kernel), computed before
/// anything is shown: a spectrum that diverges for one sensor is refused with one message.
/// `target`: a term and its value (parse_target), or nullopt.
std::vector<CaltimeRow> caltime_rows(const CaltimeConditions& c, const CaltimeSpectra& spectra, const std::vector<Sensor>& sensors,
                                     const std::vector<SensorAxis>& axes, const std::vector<BubbleModel>& bubbles,
                                     const std::vector<KernelChoice>& kernels, const std::vector<double>& dt_s,
                                     const std::optional<std::pair<std::string, double>>& target);

/// The plan of isu caltime --plan (after plan_time), as the document's "plan".
nlohmann::json caltime_plan_to_json(const CaltimePlan& plan, KernelChoice kernel);

/// The isu.caltime/1 document (docs/caltime.md): inputs (the spec, `spectra_label`, the conditions),
/// the curves and, when given, the plan. The command line's --out and the Python module both write it.
nlohmann::json caltime_document(const CaltimeConditions& c, const CaltimeSpectra& spectra, const std::string& spectra_label,
                                const std::vector<CaltimeRow>& rows, const std::optional<nlohmann::json>& plan);

}  // namespace isu
