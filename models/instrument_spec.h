#pragma once
/// \file
/// An instrument specification: for three gyros and three accelerometers, the
/// nominal (true) value, one-sigma and worst-case bound of every Chart 6-1
/// coefficient, the pulse weights and readout quantization, the mounting, and
/// the autocollimator and mirrors used by level and mirror alignment.
/// All values SI; JSON inputs carry their units (docs/instrument-spec.md).
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "models/instrument_terms.h"
#include "models/mounting.h"
#include "models/spectrum.h"

namespace isu {

/// A correlation between two coefficients' errors.
struct Correlation {
  ///@{
  /// flat coefficient indices
  int a = 0, b = 0;
  ///@}
  double rho = 0.0;  ///< The correlation coefficient, -1 to 1.
};

/// An instrument specification (isu.instrument/1, docs/instrument-spec.md), in SI.
struct InstrumentSpec {
  std::string name;  ///< The spec's name.
  Mounting mounting = source_mounting();  ///< How the instruments are mounted in the body (models/mounting.h).

  double gyro_pulse_weight_rad = 0.0;        ///< angle per pulse
  double gyro_quantization_pulses = 0.0;     ///< worst-case readout error, pulses
  double accel_pulses_per_s_per_mps2 = 0.0;  ///< D1
  double accel_quantization_pulses = 0.0;    ///< worst-case readout error, pulses
  /// Whether the instruments have a pulse (or LSB) output. Without one (a MEMS part with no
  /// resolution given) the pulse weight is kNominalGyroPulseWeightRad / kNominalAccelPulsesPerSPerMps2,
  /// a bookkeeping unit of the models that cancels from every budget, and the quantization is 0.
  ///@{
  /// Whether the gyros / accelerometers have a pulse output.
  bool gyro_pulse_output = true, accel_pulse_output = true;
  ///@}

  /// The instruments' own noise (datasheet terms, IEEE Std 952 / 1293): gyros 1..3, then
  /// accelerometers 1..3. Empty terms: the noise comes from the spectra file (or the source's Table A-1).
  std::array<DatasheetNoise, 6> noise{};

  Eigen::VectorXd nominal = Eigen::VectorXd::Zero(kCoefficientCount);  ///< Each coefficient's nominal (true) value, SI, by flat index (models/instrument_terms.h).
  Eigen::VectorXd one_sigma = Eigen::VectorXd::Zero(kCoefficientCount);  ///< Each coefficient's one-sigma, SI.
  Eigen::VectorXd bound = Eigen::VectorXd::Zero(kCoefficientCount);  ///< Each coefficient's worst-case bound, SI (see effective_bound).
  std::vector<bool> bound_given = std::vector<bool>(kCoefficientCount, false);  ///< Whether the bound was given (else three times the one-sigma).
  std::vector<Correlation> correlations;  ///< Correlations between coefficient errors.

  /// Autocollimator one-sigmas and bounds (mirror azimuth and zenith angles).
  double autocollimator_azimuth_sigma_rad = 0.0;
  double autocollimator_zenith_sigma_rad = 0.0;  ///< The autocollimator's zenith-angle one-sigma (rad).
  double autocollimator_azimuth_bound_rad = 0.0;  ///< The autocollimator's azimuth bound (rad), when given.
  double autocollimator_zenith_bound_rad = 0.0;  ///< The autocollimator's zenith bound (rad), when given.
  bool autocollimator_azimuth_bound_given = false;  ///< Whether the azimuth bound was given.
  bool autocollimator_zenith_bound_given = false;  ///< Whether the zenith bound was given.

  /// Mirror normals in body components (level alignment uses M1).
  Vec3 mirror1_body = Vec3::UnitX();
  Vec3 mirror2_body = Vec3::UnitY();  ///< Mirror M2's normal in body components.

  /// The bound used for worst-case sums: the given bound, or three times the one-sigma.
  double effective_bound(int flat_index) const;
  /// The azimuth bound used for worst-case sums (given, or three one-sigmas).
  double autocollimator_azimuth_bound() const;
  /// The zenith bound used for worst-case sums (given, or three one-sigmas).
  double autocollimator_zenith_bound() const;
  /// Covariance of the coefficients (diagonal from the one-sigmas plus correlations).
  Eigen::MatrixXd coefficient_covariance() const;
  /// Flat names of the coefficients whose bound defaulted to 3 sigma (and is non-zero).
  std::vector<std::string> defaulted_bounds() const;
  /// Coefficients a calibration held at their prior value rather than estimating: their one-sigma
  /// is the prior's (what the value is known to), and outputs mark them held.
  std::vector<bool> held = std::vector<bool>(kCoefficientCount, false);
  /// The flat names of the held coefficients.
  std::vector<std::string> held_names() const;
  /// Whether any instrument has noise terms, and sensor k's noise spectrum (0..2 gyros in
  /// (rad/s)^2/Hz, 3..5 accelerometers in (m/s^2)^2/Hz).
  bool has_instrument_noise() const;
  /// Whether any instrument of `kind` has noise terms.
  bool has_instrument_noise(InstrumentKind kind) const;
  /// Sensor k's noise spectrum from its datasheet terms.
  Spectrum instrument_noise(int sensor) const;

  /// Every nominal, one-sigma and bound finite and within the range of its dimension
  /// (max_quantity_magnitude_si, models/units.h), misalignments up to kMaxMisalignmentRad, one-sigmas
  /// and bounds zero or more, the mounting valid, and the correlations a correlation matrix
  /// (check_correlations), and the noise terms in their dimensions' ranges with their corners in order.
  /// Names the field after `label`, joined as join_field joins: a file
  /// ("spec.json") or a struct path ending in a dot ("BudgetRequest.spec.").
  bool IsValid(std::string* why, const std::string& label = "InstrumentSpec.") const;
};

/// The bookkeeping pulse weights of instruments without a pulse output (see gyro_pulse_output).
inline constexpr double kNominalGyroPulseWeightRad = 4.84813681109536e-06;  ///< 1 arcsec per pulse
inline constexpr double kNominalAccelPulsesPerSPerMps2 = 1000.0 / 9.80665;  ///< 1000 pulses/s/g

/// The source's Chart 6-10 one-sigmas with its mounting, pulse weights and D0 = -0.1 g.
/// The largest misalignment angle (nominal, one-sigma or bound): 0.1 rad.
inline constexpr double kMaxMisalignmentRad = 0.1;

/// The correlations must form a correlation matrix: each pair once, |rho| <= 1 and, with the unit
/// diagonal, positive semi-definite (a set such as rho(a,b) = rho(b,c) = 0.9, rho(a,c) = -0.9 is not:
/// no three quantities correlate so). Throws InputError naming `field`, the smallest eigenvalue and the
/// coefficients involved.
void check_correlations(const std::vector<Correlation>& correlations, const std::string& field);

/// The source's Chart 6-10 one-sigmas with its mounting, pulse weights and D0 = -0.1 g.
InstrumentSpec default_instrument_spec();
/// The same spec as its isu.instrument/1 text.
const std::string& default_instrument_spec_json();

/// Parses an isu.instrument/1 object strictly; `label` names it in an InputError, which names the key.
InstrumentSpec parse_instrument_spec(const nlohmann::json& j, const std::string& label);
/// Reads an isu.instrument/1 file strictly; an InputError names `field` and the key.
InstrumentSpec load_instrument_spec(const std::string& path, const std::string& field = "spec");

/// --set KIND.TERM=VALUE, KIND.TERM.bound=VALUE, KIND.TERM.nominal=VALUE.
/// KIND is gyro, accelerometer (all three) or gyro1..3, accelerometer1..3; TERM a group
/// (bias, scale_factor, unbalance, compliance, dynamic, misalignment; for accelerometers
/// bias, scale_factor, second_order, third_order, misalignment) or a fine term name.
/// Also autocollimator.azimuth=VALUE and autocollimator.zenith=VALUE (with .bound).
void apply_override(InstrumentSpec& spec, const std::string& assignment, const std::string& field = "set");
/// Each of `assignments` in order; one key given twice ("gyro.bias=1deg/h" and "gyro.bias=2deg/h", the
/// last of which would win unseen) is refused naming both. A kind's key and one instrument's
/// (gyro.bias, gyro2.bias) are different keys: the instrument's overrides the kind's.
void apply_overrides(InstrumentSpec& spec, const std::vector<std::string>& assignments, const std::string& field = "set");

/// The spec as JSON, in the input format (display units), for the budget's "inputs".
nlohmann::json spec_to_json(const InstrumentSpec& spec);

}  // namespace isu
