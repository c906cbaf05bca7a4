#pragma once
// The imu.yaml that Kalibr (kalibr_allan / the IMU noise model) and allan_variance_ros write:
//   accelerometer_noise_density  sigma_a   m/s^2/sqrt(Hz)   -> accelerometer velocity_random_walk (m/s/sqrt(s))
//   accelerometer_random_walk    sigma_ba  m/s^3/sqrt(Hz)   -> accelerometer acceleration_random_walk (m/s^2/sqrt(s))
//   gyroscope_noise_density      sigma_g   rad/s/sqrt(Hz)   -> gyro angle_random_walk (rad/sqrt(s))
//   gyroscope_random_walk        sigma_bg  rad/s^2/sqrt(Hz) -> gyro rate_random_walk (rad/s/sqrt(s))
//   update_rate                  Hz (kept as the sample time: 1 / update_rate)
// The densities are continuous-time and two-sided (E[n(t) n(t + s)] = sigma^2 delta(s)), which is
// IEEE Std 952's N and K: the values carry over unchanged, and isu's one-sided spectra are 2 N^2 and
// 2 (K / 2 pi)^2 / f^2. Kalibr's discrete-time sigmas (sigma / sqrt(dt), sigma sqrt(dt)) are not what
// the file holds. docs/instrument-spec.md, "From a Kalibr or allan_variance_ros YAML".
#include <optional>
#include <string>

#include "models/instrument_spec.h"

namespace isu {

// The terms a YAML gives (SI), each absent when the file has no such key.
struct YamlNoiseTerms {
  std::optional<double> gyro_random_walk, gyro_rate_random_walk, accel_random_walk, accel_rate_random_walk;
};
YamlNoiseTerms read_noise_yaml_terms(const std::string& path, const std::string& field);

// The noise terms of the YAML at `path` put into `base`: each term the YAML gives replaces the
// base's for every instrument of its kind; the base's other terms (bias instability, quantization:
// the YAML has none) stay. Known keys besides the noise terms
// (rostopic, T_i_b, time_offset, model) are read and left; any other key, a value that is not a
// number zero or more (update_rate above 0), and a YAML that does not parse are InputErrors naming
// the file, the key and the value.
InstrumentSpec spec_from_noise_yaml(const std::string& path, const InstrumentSpec& base, const std::string& field);

// A spec with the YAML's noise and nothing else: every Chart 6-1 one-sigma zero, no pulse output,
// the source's mounting. What `--spec imu.yaml` reads.
InstrumentSpec noise_only_spec_from_yaml(const std::string& path, const std::string& field);

// Whether a spec path names a YAML file (.yaml or .yml).
bool is_yaml_path(const std::string& path);

}  // namespace isu
