// A datasheet block of the instrument spec: today's vocabulary mapped onto the Chart 6-1 terms
// (docs/instrument-spec.md, "From a datasheet"). Every datasheet value is taken as a one-sigma.
//   bias_repeatability            -> bias (R, D0)
//   scale_factor                  -> scale_factor
//   misalignment (non_orthogonality) -> both misalignment angles of each input axis
//   g_sensitivity (gyro)          -> unbalance B_I, B_O, B_S on the gyro's own axes
//   g2_sensitivity (gyro)         -> every compliance term C_II, C_SS, C_IS, C_OS, C_IO
//   noise terms                   -> spec.noise (the spectra caltime and the budget integrate)
#include <cmath>
#include <nlohmann/json.hpp>

#include "models/datasheet_noise.h"
#include "models/input_error.h"
#include "models/spec_fields.h"
#include "models/units.h"

namespace isu::spec_fields {
namespace {

void set_sigma(InstrumentSpec& spec, int flat, double v, const JsonObject& d, const std::string& key,
               const std::vector<std::string>& set_by) {
  if (!set_by[std::size_t(flat)].empty())
    throw InputError(d.path(key), coefficient_name(flat) + " is also given by " + set_by[std::size_t(flat)] +
                                      "; allowed: a term given once, in one_sigma or in the datasheet");
  spec.one_sigma[flat] = v;
}

// The g-sensitivity of one gyro on its own axes (I, O, S): a number applies to all three; a vector
// is [I, O, S] ("g_sensitivity_axes": "instrument", the default) or [B1, B2, B3] ("body"), each a
// one-sigma of an independent term, so that on the gyro's axes sigma_I^2 = sum_j (I_j sigma_j)^2.
Vec3 g_sensitivity_on_gyro_axes(const JsonObject& d, const GyroAxes& axes) {
  const auto& raw = d.raw("g_sensitivity");
  const char* examples = "3 deg/h/g";
  if (!raw.is_array()) {
    const double v = d.get_non_negative_quantity("g_sensitivity", dim::kRatePerAccel, examples);
    if (d.has("g_sensitivity_axes"))
      throw InputError(d.path("g_sensitivity_axes"), "a single g_sensitivity applies to every axis; allowed: g_sensitivity_axes with a "
                                                     "vector of three g-sensitivities");
    return Vec3::Constant(v);
  }
  if (raw.size() != 3) throw InputError(d.path("g_sensitivity"), "expected one value or three, got " + json_excerpt(raw));
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    const nlohmann::json one = {{"v", raw[std::size_t(k)]}};
    v[k] = JsonObject(one, d.path("g_sensitivity[" + std::to_string(k) + "]")).get_non_negative_quantity("v", dim::kRatePerAccel, examples);
  }
  const std::string frame = d.has("g_sensitivity_axes") ? d.get_string("g_sensitivity_axes") : "instrument";
  if (frame == "instrument") return v;
  if (frame != "body")
    throw InputError(d.path("g_sensitivity_axes"), "\"" + excerpt(frame) + "\"; allowed: instrument ([I, O, S]) or body ([B1, B2, B3])");
  const Vec3 body_var = v.cwiseProduct(v);
  return Vec3(std::sqrt(axes.input.cwiseProduct(axes.input).dot(body_var)),
              std::sqrt(axes.output.cwiseProduct(axes.output).dot(body_var)),
              std::sqrt(axes.spin.cwiseProduct(axes.spin).dot(body_var)));
}

}  // namespace

void apply_datasheet(InstrumentSpec& spec, InstrumentKind kind, const JsonObject& d, int first, int last,
                     const std::vector<std::string>& set_by) {
  const bool gyro = kind == InstrumentKind::kGyro;
  std::vector<std::string> keys = datasheet_noise_keys(gyro);
  for (const char* k : {"bias_repeatability", "scale_factor", "scale_factor_asymmetry", "misalignment", "non_orthogonality", "comment"})
    keys.push_back(k);
  keys.push_back("resolution");  // read with the pulse output (instrument_spec_reader.cc), kind level only
  if (gyro)
    for (const char* k : {"g_sensitivity", "g_sensitivity_axes", "g2_sensitivity"}) keys.push_back(k);
  if (first == last && d.has("resolution"))
    throw InputError(d.path("resolution"), "the resolution sets the pulse weight, which all three instruments share; allowed: in the "
                                           "kind's own datasheet block");
  d.allow_only(keys);
  if (d.has("scale_factor_asymmetry"))
    throw InputError(d.path("scale_factor_asymmetry"), std::string("the Chart 6-1 ") + kind_name(kind) +
                                                           " model has no scale-factor asymmetry term, so it cannot be budgeted; "
                                                           "allowed: leave it out (isu says so here rather than drop it unseen)");
  if (d.has("misalignment") && d.has("non_orthogonality"))
    throw InputError(d.path("non_orthogonality"), "the same term as \"misalignment\", given twice; allowed: one of the two names");

  const DatasheetNoise noise = read_datasheet_noise(d, gyro);
  const double bias = d.has("bias_repeatability")
                          ? d.get_non_negative_quantity("bias_repeatability", gyro ? dim::kAngularRate : dim::kAcceleration,
                                                        gyro ? "0.5 deg/h" : "50 ug")
                          : -1.0;
  const double sf = d.has("scale_factor") ? d.get_non_negative_quantity("scale_factor", dim::kNone, "300 ppm") : -1.0;
  const std::string mis_key = d.has("non_orthogonality") ? "non_orthogonality" : "misalignment";
  const double mis = d.has(mis_key) ? d.get_non_negative_quantity(mis_key, dim::kAngle, "0.05 mrad") : -1.0;
  const double g2 = gyro && d.has("g2_sensitivity") ? d.get_non_negative_quantity("g2_sensitivity", dim::kRatePerAccel2, "0.1 deg/h/g^2") : -1.0;
  if (!d.has("g_sensitivity") && d.has("g_sensitivity_axes"))
    throw InputError(d.path("g_sensitivity_axes"), "names the axes of a g_sensitivity that is not given; allowed: with g_sensitivity");

  for (int i = first; i <= last; ++i) {
    const int offset = gyro ? 0 : 3;
    // A kind-level block sets every instrument's noise; an instrument's own block replaces only the
    // terms it gives.
    DatasheetNoise& n = spec.noise[std::size_t(offset + i)];
    if (first != last) n = noise;
    else {
      if (d.has("random_walk") || d.has(gyro ? "angle_random_walk" : "velocity_random_walk")) n.random_walk = noise.random_walk;
      if (d.has("bias_instability")) {
        n.bias_instability = noise.bias_instability;
        n.bias_instability_corner_hz = noise.bias_instability_corner_hz;
        n.bias_instability_low_corner_hz = noise.bias_instability_low_corner_hz;
        n.bias_instability_correlation_time_s = noise.bias_instability_correlation_time_s;
      }
      if (d.has("rate_random_walk") || d.has("acceleration_random_walk")) n.rate_random_walk = noise.rate_random_walk;
      if (d.has("quantization")) {
        n.quantization = noise.quantization;
        n.sample_time_s = noise.sample_time_s;
      }
    }
    const auto flat = [&](int term) { return flat_index(kind, i, term); };
    if (bias >= 0.0) set_sigma(spec, flat(gyro ? int(kGyroBias) : int(kAccelBias)), bias, d, "bias_repeatability", set_by);
    if (sf >= 0.0) set_sigma(spec, flat(gyro ? int(kGyroScaleFactor) : int(kAccelScaleFactor)), sf, d, "scale_factor", set_by);
    if (mis >= 0.0)
      for (int t : gyro ? std::vector<int>{kGyroMisalignmentS, kGyroMisalignmentO} : std::vector<int>{kAccelMisalignment1, kAccelMisalignment2})
        set_sigma(spec, flat(t), mis, d, mis_key, set_by);
    if (!gyro) continue;
    if (d.has("g_sensitivity")) {
      const Vec3 b = g_sensitivity_on_gyro_axes(d, spec.mounting.gyro[std::size_t(i)]);
      set_sigma(spec, flat(kGyroUnbalanceI), b[0], d, "g_sensitivity", set_by);
      set_sigma(spec, flat(kGyroUnbalanceO), b[1], d, "g_sensitivity", set_by);
      set_sigma(spec, flat(kGyroUnbalanceS), b[2], d, "g_sensitivity", set_by);
    }
    if (g2 >= 0.0)
      for (int t : {kGyroComplianceII, kGyroComplianceSS, kGyroComplianceIS, kGyroComplianceOS, kGyroComplianceIO})
        set_sigma(spec, flat(t), g2, d, "g2_sensitivity", set_by);
  }
}

}  // namespace isu::spec_fields
