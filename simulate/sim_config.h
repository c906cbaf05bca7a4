#pragma once
/// \file
/// A simulation configuration (isu.simulate-config/1, docs/simulation.md): the laboratory,
/// the sensors, the estimators' prior, and runs, each a sweep over orientations, sample
/// windows (K, dt), quantization levels, word lengths and HF noise kinds.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "models/earth.h"
#include "models/instrument_spec.h"
#include "models/orientation.h"
#include "simulate/gauss_markov.h"
#include "simulate/estimators.h"
#include "simulate/lab_motion.h"

namespace isu {



/// The high-frequency noise of Section 5.1.1: Gaussian, or with occasional non-Gaussian values.
enum class HfNoiseKind { kGaussian, kNonGaussian };
/// How a finite word length treats the low bits: truncated or rounded.
enum class WordRounding { kTruncate, kRound };
/// kPerInterval: each sample's integral rounded to the nearest quantum on its own. kCounter:
/// pulse counters (simulate/pulse_counter.h), the residual carried from sample to sample and
/// the initial residual uniform over one quantum, drawn per trial and per instrument.
enum class QuantizationMode { kPerInterval, kCounter };
/// "per_interval" or "counter" (models/enum_names.h); anything else an InputError naming `field`.
const char* quantization_mode_name(QuantizationMode m);
/// The mode a name gives: "per_interval" or "counter"; an InputError naming `field` otherwise.
QuantizationMode parse_quantization_mode(const std::string& text, const std::string& field);
/// Where the data window lies: centred on the prediction, or beginning level.
enum class DataPhase { kCentred, kLevelAtStart };

/// The quanta of the instruments' readouts (0 = none).
struct Quantization {
  double accel_quantum_m_s = 0.0;  ///< 0 = none
  double gyro_quantum_rad = 0.0;  ///< The gyro's pulse weight (rad); 0 = none.
};

/// A sample window: K samples of dt_s each.
struct Window {
  int K = 1;  ///< Samples in the window.
  double dt_s = 60.0;  ///< The time of one sample (s).
};

/// translational acceleration a(t) = A sin(w t + phase) d (earth)
struct Translation {
  double amplitude_m_s2 = 0.0;  ///< Amplitude A (m/s^2).
  double omega_rad_s = 0.0;  ///< Angular frequency w (rad/s).
  double phase_rad = 0.0;  ///< Phase (rad).
  Vec3 direction_earth = Vec3::UnitY();  ///< The direction d of the acceleration, in the earth frame (unit vector).
};

/// Section 5.1.1: about every tenth value replaced
struct NonGaussianNoise {
  double probability = 0.1;  ///< The chance that a value is replaced.
  double mean_rad = 0.0;  ///< Mean of a replaced value (rad).
  double sd_rad = 0.0;  ///< Standard deviation of a replaced value (rad).
  double step_s = 0.1;  ///< The time between candidate replacements (s).
};

/// The laboratory of Section 5.1.1: the pier's motion, its noise and the body's static misalignment.
struct Laboratory {
  LabMotion motion;  ///< The pier's low-frequency motions (harmonic tilts and their rates).
  /// The body's static misalignment from its nominal orientation, drawn per trial (rms about
  /// E and N, and about U). The source's body sat at its nominal orientation: 0.
  ///@{
  /// rms tilt about E and N, and rms azimuth about U (rad).
  double static_tilt_rad = 0.0, static_azimuth_rad = 0.0;
  ///@}
  DataPhase data_phase = DataPhase::kCentred;  ///< Where the data window lies in the motion.
  GaussMarkov hf;  ///< per axis (north-south, east-west)
  NonGaussianNoise nongaussian;  ///< The non-Gaussian part of the HF noise, for runs with the non-Gaussian noise kind.
  std::vector<Translation> translation;  ///< Translational accelerations of the pier, summed.
};

/// The simulated instruments: their noise, quantization and calibration errors.
struct Sensors {
  GaussMarkov gyro_noise;   ///< per body axis, rad/s
  GaussMarkov accel_noise;  ///< per body axis, m/s^2
  QuantizationMode quantization_mode = QuantizationMode::kPerInterval;  ///< Per-interval rounding or pulse counters.
  bool gyro_senses_lab_rotation = false;  ///< Whether the gyros sense the laboratory's angular rates (the source's did not).
  std::optional<InstrumentSpec> calibration_errors;  ///< coefficient errors drawn from its one-sigmas
  std::string calibration_errors_file;  ///< The file the calibration errors were read from ("" when none).
};

/// One LF motion of the estimators' prior model: a stationary stochastic oscillator about a
/// horizontal axis (docs/simulation.md). By default the lab's own harmonic motions (damping 0).
struct PriorMotion {
  double sigma_rad = 0.0;  ///< rms tilt (a harmonic of amplitude A: A / sqrt 2)
  double omega_rad_s = 0.0;  ///< Its angular frequency (rad/s).
  double damping_ratio = 0.0;  ///< Its damping ratio (0: harmonic).
  Vec3 axis_earth = Vec3::UnitY();  ///< The horizontal axis of the tilt, in the earth frame (unit vector).
};

/// What the estimators assume of the laboratory (docs/simulation.md).
struct EstimatorPrior {
  std::vector<PriorMotion> motion;  ///< The LF motions the prior model holds.
  bool motion_given = false;  ///< false: taken from the laboratory's LF motion
  double tilt_sigma_rad = 0.0;        ///< the prior's static misalignment about E and N
  double azimuth_sigma_rad = 0.0;     ///< static misalignment about U
  double gravity_sigma_m_s2 = 0.0;    ///< |g| uncertainty of the prior
  double earth_rate_sigma_rad_s = 0.0;  ///< Earth-rate uncertainty of the prior (rad/s).
  int asymptotic_steps = 3;  ///< C-asymptotic: windows after which the gain is frozen
  /// Where the static part of the prior is centred (estimation.prior_centre).
  enum class Centre {
    /// A nominal orientation off the trial's true one by a rotation drawn per trial from the prior's
    /// own widths (tilt_sigma_rad, azimuth_sigma_rad), as a laboratory's nominal setting is not its
    /// true one: the default.
    kDrawn,
    /// The nominal orientation T0 itself, which is the truth when the laboratory's static
    /// misalignment is 0: the prior then knows the truth to its width, and B, C and E gain what no
    /// laboratory has.
    kNominal
  };
  Centre centre = Centre::kDrawn;  ///< Where the prior is centred (estimation.prior_centre: drawn or nominal).
};

/// One sweep: every combination of its estimators, orientations, windows, quantizations, word lengths and noises.
struct Run {
  std::vector<Estimator> estimators;  ///< The estimators run on each trial's data.
  std::vector<Orientation> orientations;  ///< The body orientations.
  std::vector<Window> windows;  ///< The sample windows.
  std::vector<Quantization> quantizations;  ///< The readout quantizations.
  std::vector<int> word_bits;  ///< 0 = unrestricted (double precision)
  std::vector<HfNoiseKind> noises;  ///< The HF noise kinds.
  int steps = 1;  ///< consecutive windows; iterative estimators carry their posterior
};

/// A simulation configuration (isu.simulate-config/1): the laboratory, the sensors, the prior and the runs.
struct SimConfig {
  std::string name;  ///< The configuration's name (a preset's file name).
  std::string description;  ///< One line on what it simulates.
  Earth earth = Earth::source_default();  ///< The site: latitude, earth rate and gravity.
  Laboratory lab;  ///< The laboratory.
  Sensors sensors;  ///< The instruments.
  EstimatorPrior prior;  ///< The estimators' prior model.
  double prediction_delay_s = 1.0;  ///< The time from the end of the data to the alignment's use (s).
  Vec3 mirror1_body = Vec3::UnitX();  ///< level alignment: the mirror whose azimuth is read
  WordRounding word_rounding = WordRounding::kTruncate;  ///< How a finite word length treats the low bits.
  std::vector<Run> runs;  ///< The sweeps.
  int trials = 10;  ///< Trials per scenario (1 to 1e8).
  std::uint64_t seed = 1;  ///< The seed of the trials' random streams: the same seed gives the same results.
  /// The limits a run's estimate (estimate_simulation) is held to before it starts: the memory of
  /// its results and its work, in trial-intervals (one trial through one interval of one scenario,
  /// each estimator and word length counted; about 1e7 a second on one core of the CI machine).
  double max_memory_bytes = 8.0 * (1u << 30);
  double max_work_units = 1e11;  ///< Most trial-intervals a run may take.

  /// The earth within its limits, 1 to 1e8 trials, at least one run, and in every run at least
  /// one estimator, orientation (right-handed orthonormal T), window (K 1..1000, dt > 0),
  /// quantization (quanta >= 0), word length (0, or 2 to 53 bits) and noise, and 1 to 100000 steps;
  /// `why` names the field (SimConfig.runs[0].windows[1].dt_s, ...). Every window's dt is from
  /// 1e-3 s to 1e7 s and gives at most kMaxNongaussianSubsteps non-Gaussian substeps.
  /// run_simulation calls it first, then checks simulation_over_limits for its block of trials.
  bool IsValid(std::string* why) const;
};

/// What a run of `trials` trials will take, counted from the configuration before anything is
/// allocated (docs/hardening.md, "Input limits"): the results' memory and the work in trial-intervals.
struct SimEstimate {
  double result_count = 0;   ///< rows of the output: scenario x estimator x word length x step
  double memory_bytes = 0;   ///< of the per-trial errors and the rows
  double work_units = 0;     ///< trial-intervals, with the non-Gaussian noise's substeps
  double largest_substeps = 0;  ///< non-Gaussian substeps in one interval (dt / step)
};
/// The estimate of a run of `trials` trials of `config`.
SimEstimate estimate_simulation(const SimConfig& config, int trials);
/// "" when a run of `trials` trials is within the configuration's max_memory_bytes and max_work_units;
/// else the message, naming the estimate, the limit and what to reduce. run_simulation checks it for
/// its block of trials (a shard counts only its own).
std::string simulation_over_limits(const SimConfig& config, int trials);
/// The most non-Gaussian substeps one interval may have (dt / lab.nongaussian.step_s).
inline constexpr double kMaxNongaussianSubsteps = 1e6;

/// The source's laboratory and sensors (Section 5.1.1) with the nominal quantization.
SimConfig default_sim_config();

/// The prior that knows the laboratory's harmonic motions but not their phase.
std::vector<PriorMotion> prior_from_laboratory(const LabMotion& motion);

/// Parses an isu.simulate-config/1 object strictly; `path` names it in an InputError.
SimConfig parse_sim_config(const nlohmann::json& j, const std::string& path);
/// Reads an isu.simulate-config/1 file strictly; an InputError names `field` and the key.
SimConfig load_sim_config(const std::string& file, const std::string& field = "config");

/// cases/simulate/NAME.json, searched in `presets_dir` (or the default places).
std::string preset_path(const std::string& name, const std::string& presets_dir = "", const std::string& field = "preset");
/// The names of the presets in `presets_dir` (or the default places), sorted.
std::vector<std::string> preset_names(const std::string& presets_dir = "");

/// The kind's code in the output: "G" (Gaussian) or "NG" (non-Gaussian).
std::string hf_noise_code(HfNoiseKind k);

}  // namespace isu
