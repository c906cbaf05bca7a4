#pragma once
/// \file
/// \brief The instrument, its laboratory and their units: what every other part takes.
///
/// - isu::InstrumentSpec: the three gyros and three accelerometers of a strapdown unit with the
///   Chart 6-1 error model: per coefficient a nominal value, a one-sigma and a worst-case bound
///   (SI inside: rad/s, m/s², rad, dimensionless), their mounting (input, output, spin and cross
///   axes in body components), readout quantization, correlations, and datasheet noise terms
///   (angle and velocity random walk, bias instability, rate random walk). Read one with
///   isu::load_instrument_spec (isu.instrument/1 JSON, docs/instrument-spec.md) or start from
///   isu::default_instrument_spec() (the source's Chart 6-10 instrument); change one term with
///   isu::apply_override ("gyro.bias=0.1 deg/h"); write one with isu::spec_to_json.
/// - isu::Earth: latitude (rad), earth rate (rad/s) and gravity (m/s²); Earth::source_default()
///   is the source's 45°, 15 deg/h and 9.80665 m/s².
/// - isu::Orientation: a body-to-(up, east, north) rotation; isu::nominal_case(n, latitude) gives the
///   source's four cases, isu::parse_orientation any other (a file, ypr=…).
/// - isu::parse_quantity("0.1 deg/h", dim::kAngularRate, …) reads a value with its unit into SI;
///   isu::unit holds the factors (unit::kArcsec, unit::kDegPerHour, …).
///
/// Errors: isu::InputError naming the field (isu/errors.h).
///
/// \code
/// isu::InstrumentSpec spec = isu::default_instrument_spec();
/// isu::apply_override(spec, "accelerometer.bias=30 ug");
/// std::string why;
/// if (!spec.IsValid(&why)) throw isu::InputError("spec", why);
/// \endcode
#include "models/earth.h"
#include "models/instrument_spec.h"
#include "models/orientation.h"
#include "models/units.h"
#include "models/version.h"
