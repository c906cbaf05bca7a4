#pragma once
// Record kinds for the printed spectra of Appendix A (Tables A-1..A-3) and the figures the text
// derives from them (docs/published-numbers.md):
//   spectrum_piece: {spectrum, at_hz, measure}: the piece of the source's spectrum that holds
//     at_hz, its coefficient (in the table's unit, f in Hz), exponent, from_hz, to_hz or centre_hz. The
//     angular displacement is given as Table A-2 prints it, (w_E sin(theta0))^2 P_theta in
//     (deg/h)^2/Hz with w_E sin(theta0) = 15/sqrt(2) deg/h; the gyro noise in (deg/h)^2/Hz; the
//     environment acceleration in g^2/Hz; angular_displacement_model2 (after the bubble level's
//     Model 2) in arcsec^2/Hz.
//   spectrum_rms: {spectrum, from_hz, to_hz (a number or "inf"), sensor_bandwidth_hz (optional,
//     a first-order loop)}: the rms of the spectrum over the band, in the table's unit's root.
#include <functional>

#include "models/json_fields.h"
#include "models/spectrum.h"

namespace isu {

/// The records' parsers (verify/published.h): each checks its fields and gives the computation.
///@{
std::function<double()> parse_spectrum_piece(const JsonObject& q);
std::function<double()> parse_spectrum_rms(const JsonObject& q);
///@}

// A replacement for one of the source's spectra given in a record: [[from_hz, to_hz, level], ...]
// of flat pieces in the table's unit (the alternative readings of a garbled table).
Spectrum spectrum_from_flat_pieces(const JsonObject& q, const std::string& key, double unit_si);

}  // namespace isu
