#include "models/datasheet_noise.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/units.h"

namespace isu {
namespace {

struct Names {
  const char* random_walk;  // the datasheet's own name of the white-noise term
  const char* rate_random_walk;
};
Names names(bool gyro) {
  return gyro ? Names{"angle_random_walk", "rate_random_walk"} : Names{"velocity_random_walk", "acceleration_random_walk"};
}

// The value under the generic key or under the datasheet's name, refused when both are given.
bool pick(const JsonObject& d, const char* generic, const char* alias, std::string& key) {
  const bool a = d.has(generic), b = alias && std::string(alias) != generic && d.has(alias);
  if (a && b)
    throw InputError(d.path(alias), std::string("the same term as \"") + generic + "\", given twice; allowed: one of the two names");
  key = b ? alias : generic;
  return a || b;
}

std::string text(double v, const char* unit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g %s", v, unit);
  return buf;
}

}  // namespace

std::vector<std::string> datasheet_noise_keys(bool gyro) {
  const Names n = names(gyro);
  std::vector<std::string> keys = {"random_walk", n.random_walk, "bias_instability", "bias_instability_corner",
                                   "bias_instability_low_corner", "bias_instability_correlation_time", "rate_random_walk",
                                   "quantization", "sample_time"};
  if (!gyro) keys.push_back(n.rate_random_walk);
  return keys;
}

bool has_noise(const DatasheetNoise& n) {
  return n.random_walk > 0.0 || n.bias_instability > 0.0 || n.rate_random_walk > 0.0 || n.quantization > 0.0;
}

DatasheetNoise read_datasheet_noise(const JsonObject& d, bool gyro) {
  const Names nm = names(gyro);
  DatasheetNoise n;
  std::string key;
  if (pick(d, "random_walk", nm.random_walk, key))
    n.random_walk = d.get_non_negative_quantity(key, gyro ? dim::kAngleRandomWalk : dim::kVelocityRandomWalk,
                                                gyro ? "0.005 deg/sqrt(h), rad/s/sqrt(Hz)" : "0.02 m/s/sqrt(h), m/s^2/sqrt(Hz)");
  if (d.has("bias_instability"))
    n.bias_instability = d.get_non_negative_quantity("bias_instability", gyro ? dim::kAngularRate : dim::kAcceleration,
                                                     gyro ? "0.003 deg/h" : "10 ug");
  if (d.has("bias_instability_corner"))
    n.bias_instability_corner_hz = d.get_positive_quantity("bias_instability_corner", dim::kFrequency, "1 Hz");
  if (d.has("bias_instability_low_corner"))
    n.bias_instability_low_corner_hz = d.get_positive_quantity("bias_instability_low_corner", dim::kFrequency, "1e-5 Hz");
  if (n.bias_instability_low_corner_hz >= n.bias_instability_corner_hz)
    throw InputError(d.path(d.has("bias_instability_low_corner") ? "bias_instability_low_corner" : "bias_instability_corner"),
                     format_si(n.bias_instability_low_corner_hz, dim::kFrequency) + " to " +
                         format_si(n.bias_instability_corner_hz, dim::kFrequency) +
                         "; allowed: bias_instability_low_corner below bias_instability_corner");
  if (d.has("bias_instability_correlation_time")) {
    n.bias_instability_correlation_time_s = d.get_positive_quantity("bias_instability_correlation_time", dim::kTime, "100 s");
    // A Markov process has its own spectrum shape: the flicker corners would then mean nothing.
    for (const char* corner : {"bias_instability_corner", "bias_instability_low_corner"})
      if (d.has(corner))
        throw InputError(d.path(corner), "a bias instability with a correlation time is a first-order Markov process and takes no "
                                         "flicker corner; allowed: bias_instability_correlation_time, or the corners, not both");
  }
  if (pick(d, "rate_random_walk", gyro ? nullptr : nm.rate_random_walk, key))
    n.rate_random_walk = d.get_non_negative_quantity(key, gyro ? dim::kRateRandomWalk : dim::kAccelRandomWalk,
                                                     gyro ? "0.001 deg/h/sqrt(h), rad/s^2/sqrt(Hz)" : "1 ug/sqrt(h), m/s^3/sqrt(Hz)");
  if (d.has("quantization"))
    n.quantization = d.get_non_negative_quantity("quantization", gyro ? dim::kAngle : dim::kVelocity, gyro ? "1 arcsec" : "1e-4 m/s");
  if (d.has("sample_time")) n.sample_time_s = d.get_positive_quantity("sample_time", dim::kTime, "0.01 s");
  if (n.quantization > 0.0 && !(n.sample_time_s > 0.0))
    throw InputError(d.path("quantization"), "quantization noise needs its sample time; allowed: with \"sample_time\" (e.g. \"0.01 s\")");
  return n;
}

nlohmann::json datasheet_noise_to_json(const DatasheetNoise& n, bool gyro) {
  nlohmann::json j = nlohmann::json::object();
  const Names nm = names(gyro);
  if (n.random_walk > 0.0)
    j[nm.random_walk] = gyro ? text(n.random_walk / (unit::kDeg / std::sqrt(unit::kHour)), "deg/sqrt(h)")
                             : text(n.random_walk * std::sqrt(unit::kHour), "m/s/sqrt(h)");
  if (n.bias_instability > 0.0) {
    j["bias_instability"] = gyro ? text(n.bias_instability / unit::kDegPerHour, "deg/h")
                                 : text(n.bias_instability / (1e-6 * unit::kStandardGravity), "ug");
    if (n.bias_instability_correlation_time_s > 0.0) {
      j["bias_instability_correlation_time"] = text(n.bias_instability_correlation_time_s, "s");
    } else {
      j["bias_instability_corner"] = text(n.bias_instability_corner_hz, "Hz");
      j["bias_instability_low_corner"] = text(n.bias_instability_low_corner_hz, "Hz");
    }
  }
  if (n.rate_random_walk > 0.0)
    j[nm.rate_random_walk] = gyro ? text(n.rate_random_walk / (unit::kDegPerHour / std::sqrt(unit::kHour)), "deg/h/sqrt(h)")
                                  : text(n.rate_random_walk / (1e-6 * unit::kStandardGravity / std::sqrt(unit::kHour)), "ug/sqrt(h)");
  if (n.quantization > 0.0) {
    j["quantization"] = gyro ? text(n.quantization / unit::kArcsec, "arcsec") : text(n.quantization, "m/s");
    j["sample_time"] = text(n.sample_time_s, "s");
  }
  return j;
}

}  // namespace isu
