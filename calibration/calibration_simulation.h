#pragma once
#include <map>
#include <tuple>
// Readings for a plan from a truth instrument, with the source's readout quantization
// (gyro: whole pulses counted from a random phase; accelerometer: each string's count to a
// tenth of a pulse on its leading edge) and, with NoiseModel::kSource, the instrument and
// laboratory noise of Appendix A (isu caltime's noise model for the position's geometry).
// Seeded and reproducible.
#include <cstdint>

#include <optional>

#include "calibration/calibration_data.h"
#include "caltime/caltime.h"

namespace isu {

/// How simulate_readings makes readings.
struct SimulationOptions {
  std::uint64_t seed = 1;  ///< The seed: the same seed gives the same readings.
  NoiseModel noise = NoiseModel::kNone;  ///< The noise model of the readings.
  /// The noise model's spectra (parsed: parse_spectra, noise_spectra); none: the model's own
  /// (default_noise_spectra: kSpectra needs them). For kSpec, which laboratory they are.
  std::optional<CaltimeSpectra> spectra;
  std::string laboratory = "source";  ///< For kSpec: "source", "none" or "file".
  bool quantization = true;  ///< Whether the counts are quantized as the source's counters quantize them.
};

CalibrationReadings simulate_readings(const CalibrationPlan& plan, const InstrumentSpec& instrument, const Eigen::VectorXd& truth_display,
                                      const SimulationOptions& options);

/// One-sigma of each reading (counts) under the readings' noise model: quantization plus noise.
struct ReadingSigmas {
  ///@{
  /// Each gyro's and each accelerometer's reading one-sigma (counts).
  std::array<double, 3> gyro{}, accel{};
  ///@}
};
/// The noise one-sigmas already integrated for one plan, instrument and noise model, by sensor
/// kind, axis (vertical or horizontal) and data time: a plan's positions share a few of them, and
/// each is a full noise integral (most of a calibration solve's time before it was kept).
struct NoiseSigmaMemo {
  std::map<std::tuple<bool, int, double>, double> counts;  ///< One-sigma (counts) by (gyro, axis, data time).
};
/// `noise`: the spectra of the noise model, or nullptr for none. `memo`: optional, for one plan,
/// instrument and noise model only.
ReadingSigmas reading_sigmas(const CalibrationPlan& plan, const PlanPosition& p, const InstrumentSpec& inst,
                             const CaltimeSpectra* noise, bool quantization, double dt_s, NoiseSigmaMemo* memo = nullptr);
// The spectra a readings file's noise model stands for (empty for none).


}  // namespace isu
