#pragma once
/// \file
/// The data time of a budget's quantization block or a calibration-time curve, given in minutes by
/// every front end (isu budget --dt, isu caltime --dt, Python's dt_min): one range, one message.
#include <string>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {

/// 0.001 to 1e6 minutes. Below, a readout pulse over the data time is no longer a small error
/// (1e-320 minutes overflowed); above, the time exceeds any calibration by far.
inline constexpr double kMinDataTimeS = 0.06;
inline constexpr double kMaxDataTimeS = 6e7;  ///< The longest data time (s): 1e6 minutes.

/// `minutes` (as the user wrote it: `text`) in seconds, or an InputError naming `field`, the value and the range.
inline double data_time_s_from_minutes(double minutes, const std::string& field, const std::string& text) {
  const double s = minutes * unit::kMinute;
  if (!(s >= kMinDataTimeS && s <= kMaxDataTimeS))
    throw InputError(field, "\"" + excerpt(text) + "\" minutes is out of range; allowed: a data time from 0.001 to 1e6 minutes");
  return s;
}

}  // namespace isu
