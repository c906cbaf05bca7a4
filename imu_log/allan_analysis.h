#pragma once
/// \file
/// The Allan analysis of a static log (docs/lab-data.md, "Allan deviation from data"): each channel's
/// overlapping Allan deviation and fitted IEEE Std 952 terms, and those terms as an instrument spec
/// (each channel's datasheet noise on its instrument: gx on gyro 1, ..., az on accelerometer 3, the
/// source mounting's input axes B1, B2, B3) and as a spectra file (each kind's terms, the root mean
/// square over its three channels). A log in counts is turned into units first by a calibration's
/// triads (physical = matrix (raw - bias)); without one only the deviation in counts is given.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>  // the readers and writers here take and give JSON; their files include json.hpp

#include "imu_log/allan.h"
#include "imu_log/imu_log.h"
#include "models/instrument_spec.h"

namespace isu {

/// A calibration's triads that turn a log's counts into physical units: physical = matrix (raw - bias).
struct RawToPhysical {
  ///@{
  /// The gyros' and the accelerometers' T K (physical per raw unit).
  Eigen::Matrix3d gyro_matrix = Eigen::Matrix3d::Identity(), accel_matrix = Eigen::Matrix3d::Identity();
  ///@}
  ///@{
  /// The gyros' and the accelerometers' biases (raw units).
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero(), accel_bias = Eigen::Vector3d::Zero();
  ///@}
  std::string source;  ///< The calibration file it came from.
  ///@{
  /// the units of the log it was calibrated from ("" when not recorded)
  std::string gyro_raw_unit, accel_raw_unit;
  ///@}
  std::string frame;                          ///< the calibrated frame, in words
};
/// The "triads" block of an isu.calibration/1 file (isu calibrate --log --out): InputError naming the field.
RawToPhysical raw_to_physical_from_calibration(const std::string& path, const std::string& field);
/// The same from the calibration's JSON, `label` naming it in messages.
RawToPhysical raw_to_physical_from_json(const nlohmann::json& calibration, const std::string& label);

/// One channel's Allan analysis.
struct ChannelAllan {
  std::string name;  ///< gx gy gz ax ay az
  bool gyro = true;  ///< Whether it is a gyro channel.
  std::string unit;  ///< rad/s, m/s^2, counts
  std::vector<AllanPoint> points;  ///< the overlapping Allan deviation at octave tau: what the fit uses
  AllanFit fit;  ///< The fitted IEEE Std 952 terms and their intervals.
  /// Each deviation asked for, at the tau set asked for (AllanOptions).
  std::vector<std::pair<Deviation, std::vector<AllanPoint>>> deviations;
};

/// What to compute: the deviations (oadev, mdev, ohdev, totdev), their tau set and the intervals'
/// confidence (two-sided; 0.683 is one sigma).
struct AllanOptions {
  std::vector<Deviation> deviations = {Deviation::kOverlappingAllan};  ///< The deviations to compute.
  TauSet taus = TauSet::kOctave;  ///< Their tau set: octave, decade, all or many.
  double confidence = 0.683;  ///< The intervals' two-sided confidence, 0 to 1.
  /// A log that moves is refused (the Allan deviation of a turn is no instrument's noise): false
  /// analyses it anyway (--allow-motion).
  bool refuse_motion = true;
  bool IsValid(std::string* why) const;  ///< names the field: AllanOptions.confidence, ...
};

/// The Allan analysis of a log: each channel's deviations and fitted terms.
struct AllanAnalysis {
  std::string source;  ///< The log analysed.
  AllanOptions options;  ///< The options it was computed with.
  ///@{
  /// The sample time and the duration of the part analysed (s).
  double tau0_s = 0.0, duration_s = 0.0;
  ///@}
  bool physical = true;  ///< SI units (the log's, or through a calibration)
  std::vector<ChannelAllan> channels;  ///< The channels analysed.
};

/// The spans of a part of a log that move: where the moving variance norm (over 2 s, or a tenth of
/// the part when shorter) of the accelerometers or of the gyros exceeds ten times its median over the
/// part; spans closer than a window merged. Times in s.
std::vector<std::pair<double, double>> moving_spans(const ImuLog& log, std::size_t begin, std::size_t end);

/// `channels`: names among gx gy gz ax ay az (empty: all six). `start_s`, `end_s`: the part of the log
/// to use (it must be still there), from its first sample when empty.
AllanAnalysis analyse_allan(const ImuLog& log, const std::vector<std::string>& channels, const std::optional<RawToPhysical>& calibration,
                            std::optional<double> start_s = {}, std::optional<double> end_s = {}, const AllanOptions& options = {});

/// The analysis as isu.allan/1.
nlohmann::json allan_to_json(const AllanAnalysis& a);
/// InputError when the analysis is in counts (no units to give a spec).
InstrumentSpec allan_noise_spec(const AllanAnalysis& a);
/// The fitted terms as an isu.spectra/1 document. InputError when the analysis is in counts.
nlohmann::json allan_spectra_json(const AllanAnalysis& a);
/// The fitted noise as the imu.yaml Kalibr and allan_variance_ros write (each kind's random walk and
/// rate random walk, the root mean square over its channels, SI per sqrt(Hz); update_rate), which
/// isu import-noise reads back. A term the log does not resolve is written with its fitted value and
/// a comment saying so. InputError when the analysis is in counts.
std::string allan_kalibr_yaml(const AllanAnalysis& a);

}  // namespace isu
