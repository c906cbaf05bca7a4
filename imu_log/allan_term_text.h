#pragma once
/// \file
/// A fitted Allan term as isu allan's table and the report print it: the value and its one-sigma,
/// the one-sigma to two significant digits and the value to the same place, in the datasheet's
/// units where the channel has units ("0.12 +- 0.01 deg/sqrt(h)"), "not resolved" or "-".
#include <string>

#include "imu_log/allan_analysis.h"

namespace isu {

/// "value +- sigma unit", the one-sigma to two significant digits and the value to the same place.
std::string allan_value_and_sigma(double value, double sigma, const std::string& unit);
/// Term `t` of channel `c` (sample time `tau0_s`, s) in words.
std::string allan_term_text(const ChannelAllan& c, const AllanTerm& t, double tau0_s);

}  // namespace isu
