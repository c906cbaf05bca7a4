#pragma once
/// \file
/// Calibration readings (isu.readings/1): the plan they were taken with, the instrument's pulse
/// weights and mounting, and per position the frequency-counter readings: gyro pulse counts,
/// accelerometer string counts N1, N2 (Chart 6-1: P_A = N2 - N1) and the clock count. Readings
/// made by `isu simulate-calibration` also carry their truth (flat parameter list).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "calibration/calibration_plan.h"
#include "caltime/caltime.h"
#include "models/instrument_spec.h"

namespace isu {

/// The readings of one position.
struct PositionReadings {
  std::string name;  ///< The position's name, as in the plan.
  double clock_counts = 0.0;  ///< The clock count over the data time.
  std::array<double, 3> gyro_pulses{};  ///< Each gyro's pulse count.
  ///@{
  /// Each accelerometer's string counts N1 and N2.
  std::array<double, 3> accel_n1{}, accel_n2{};
  ///@}
  /// The one-sigma of each reading (counts) measured from the samples it was summed from (readings
  /// reduced from a raw log): the solve whitens with these instead of the noise model's.
  ///@{
  /// The gyros' and the accelerometers' reading one-sigmas (counts), when measured.
  std::optional<std::array<double, 3>> gyro_sigma_counts, accel_sigma_counts;
  ///@}
};

/// none (quantization only); the source's Appendix A spectra; a spectra file (isu.spectra/1),
/// embedded in the readings; or the spec's own datasheet noise terms in a laboratory (kSpec: the
/// instrument's noise from its spec only, the laboratory's tilt and vibration from `laboratory`).
enum class NoiseModel { kNone, kSource, kSpectra, kSpec };
/// "none", "source", "spectra", "spec"
const char* noise_model_name(NoiseModel model);

/// Calibration readings (isu.readings/1): the plan, the instrument, the noise model and each position's counts.
struct CalibrationReadings {
  CalibrationPlan plan;  ///< The plan the readings were taken with.
  InstrumentSpec instrument;  ///< pulse weights and mounting (its one-sigmas are not used)
  NoiseModel noise = NoiseModel::kNone;  ///< The noise model the solve whitens with.
  bool quantized = true;  ///< the counts are read to the counters' resolution (sets the whitening)
  std::optional<CaltimeSpectra> spectra;  ///< the noise parsed once, as the solve whitens with it (none for kNone)
  /// For kSpec: which laboratory the spectra's tilt and vibration are ("source", "none" or "file").
  std::string laboratory = "source";
  double accel_string_bias_hz = 10000.0;  ///< each string's frequency at zero input
  std::vector<PositionReadings> positions;  ///< Each position's readings, in the plan's order.
  std::optional<Eigen::VectorXd> truth;  ///< display units, flat order (models/instrument_terms.h)
};

/// Flat parameter list [{"name", "unit", "value"}] in display units, and back.
nlohmann::json parameters_to_json(const Eigen::VectorXd& display_values, const char* value_key = "value");
/// The inverse of parameters_to_json: the values in display units, flat order; InputError naming `label`.
Eigen::VectorXd parameters_from_json(const nlohmann::json& j, const std::string& label);

/// The spectra of a noise model: the source's, the given isu.spectra/1 object parsed, the
/// laboratory alone (kSpec, from "source", "none" or an isu.spectra/1 object: the instrument noise is
/// the spec's), or none. The readers of the readings and of the options call it.
std::optional<CaltimeSpectra> noise_spectra(NoiseModel model, const nlohmann::json& spectra_or_laboratory);
/// A laboratory's spectra as kSpec noise uses them: the instrument noise parts emptied (the spec's own
/// terms only: a kind the spec gives no noise has none, not the source's Table A-1).
CaltimeSpectra spec_noise_laboratory(CaltimeSpectra laboratory);
/// The spectra a model stands for when none are given: the source's for kSource, the source's
/// laboratory for kSpec, none for kNone; kSpectra needs its file (InputError naming `field`).
std::optional<CaltimeSpectra> default_noise_spectra(NoiseModel model, const std::string& field);

// laboratory_spectra() and laboratory_description(): caltime/caltime.h.

/// Reads an isu.readings/1 file strictly; an InputError names `field` and the key.
CalibrationReadings load_readings(const std::string& path, const std::string& field = "readings");
/// The same from parsed JSON; `label` names the source in messages.
CalibrationReadings parse_readings(const nlohmann::json& j, const std::string& label);
/// The readings as isu.readings/1, read back by parse_readings as exactly these.
nlohmann::json readings_to_json(const CalibrationReadings& r);

/// The built-in example truth: every Chart 6-1 term non-zero (display units).
Eigen::VectorXd example_truth();
/// Display units -> SI and back, per flat coefficient.
Eigen::VectorXd display_to_si(const Eigen::VectorXd& display);

}  // namespace isu
