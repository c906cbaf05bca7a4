#pragma once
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

struct SimulationOptions {
  std::uint64_t seed = 1;
  NoiseModel noise = NoiseModel::kNone;
  nlohmann::json noise_spectra;  // isu.spectra/1, for NoiseModel::kSpectra
  bool quantization = true;
};

CalibrationReadings simulate_readings(const nlohmann::json& plan_json, const std::string& plan_label,
                                      const InstrumentSpec& instrument, const Eigen::VectorXd& truth_display,
                                      const SimulationOptions& options);

// One-sigma of each reading (counts) under the readings' noise model: quantization plus noise.
struct ReadingSigmas {
  std::array<double, 3> gyro{}, accel{};
};
// `noise`: the spectra of the noise model, or nullptr for none.
ReadingSigmas reading_sigmas(const CalibrationPlan& plan, const PlanPosition& p, const InstrumentSpec& inst,
                             const CaltimeSpectra* noise, bool quantization, double dt_s);
// The spectra a readings file's noise model stands for (empty for none).


}  // namespace isu
