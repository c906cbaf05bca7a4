// Writing an instrument spec as JSON, in the input format (display units), for the budget's
// "inputs" and the calibrated spec.
#include <cstdio>
#include <string>
#include <nlohmann/json.hpp>

#include "models/datasheet_noise.h"
#include "models/instrument_spec.h"
#include "models/spec_fields.h"
#include "models/units.h"

namespace isu {
using spec_fields::flat_index;
namespace {

std::string format_quantity(double si, const TermInfo& info) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g %s", si / info.display_unit_si, info.display_unit);
  std::string s(buf);
  if (std::string(info.display_unit) == "1") s = s.substr(0, s.size() - 2);
  return s;
}

std::string format_angle_arcsec(double rad) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g arcsec", rad / unit::kArcsec);
  return buf;
}

}  // namespace

nlohmann::json spec_to_json(const InstrumentSpec& spec) {
  nlohmann::json j;
  j["schema"] = "isu.instrument/1";
  j["name"] = spec.name;
  auto vec = [](const Vec3& v) { return nlohmann::json::array({v[0], v[1], v[2]}); };
  for (InstrumentKind kind : {InstrumentKind::kGyro, InstrumentKind::kAccelerometer}) {
    nlohmann::json block;
    char buf[64];
    const bool gyro = kind == InstrumentKind::kGyro;
    // Without a pulse output the weight is bookkeeping (kNominal...) and is not written.
    if (gyro && spec.gyro_pulse_output) {
      std::snprintf(buf, sizeof buf, "%.10g arcsec/pulse", spec.gyro_pulse_weight_rad / unit::kArcsec);
      block["pulse_weight"] = buf;
      std::snprintf(buf, sizeof buf, "%.10g pulse", spec.gyro_quantization_pulses);
      block["quantization"] = buf;
    } else if (!gyro && spec.accel_pulse_output) {
      std::snprintf(buf, sizeof buf, "%.10g pulses/s/g", spec.accel_pulses_per_s_per_mps2 * unit::kStandardGravity);
      block["pulse_weight"] = buf;
      std::snprintf(buf, sizeof buf, "%.10g pulses", spec.accel_quantization_pulses);
      block["quantization"] = buf;
    }
    // The noise terms, each instrument's own (the calibration terms of a datasheet are one-sigmas below).
    const int offset = gyro ? 0 : 3;
    nlohmann::json instruments = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) {
      nlohmann::json inst, nominal, sigma, bound;
      for (int t = 0; t < term_count(kind); ++t) {
        const int f = flat_index(kind, i, t);
        const TermInfo& info = term_info(kind, t);
        nominal[info.name] = format_quantity(spec.nominal[f], info);
        sigma[info.name] = format_quantity(spec.one_sigma[f], info);
        bound[info.name] = format_quantity(spec.effective_bound(f), info);
      }
      if (kind == InstrumentKind::kGyro) {
        const auto& a = spec.mounting.gyro[std::size_t(i)];
        inst["mounting"] = {{"input", vec(a.input)}, {"spin", vec(a.spin)}, {"output", vec(a.output)}};
      } else {
        const auto& a = spec.mounting.accel[std::size_t(i)];
        inst["mounting"] = {{"input", vec(a.input)}, {"cross", {vec(a.cross1), vec(a.cross2)}}};
      }
      if (has_noise(spec.noise[std::size_t(offset + i)]))
        inst["datasheet"] = datasheet_noise_to_json(spec.noise[std::size_t(offset + i)], gyro);
      inst["nominal"] = nominal;
      inst["one_sigma"] = sigma;
      inst["bound"] = bound;
      instruments.push_back(inst);
    }
    block["instruments"] = instruments;
    j[kind_name(kind)] = block;
  }
  j["autocollimator"] = {
      {"one_sigma", {{"azimuth", format_angle_arcsec(spec.autocollimator_azimuth_sigma_rad)},
                     {"zenith", format_angle_arcsec(spec.autocollimator_zenith_sigma_rad)}}},
      {"bound", {{"azimuth", format_angle_arcsec(spec.autocollimator_azimuth_bound())},
                 {"zenith", format_angle_arcsec(spec.autocollimator_zenith_bound())}}}};
  j["mirrors"] = {{"M1", vec(spec.mirror1_body)}, {"M2", vec(spec.mirror2_body)}};
  if (const auto held = spec.held_names(); !held.empty()) j["held"] = held;
  if (!spec.correlations.empty()) {
    nlohmann::json c = nlohmann::json::array();
    for (const auto& corr : spec.correlations)
      c.push_back({{"a", coefficient_name(corr.a)}, {"b", coefficient_name(corr.b)}, {"rho", corr.rho}});
    j["correlations"] = c;
  }
  return j;
}

}  // namespace isu
