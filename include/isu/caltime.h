#pragma once
/// \file
/// \brief Calibration-coefficient errors against data time (Section 2 and Appendix A).
///
/// The one-sigma of each coefficient estimated from readings averaged over a data time, from the
/// instruments' noise and the laboratory's (pier tilt, vibration: isu::CaltimeSpectra, the source's
/// Appendix A by default) through the exact noise integrals, and the readout quantization: curves
/// over data times (isu::caltime_curve), the Allan deviation of the same noise, and the shortest
/// data time that meets a target (isu::shortest_dt).
///
/// Units: data times in s, one-sigmas in SI (rad/s, m/s²); caltime_curve_to_json gives the
/// isu.caltime/1 document (docs/caltime.md).
///
/// Errors: isu::InputError naming the field.
///
/// \code
/// isu::CaltimeConditions c;   // Chart 6-10 instrument, the source's earth
/// const isu::CaltimeCurve curve = isu::caltime_curve(c, isu::source_spectra(), isu::Sensor::kGyro,
///     isu::SensorAxis::kVertical, isu::BubbleModel::kNone, isu::KernelChoice::kExact, {600.0, 1200.0});
/// \endcode
#include "caltime/caltime.h"
#include "caltime/caltime_json.h"
