#include "calibration/calibration_data.h"
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/units.h"
#include "models/version.h"

namespace isu {

namespace {
// Counters and pulse totals: whole numbers a double holds exactly stay below 9e15.
constexpr double kMaxCount = 1e15;
}  // namespace

nlohmann::json parameters_to_json(const Eigen::VectorXd& v, const char* value_key) {
  nlohmann::json arr = nlohmann::json::array();
  for (int i = 0; i < kCoefficientCount; ++i)
    arr.push_back({{"name", coefficient_name(i)}, {"unit", coefficient_info(i).display_unit}, {value_key, v[i]}});
  return arr;
}

Eigen::VectorXd parameters_from_json(const nlohmann::json& j, const std::string& label) {
  const nlohmann::json* arr = &j;
  if (j.is_object() && j.contains("parameters")) arr = &j.at("parameters");
  if (!arr->is_array()) throw InputError(label, "expected a list of parameters [{\"name\", \"value\"}] (or {\"parameters\": [...]})");
  Eigen::VectorXd v = Eigen::VectorXd::Zero(kCoefficientCount);
  std::vector<bool> seen(kCoefficientCount, false);
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const JsonObject p((*arr)[i], join_field(label, "parameters[" + std::to_string(i) + "]"));
    p.allow_only({"name", "unit", "value", "estimate", "one_sigma"});
    const std::string name = p.get_string("name");
    const int idx = coefficient_index(name);
    if (idx < 0) throw InputError(p.path("name"), "unknown coefficient \"" + excerpt(name) + "\"; allowed: names like gyro1.bias");
    if (p.has("unit") && p.get_string("unit") != coefficient_info(idx).display_unit)
      throw InputError(p.path("unit"), "\"" + excerpt(p.get_string("unit")) + "\"; " + name + " is given in " + coefficient_info(idx).display_unit);
    v[idx] = p.get_number(p.has("value") ? "value" : "estimate", -1e12, 1e12, coefficient_info(idx).display_unit);
    seen[std::size_t(idx)] = true;
  }
  for (int i = 0; i < kCoefficientCount; ++i)
    if (!seen[std::size_t(i)]) throw InputError(label, "missing coefficient \"" + excerpt(coefficient_name(i)) + "\"; every coefficient needs a value");
  return v;
}

Eigen::VectorXd display_to_si(const Eigen::VectorXd& d) {
  Eigen::VectorXd s(d.size());
  for (int i = 0; i < d.size(); ++i) s[i] = d[i] * coefficient_info(i).display_unit_si;
  return s;
}

Eigen::VectorXd example_truth() {
  Eigen::VectorXd v(kCoefficientCount);
  const double gyro[kGyroTermCount] = {0.5,  2e-4, 0.3,   -0.2, 0.15, 0.04,  -0.03,
                                       0.02, 0.01, -0.02, 2e-11, -1e-11, 1e-4, -8e-5};
  const double accel[kAccelTermCount] = {-0.1, 1e-4, 20e-6, -2e-6, 5e-5, -6e-5};
  for (int k = 0; k < 3; ++k) {
    const double s = 1.0 + 0.25 * k;  // every instrument different
    for (int t = 0; t < kGyroTermCount; ++t) v[gyro_index(k, t)] = gyro[t] * (k == 1 ? -s : s);
    for (int t = 0; t < kAccelTermCount; ++t) v[accel_index(k, t)] = accel[t] * (t == kAccelBias ? 1.0 : (k == 2 ? -s : s));
  }
  return v;
}

const char* noise_model_name(NoiseModel model) {
  switch (model) {
    case NoiseModel::kNone: return "none";
    case NoiseModel::kSource: return "source";
    case NoiseModel::kSpectra: return "spectra";
    case NoiseModel::kSpec: return "spec";
  }
  return "none";
}

CaltimeSpectra spec_noise_laboratory(CaltimeSpectra s) {
  s.gyro_noise = Spectrum();
  s.accelerometer_noise = Spectrum();
  return s;
}

std::optional<CaltimeSpectra> default_noise_spectra(NoiseModel model, const std::string& field) {
  if (model == NoiseModel::kSpectra)
    throw InputError(field, "noise model spectra without its spectra; allowed: the spectra file's isu.spectra/1, parsed (parse_spectra)");
  return noise_spectra(model, "source");
}

std::optional<CaltimeSpectra> noise_spectra(NoiseModel model, const nlohmann::json& spectra_json) {
  if (model == NoiseModel::kSource) return source_spectra();
  if (model == NoiseModel::kSpectra) return parse_spectra(spectra_json, "noise_spectra");
  if (model == NoiseModel::kSpec) return spec_noise_laboratory(laboratory_spectra(spectra_json, "laboratory"));
  return std::nullopt;
}

CalibrationReadings load_readings(const std::string& path, const std::string& field) { return parse_readings(read_json_file(path, field), path); }

CalibrationReadings parse_readings(const nlohmann::json& j, const std::string& path) {
  const JsonObject root(j, path);
  root.allow_only({"schema", "isu_version", "comment", "plan", "instrument", "noise", "noise_spectra", "laboratory", "quantization", "accel_string_bias", "positions",
                   "truth", "seed"});
  if (root.has("schema") && root.get_string("schema") != "isu.readings/1")
    throw InputError(root.path("schema"), "unknown schema; allowed: isu.readings/1");
  CalibrationReadings r;
  r.plan = parse_calibration_plan(root.raw("plan"), path + ": plan");
  r.instrument = root.has("instrument") ? parse_instrument_spec(root.raw("instrument"), path + ": instrument") : default_instrument_spec();
  if (root.has("noise")) {
    const std::string n = root.get_string("noise");
    if (n == "none") r.noise = NoiseModel::kNone;
    else if (n == "source") r.noise = NoiseModel::kSource;
    else if (n == "spectra") r.noise = NoiseModel::kSpectra;
    else if (n == "spec") r.noise = NoiseModel::kSpec;
    else throw InputError(root.path("noise"), "\"" + excerpt(n) + "\"; allowed: none, source, spectra (with noise_spectra), spec (with laboratory)");
  }
  if (r.noise == NoiseModel::kSpectra) r.spectra = noise_spectra(r.noise, root.raw("noise_spectra"));
  if (r.noise == NoiseModel::kSpec) {
    const nlohmann::json lab = root.has("laboratory") ? root.raw("laboratory") : nlohmann::json("source");
    r.laboratory = laboratory_name(lab);
    r.spectra = noise_spectra(r.noise, lab);
  }
  if (r.noise == NoiseModel::kSource) r.spectra = source_spectra();
  if (root.has("quantization")) {
    if (!root.raw("quantization").is_boolean()) throw InputError(root.path("quantization"), "expected true or false");
    r.quantized = root.raw("quantization").get<bool>();
  }
  if (root.has("accel_string_bias")) r.accel_string_bias_hz = root.get_quantity("accel_string_bias", dim::kFrequency, "10000 Hz");
  const auto& arr = root.raw("positions");
  if (!arr.is_array() || arr.size() != r.plan.positions.size())
    throw InputError(root.path("positions"), "expected one reading per plan position (" + std::to_string(r.plan.positions.size()) +
                                                 "), got " + (arr.is_array() ? std::to_string(arr.size()) : std::string("no array")));
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const JsonObject o(arr[i], root.path("positions[" + std::to_string(i) + "]"));
    o.allow_only({"name", "clock_counts", "gyro_pulses", "accel_N1", "accel_N2", "sigma_from_data"});
    PositionReadings p;
    const PlanPosition& planned = r.plan.positions[i];
    p.name = o.has("name") ? o.get_string("name") : planned.name;
    // Readings are matched to the plan by their order; a name that differs is a reading of another
    // position (or of another plan), which the solve would fit to the wrong orientation.
    if (p.name != planned.name)
      throw InputError(o.path("name"), "\"" + excerpt(p.name) + "\" but plan position " + std::to_string(i + 1) + " is \"" +
                                           excerpt(planned.name) + "\"; allowed: one reading per plan position, in the plan's order");
    p.clock_counts = o.get_number("clock_counts", 1.0, kMaxCount, "counts");
    // The clock counts the data time: it must be the plan's, to 1 % (a counter gated by the plan's time).
    const double counted_s = p.clock_counts / r.plan.clock_hz;
    if (std::abs(counted_s - planned.data_time_s) > 0.01 * planned.data_time_s)
      throw InputError(o.path("clock_counts"), format_number(p.clock_counts, 10) + " counts of the " + format_number(r.plan.clock_hz) +
                                                   " Hz clock are " + format_number(counted_s, 6) + " s; the plan's data time for \"" +
                                                   excerpt(planned.name) + "\" is " + format_number(planned.data_time_s, 6) +
                                                   " s; allowed: within 1 % of it");
    const auto g = o.get_number_array("gyro_pulses", 3, -kMaxCount, kMaxCount, "pulses"),
               n1 = o.get_number_array("accel_N1", 3, 0.0, kMaxCount, "counts"),
               n2 = o.get_number_array("accel_N2", 3, 0.0, kMaxCount, "counts");
    for (int k = 0; k < 3; ++k) {
      p.gyro_pulses[std::size_t(k)] = g[std::size_t(k)];
      p.accel_n1[std::size_t(k)] = n1[std::size_t(k)];
      p.accel_n2[std::size_t(k)] = n2[std::size_t(k)];
    }
    if (o.has("sigma_from_data")) {
      const JsonObject sd = o.child("sigma_from_data");
      sd.allow_only({"gyro_pulses", "accel_difference"});
      const auto gs = sd.get_number_array("gyro_pulses", 3, 0.0, kMaxCount, "pulses");
      const auto as = sd.get_number_array("accel_difference", 3, 0.0, kMaxCount, "counts");
      p.gyro_sigma_counts = std::array<double, 3>{gs[0], gs[1], gs[2]};
      p.accel_sigma_counts = std::array<double, 3>{as[0], as[1], as[2]};
    }
    r.positions.push_back(p);
  }
  if (root.has("truth")) r.truth = parameters_from_json(root.raw("truth"), root.path("truth"));
  return r;
}

nlohmann::json readings_to_json(const CalibrationReadings& r) {
  nlohmann::json j;
  j["schema"] = "isu.readings/1";
  j["isu_version"] = isu_version();
  j["plan"] = calibration_plan_to_json(r.plan);
  j["instrument"] = spec_to_json(r.instrument);
  j["noise"] = noise_model_name(r.noise);
  if (r.noise == NoiseModel::kSpectra && r.spectra) j["noise_spectra"] = spectra_to_json(*r.spectra);
  if (r.noise == NoiseModel::kSpec && r.spectra) j["laboratory"] = laboratory_to_json(r.laboratory, *r.spectra);
  j["quantization"] = r.quantized;
  j["accel_string_bias"] = format_number(r.accel_string_bias_hz) + " Hz";
  nlohmann::json positions = nlohmann::json::array();
  for (const auto& p : r.positions) {
    positions.push_back({{"name", p.name}, {"clock_counts", p.clock_counts}, {"gyro_pulses", p.gyro_pulses},
                         {"accel_N1", p.accel_n1}, {"accel_N2", p.accel_n2}});
    if (p.gyro_sigma_counts && p.accel_sigma_counts)
      positions.back()["sigma_from_data"] = {{"gyro_pulses", *p.gyro_sigma_counts}, {"accel_difference", *p.accel_sigma_counts}};
  }
  j["positions"] = positions;
  if (r.truth) j["truth"] = {{"parameters", parameters_to_json(*r.truth)}};
  return j;
}

}  // namespace isu
