#pragma once
// The Allan analysis of a static log (docs/lab-data.md, "Allan deviation from data"): each channel's
// overlapping Allan deviation and fitted IEEE Std 952 terms, and those terms as an instrument spec
// (each channel's datasheet noise on its instrument: gx on gyro 1, ..., az on accelerometer 3, the
// source mounting's input axes B1, B2, B3) and as a spectra file (each kind's terms, the root mean
// square over its three channels). A log in counts is turned into units first by a calibration's
// triads (physical = matrix (raw - bias)); without one only the deviation in counts is given.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "imu_log/allan.h"
#include "imu_log/imu_log.h"
#include "models/instrument_spec.h"

namespace isu {

struct RawToPhysical {
  Eigen::Matrix3d gyro_matrix = Eigen::Matrix3d::Identity(), accel_matrix = Eigen::Matrix3d::Identity();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero(), accel_bias = Eigen::Vector3d::Zero();
  std::string source;
};
// The "triads" block of an isu.calibration/1 file (isu calibrate --log --out): InputError naming the field.
RawToPhysical raw_to_physical_from_calibration(const std::string& path, const std::string& field);

struct ChannelAllan {
  std::string name;  // gx gy gz ax ay az
  bool gyro = true;
  std::string unit;  // rad/s, m/s^2, counts
  std::vector<AllanPoint> points;
  AllanFit fit;
};

struct AllanAnalysis {
  std::string source;
  double tau0_s = 0.0, duration_s = 0.0;
  bool physical = true;  // SI units (the log's, or through a calibration)
  std::vector<ChannelAllan> channels;
};

// `channels`: names among gx gy gz ax ay az (empty: all six). `start_s`, `end_s`: the part of the log
// to use (it must be still there), from its first sample when empty.
AllanAnalysis analyse_allan(const ImuLog& log, const std::vector<std::string>& channels, const std::optional<RawToPhysical>& calibration,
                            std::optional<double> start_s = {}, std::optional<double> end_s = {});

nlohmann::json allan_to_json(const AllanAnalysis& a);
// InputError when the analysis is in counts (no units to give a spec).
InstrumentSpec allan_noise_spec(const AllanAnalysis& a);
nlohmann::json allan_spectra_json(const AllanAnalysis& a);

}  // namespace isu
