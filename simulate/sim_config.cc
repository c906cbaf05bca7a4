#include "simulate/sim_config.h"

#include "models/enum_names.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "models/cases_dir.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/units.h"

namespace isu {
namespace fs = std::filesystem;

const char* quantization_mode_name(QuantizationMode m) { return m == QuantizationMode::kCounter ? "counter" : "per_interval"; }

QuantizationMode parse_quantization_mode(const std::string& text, const std::string& field) {
  return parse_enum<QuantizationMode>(text, field, {QuantizationMode::kPerInterval, QuantizationMode::kCounter},
                                      quantization_mode_name);
}

namespace {

std::string array_path(const JsonObject& o, const std::string& key, std::size_t i) {
  return o.path(key) + "[" + std::to_string(i) + "]";
}

const nlohmann::json& require_array(const JsonObject& o, const std::string& key) {
  const auto& a = o.raw(key);
  if (!a.is_array() || a.empty()) throw InputError(o.path(key), "expected a non-empty array");
  return a;
}

std::string element_string(const nlohmann::json& v, const std::string& path) {
  if (!v.is_string()) throw InputError(path, "expected a string, got " + json_excerpt(v));
  return v.get<std::string>();
}

int element_int(const nlohmann::json& v, const std::string& path, int lo, int hi) {
  if (!v.is_number() || std::floor(v.get<double>()) != v.get<double>())
    throw InputError(path, "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " + json_excerpt(v));
  const double x = v.get<double>();
  if (x < lo || x > hi)
    throw InputError(path, json_excerpt(v) + " is out of range; allowed: a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
  return int(x);
}

// The shared fields of a harmonic entry (LF motion, translation, prior motion).
double angular_frequency(const JsonObject& h, std::string_view example) {
  return 2.0 * unit::kPi / h.get_positive_quantity("period", dim::kTime, example);
}
double phase_or_zero(const JsonObject& h) { return h.has("phase") ? h.get_quantity("phase", dim::kAngle, "\"0 deg\"") : 0.0; }
// A horizontal axis at "axis_azimuth" from north toward east (default 45 deg, the source's).
Vec3 horizontal_axis(const JsonObject& h) {
  const double az = h.has("axis_azimuth") ? h.get_quantity("axis_azimuth", dim::kAngle, "\"45 deg\"") : 45.0 * unit::kDeg;
  return Vec3(0.0, std::sin(az), std::cos(az));
}
const nlohmann::json& array_field(const JsonObject& o, const std::string& key, const std::string& what) {
  const auto& arr = o.raw(key);
  if (!arr.is_array()) throw InputError(o.path(key), "expected an array of " + what + " (may be empty)");
  return arr;
}

GaussMarkov read_gauss_markov(const JsonObject& o, Dimension rate_dim, std::string_view examples, GaussMarkov g) {
  o.allow_only({"rms", "half_power_frequency"});
  if (o.has("rms")) g.sigma = o.get_non_negative_quantity("rms", rate_dim, examples);
  if (o.has("half_power_frequency"))
    g.tau_s = 1.0 / (2.0 * unit::kPi * o.get_positive_quantity("half_power_frequency", dim::kFrequency, "\"2e-5 Hz\""));
  return g;
}

Quantization source_nominal_quantization() { return {1.27e-2 * unit::kFoot, 1.22e-4}; }

HfNoiseKind parse_noise(const std::string& s, const std::string& path) {
  if (s == "gaussian") return HfNoiseKind::kGaussian;
  if (s == "nongaussian") return HfNoiseKind::kNonGaussian;
  throw InputError(path, "\"" + excerpt(s) + "\"; allowed: gaussian, nongaussian" +
                             [&] { const auto d = did_you_mean(s, {"gaussian", "nongaussian"}); return d.empty() ? std::string() : " (did you mean \"" + excerpt(d) + "\"?)"; }());
}

Orientation parse_sim_orientation(const std::string& s, const fs::path& base, double latitude) {
  if (s.rfind("case", 0) == 0 && s.size() == 5) return parse_orientation_argument(s, latitude);
  fs::path p(s);
  if (p.is_relative() && !fs::exists(p)) p = base / p;
  Orientation o = parse_orientation_argument(p.string(), latitude, "orientations");
  return o;
}

void parse_laboratory(const JsonObject& o, Laboratory& lab) {
  o.allow_only({"lf_motion", "data_phase", "hf_noise", "nongaussian", "translation", "static_tilt", "static_azimuth", "comment"});
  if (o.has("static_tilt")) lab.static_tilt_rad = o.get_non_negative_quantity("static_tilt", dim::kAngle, "\"1 arcmin\"");
  if (o.has("static_azimuth"))
    lab.static_azimuth_rad = o.get_non_negative_quantity("static_azimuth", dim::kAngle, "\"1 arcmin\"");
  if (o.has("lf_motion")) {
    lab.motion.harmonics.clear();
    const auto& arr = array_field(o, "lf_motion", "harmonic motions");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const JsonObject h(arr[i], array_path(o, "lf_motion", i));
      h.allow_only({"amplitude", "period", "axis_azimuth", "phase", "comment"});
      HarmonicMotion m;
      m.amplitude_rad = h.get_non_negative_quantity("amplitude", dim::kAngle, "\"1 arcmin\"");
      m.omega_rad_s = angular_frequency(h, "\"1 h\"");
      m.axis_earth = horizontal_axis(h);
      m.phase_rad = phase_or_zero(h);
      lab.motion.harmonics.push_back(m);
    }
  }
  if (o.has("data_phase")) {
    const std::string p = o.get_string("data_phase");
    if (p == "centred") lab.data_phase = DataPhase::kCentred;
    else if (p == "level_at_start") lab.data_phase = DataPhase::kLevelAtStart;
    else throw InputError(o.path("data_phase"), "\"" + excerpt(p) + "\"; allowed: centred (the data symmetric about the LF zero phase), level_at_start");
  }
  if (o.has("hf_noise")) lab.hf = read_gauss_markov(o.child("hf_noise"), dim::kAngle, "\"0.8 arcsec\"", lab.hf);
  if (o.has("nongaussian")) {
    const JsonObject n = o.child("nongaussian");
    n.allow_only({"probability", "mean", "sd", "step"});
    if (n.has("probability")) {
      lab.nongaussian.probability = n.get_number("probability");
      if (!(lab.nongaussian.probability >= 0.0 && lab.nongaussian.probability <= 1.0))
        throw InputError(n.path("probability"), format_number(lab.nongaussian.probability) + " is not allowed; allowed: 0 to 1");
    }
    if (n.has("mean")) lab.nongaussian.mean_rad = n.get_quantity("mean", dim::kAngle, "\"1.6 arcsec\"");
    if (n.has("sd")) lab.nongaussian.sd_rad = n.get_non_negative_quantity("sd", dim::kAngle, "\"0.8 arcsec\"");
    if (n.has("step")) lab.nongaussian.step_s = n.get_positive_quantity("step", dim::kTime, "\"0.1 s\"");
  }
  if (o.has("translation")) {
    const auto& arr = array_field(o, "translation", "harmonic accelerations");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const JsonObject t(arr[i], array_path(o, "translation", i));
      t.allow_only({"amplitude", "period", "phase", "direction_earth", "comment"});
      Translation tr;
      tr.amplitude_m_s2 = t.get_non_negative_quantity("amplitude", dim::kAcceleration, "\"1e-4 g\"");
      tr.omega_rad_s = angular_frequency(t, "\"10 s\"");
      tr.phase_rad = phase_or_zero(t);
      const Vec3 d = t.get_vector3("direction_earth");
      if (!(d.norm() > 0.0)) throw InputError(t.path("direction_earth"), "must not be the zero vector");
      tr.direction_earth = d.normalized();
      lab.translation.push_back(tr);
    }
  }
}

void parse_sensors(const JsonObject& o, Sensors& s, const fs::path& base) {
  o.allow_only({"gyro_noise", "accelerometer_noise", "quantization_mode", "gyro_senses_lab_rotation", "calibration_errors", "comment"});
  if (o.has("gyro_noise")) s.gyro_noise = read_gauss_markov(o.child("gyro_noise"), dim::kAngularRate, "\"0.005 deg/h\"", s.gyro_noise);
  if (o.has("accelerometer_noise"))
    s.accel_noise = read_gauss_markov(o.child("accelerometer_noise"), dim::kAcceleration, "\"10 ug\"", s.accel_noise);
  if (o.has("quantization_mode")) s.quantization_mode = parse_quantization_mode(o.get_string("quantization_mode"), o.path("quantization_mode"));
  if (o.has("gyro_senses_lab_rotation")) {
    const auto& v = o.raw("gyro_senses_lab_rotation");
    if (!v.is_boolean()) throw InputError(o.path("gyro_senses_lab_rotation"), "expected true or false, got " + json_excerpt(v));
    s.gyro_senses_lab_rotation = v.get<bool>();
  }
  if (o.has("calibration_errors")) {
    fs::path p(o.get_string("calibration_errors"));
    if (p.is_relative() && !fs::exists(p)) p = base / p;
    s.calibration_errors = load_instrument_spec(p.string(), o.path("calibration_errors"));
    s.calibration_errors_file = p.string();
  }
}

void parse_estimation(const JsonObject& o, SimConfig& c) {
  o.allow_only({"prior_tilt", "prior_azimuth", "prior_gravity", "prior_earth_rate", "prior_motion", "prior_centre",
                "asymptotic_steps", "prediction_delay", "word_rounding", "mirror1_body", "comment"});
  auto& p = c.prior;
  if (o.has("prior_centre")) {
    const std::string centre = o.get_string("prior_centre");
    if (centre == "drawn") p.centre = EstimatorPrior::Centre::kDrawn;
    else if (centre == "nominal") p.centre = EstimatorPrior::Centre::kNominal;
    else
      throw InputError(o.path("prior_centre"), "\"" + excerpt(centre) + "\"; allowed: drawn (off the truth by a draw from the prior's widths, "
                                                 "per trial) or nominal (the nominal orientation, the truth without a static misalignment)");
  }
  if (o.has("prior_tilt")) p.tilt_sigma_rad = o.get_non_negative_quantity("prior_tilt", dim::kAngle, "\"0.1 deg\"");
  if (o.has("prior_azimuth"))
    p.azimuth_sigma_rad = o.get_non_negative_quantity("prior_azimuth", dim::kAngle, "\"0.1 deg\"");
  if (o.has("prior_gravity"))
    p.gravity_sigma_m_s2 = o.get_non_negative_quantity("prior_gravity", dim::kAcceleration, "\"1e-4 g\"");
  if (o.has("prior_earth_rate"))
    p.earth_rate_sigma_rad_s = o.get_non_negative_quantity("prior_earth_rate", dim::kAngularRate, "\"0.01 deg/h\"");
  if (o.has("prior_motion")) {
    const auto& arr = array_field(o, "prior_motion", "motions");
    p.motion.clear();
    p.motion_given = true;
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const JsonObject m(arr[i], array_path(o, "prior_motion", i));
      m.allow_only({"rms", "period", "axis_azimuth", "damping_ratio", "comment"});
      PriorMotion pm;
      pm.sigma_rad = m.get_non_negative_quantity("rms", dim::kAngle, "\"42 arcsec\"");
      pm.omega_rad_s = angular_frequency(m, "\"1 h\"");
      pm.axis_earth = horizontal_axis(m);
      if (m.has("damping_ratio")) {
        pm.damping_ratio = m.get_number("damping_ratio");
        if (!(pm.damping_ratio >= 0.0 && pm.damping_ratio < 1.0))
          throw InputError(m.path("damping_ratio"), format_number(pm.damping_ratio) + " is not allowed; allowed: 0 <= ratio < 1");
      }
      p.motion.push_back(pm);
    }
  }
  if (o.has("asymptotic_steps")) p.asymptotic_steps = element_int(o.raw("asymptotic_steps"), o.path("asymptotic_steps"), 1, 100000);
  if (o.has("prediction_delay"))
    c.prediction_delay_s = o.get_non_negative_quantity("prediction_delay", dim::kTime, "\"1 s\"");
  if (o.has("word_rounding")) {
    const std::string r = o.get_string("word_rounding");
    if (r == "truncate") c.word_rounding = WordRounding::kTruncate;
    else if (r == "round") c.word_rounding = WordRounding::kRound;
    else throw InputError(o.path("word_rounding"), "\"" + excerpt(r) + "\"; allowed: truncate (the source), round");
  }
  if (o.has("mirror1_body")) {
    const Vec3 m = o.get_vector3("mirror1_body");
    if (std::abs(m.norm() - 1.0) > 1e-6) throw InputError(o.path("mirror1_body"), "must be a unit vector (norm " + format_number(m.norm()) + ")");
    c.mirror1_body = m;
  }
}

Run parse_run(const JsonObject& o, const SimConfig& c, const fs::path& base) {
  o.allow_only({"estimators", "orientations", "windows", "quantization", "word_bits", "noise", "steps", "comment"});
  Run run;
  const auto& est = require_array(o, "estimators");
  for (std::size_t i = 0; i < est.size(); ++i) {
    const std::string path = array_path(o, "estimators", i);
    run.estimators.push_back(parse_estimator(element_string(est[i], path), path));
  }
  if (o.has("orientations")) {
    const auto& arr = require_array(o, "orientations");
    for (std::size_t i = 0; i < arr.size(); ++i)
      run.orientations.push_back(parse_sim_orientation(element_string(arr[i], array_path(o, "orientations", i)), base, c.earth.latitude_rad));
  } else {
    run.orientations.push_back(nominal_case(1, c.earth.latitude_rad));
  }
  const auto& win = require_array(o, "windows");
  for (std::size_t i = 0; i < win.size(); ++i) {
    const JsonObject w(win[i], array_path(o, "windows", i));
    w.allow_only({"K", "dt"});
    Window window;
    window.K = element_int(w.raw("K"), w.path("K"), 1, 1000);
    window.dt_s = w.get_positive_quantity("dt", dim::kTime, "\"30 s\" or \"5 min\"");
    run.windows.push_back(window);
  }
  if (o.has("quantization")) {
    const auto& arr = require_array(o, "quantization");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const JsonObject q(arr[i], array_path(o, "quantization", i));
      q.allow_only({"accelerometer", "gyro"});
      Quantization qq;
      qq.accel_quantum_m_s = q.get_non_negative_quantity("accelerometer", dim::kVelocity, "\"1.27e-2 ft/s\"");
      qq.gyro_quantum_rad = q.get_non_negative_quantity("gyro", dim::kAngle, "\"1.22e-4 rad\"");
      run.quantizations.push_back(qq);
    }
  } else {
    run.quantizations.push_back(source_nominal_quantization());
  }
  if (o.has("word_bits")) {
    const auto& arr = require_array(o, "word_bits");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string path = array_path(o, "word_bits", i);
      const int b = element_int(arr[i], path, 0, 53);
      if (b == 1) throw InputError(path, "1 is not allowed; allowed: 0 (unrestricted) or 2 to 53 bits");
      run.word_bits.push_back(b);
    }
  } else {
    run.word_bits.push_back(0);
  }
  if (o.has("noise")) {
    const auto& arr = require_array(o, "noise");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string path = array_path(o, "noise", i);
      run.noises.push_back(parse_noise(element_string(arr[i], path), path));
    }
  } else {
    run.noises.push_back(HfNoiseKind::kGaussian);
  }
  if (o.has("steps")) run.steps = element_int(o.raw("steps"), o.path("steps"), 1, 100000);
  return run;
}

}  // namespace

std::vector<PriorMotion> prior_from_laboratory(const LabMotion& motion) {
  std::vector<PriorMotion> out;
  for (const auto& h : motion.harmonics) out.push_back({h.amplitude_rad / std::sqrt(2.0), h.omega_rad_s, 0.0, h.axis_earth});
  return out;
}

std::string hf_noise_code(HfNoiseKind k) { return k == HfNoiseKind::kGaussian ? "gaussian" : "nongaussian"; }

bool SimConfig::IsValid(std::string* why) const {
  auto fail = [&](const std::string& field, const std::string& what) {
    if (why) *why = "SimConfig." + field + ": " + what;
    return false;
  };
  try {
    validate(earth, "SimConfig.earth.latitude_rad", "SimConfig.earth.gravity_m_s2", "SimConfig.earth.earth_rate_rad_s");
  } catch (const InputError& e) {
    if (why) *why = e.what();
    return false;
  }
  if (trials < 1 || trials > 100000000) return fail("trials", std::to_string(trials) + "; allowed: 1 to 1e8");
  if (runs.empty()) return fail("runs", "empty; allowed: at least one run");
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const Run& run = runs[r];
    const std::string at = "runs[" + std::to_string(r) + "].";
    if (run.estimators.empty()) return fail(at + "estimators", "empty; allowed: at least one");
    if (run.orientations.empty()) return fail(at + "orientations", "empty; allowed: at least one");
    if (run.windows.empty()) return fail(at + "windows", "empty; allowed: at least one");
    if (run.quantizations.empty()) return fail(at + "quantizations", "empty; allowed: at least one");
    if (run.word_bits.empty()) return fail(at + "word_bits", "empty; allowed: at least one");
    if (run.noises.empty()) return fail(at + "noises", "empty; allowed: at least one");
    if (run.steps < 1 || run.steps > 100000) return fail(at + "steps", std::to_string(run.steps) + "; allowed: 1 to 100000");
    for (std::size_t i = 0; i < run.orientations.size(); ++i) {
      if (const std::string bad = rotation_defect(run.orientations[i].T_earth_from_body); !bad.empty())
        return fail(at + "orientations[" + std::to_string(i) + "]", bad);
    }
    for (std::size_t i = 0; i < run.windows.size(); ++i) {
      const Window& w = run.windows[i];
      if (w.K < 1 || w.K > 1000) return fail(at + "windows[" + std::to_string(i) + "].K", std::to_string(w.K) + "; allowed: 1 to 1000");
      if (!(w.dt_s >= 1e-3 && w.dt_s <= 1e7))
        return fail(at + "windows[" + std::to_string(i) + "].dt_s", format_number(w.dt_s) + " s; allowed: from 0.001 s to 1e7 s");
      const bool nongaussian = std::find(run.noises.begin(), run.noises.end(), HfNoiseKind::kNonGaussian) != run.noises.end();
      if (nongaussian && !(w.dt_s / lab.nongaussian.step_s <= kMaxNongaussianSubsteps))
        return fail("lab.nongaussian.step_s", format_number(lab.nongaussian.step_s) + " s gives " +
                                                  format_number(w.dt_s / lab.nongaussian.step_s, 3) + " non-Gaussian substeps in the " +
                                                  format_number(w.dt_s) + " s interval of " + at + "windows[" + std::to_string(i) +
                                                  "]; allowed: at most " + format_number(kMaxNongaussianSubsteps) +
                                                  " (a longer step, or a shorter dt)");
    }
    for (std::size_t i = 0; i < run.quantizations.size(); ++i) {
      const Quantization& q = run.quantizations[i];
      if (!(q.accel_quantum_m_s >= 0.0) || !(q.gyro_quantum_rad >= 0.0) || !std::isfinite(q.accel_quantum_m_s) || !std::isfinite(q.gyro_quantum_rad))
        return fail(at + "quantizations[" + std::to_string(i) + "]", "a quantum below 0 or not finite; allowed: 0 (none) or more");
    }
    for (std::size_t i = 0; i < run.word_bits.size(); ++i)
      if (run.word_bits[i] < 0 || run.word_bits[i] == 1 || run.word_bits[i] > 53)
        return fail(at + "word_bits[" + std::to_string(i) + "]", std::to_string(run.word_bits[i]) + "; allowed: 0 (unrestricted) or 2 to 53");
  }
  return true;
}

std::string simulation_over_limits(const SimConfig& c, int trials) {
  const SimEstimate e = estimate_simulation(c, trials);
  const double max_memory_bytes = c.max_memory_bytes, max_work_units = c.max_work_units;
  auto fail = [](const std::string& field, const std::string& what) { return field + ": " + what; };
  if (!(max_memory_bytes > 0.0) || !(max_work_units > 0.0))
    return fail("SimConfig.max_memory_bytes", "the limits must be positive, got " + format_number(max_memory_bytes) + " bytes and " +
                                        format_number(max_work_units) + " work units");
  if (e.memory_bytes > max_memory_bytes)
    return fail("SimConfig.trials", std::to_string(trials) + " trials of " + format_number(e.result_count, 3) + " result rows need about " +
                              format_number(e.memory_bytes / (1u << 20), 3) + " MiB; allowed: at most " +
                              format_number(max_memory_bytes / (1u << 20), 3) +
                              " MiB (fewer trials, or the trials in blocks (shards), or fewer steps, windows or estimators)");
  if (e.work_units > max_work_units)
    return fail("SimConfig.trials", std::to_string(trials) + " trials need about " + format_number(e.work_units, 3) +
                              " trial-intervals of work (some " + format_number(e.work_units / 1e7 / 3600, 3) +
                              " core-hours); allowed: at most " + format_number(max_work_units, 3) +
                              " (fewer trials or steps, shorter windows, a longer non-Gaussian step, or the trials in blocks (shards))");
  return "";
}

SimEstimate estimate_simulation(const SimConfig& config, int trials) {
  SimEstimate e;
  const double n = trials;
  for (const Run& run : config.runs) {
    const double scenarios = double(run.orientations.size()) * double(run.quantizations.size());
    const double per_scenario_rows = double(run.estimators.size()) * double(run.word_bits.size()) * run.steps;
    for (const Window& w : run.windows)
      for (const HfNoiseKind noise : run.noises) {
        const double intervals = double(run.steps) * w.K;
        const double substeps = noise == HfNoiseKind::kNonGaussian ? std::max(1.0, w.dt_s / config.lab.nongaussian.step_s) : 1.0;
        e.largest_substeps = std::max(e.largest_substeps, substeps);
        e.result_count += scenarios * per_scenario_rows;
        e.work_units += scenarios * n * intervals * (substeps + double(run.estimators.size()) * double(run.word_bits.size()));
      }
  }
  // What a run holds at its peak, measured (issue 31: the estimate was 13 times below the resident
  // size): each row's per-trial values through the estimators, the summary and the JSON tree written
  // from them (about 40 bytes a trial), and about 4 KiB of its own in that tree (names, window,
  // quantization, statistics); 20000 rows of 10 and of 100 trials: 4.0 and 7.2 KiB a row resident.
  e.memory_bytes = e.result_count * (40.0 * n + 4096.0) + 32.0 * (1u << 20);
  return e;
}

SimConfig default_sim_config() {
  SimConfig c;
  c.name = "source-laboratory";
  c.lab.motion.harmonics.push_back({1.0 * unit::kArcmin, 2.0 * unit::kPi / unit::kHour, 0.0,
                                    Vec3(0.0, std::sqrt(0.5), std::sqrt(0.5))});
  c.lab.hf = {0.8 * unit::kArcsec, 1.0 / (2.0 * unit::kPi * 0.1)};
  c.lab.nongaussian = {0.1, 1.6 * unit::kArcsec, 0.8 * unit::kArcsec, 0.1};
  c.sensors.gyro_noise = {0.005 * unit::kDegPerHour, 1.0 / (2.0 * unit::kPi * 2e-5)};
  c.sensors.accel_noise = {0.0, 1.0 / (2.0 * unit::kPi * 1.0)};
  c.prior.tilt_sigma_rad = 0.1 * unit::kDeg;
  c.prior.azimuth_sigma_rad = 0.1 * unit::kDeg;
  c.prior.gravity_sigma_m_s2 = 1e-4 * unit::kStandardGravity;
  c.prior.earth_rate_sigma_rad_s = 0.01 * unit::kDegPerHour;
  c.prior.motion = prior_from_laboratory(c.lab.motion);
  return c;
}

SimConfig parse_sim_config(const nlohmann::json& j, const std::string& path) {
  const JsonObject root(j, path);
  root.allow_only({"schema", "name", "description", "source", "comment", "trials", "seed", "earth", "laboratory",
                   "sensors", "estimation", "runs"});
  if (root.has("schema") && root.get_string("schema") != "isu.simulate-config/1")
    throw InputError(root.path("schema"), "\"" + root.get_string("schema") + "\"; allowed: isu.simulate-config/1");
  const fs::path base = fs::path(path).parent_path();
  SimConfig c = default_sim_config();
  c.name = root.has("name") ? root.get_string("name") : fs::path(path).stem().string();
  if (root.has("description")) c.description = root.get_string("description");
  if (root.has("trials")) c.trials = element_int(root.raw("trials"), root.path("trials"), 1, 100000000);
  if (root.has("seed")) {
    const auto& s = root.raw("seed");
    if (!s.is_number_unsigned()) throw InputError(root.path("seed"), "expected a non-negative whole number, got " + json_excerpt(s));
    c.seed = s.get<std::uint64_t>();
  }
  if (root.has("earth")) {
    const JsonObject e = root.child("earth");
    e.allow_only({"latitude", "gravity", "earth_rate"});
    if (e.has("latitude")) c.earth.latitude_rad = e.get_quantity("latitude", dim::kAngle, "\"45 deg\"");
    if (e.has("gravity")) c.earth.gravity_m_s2 = e.get_quantity("gravity", dim::kAcceleration, "\"1 g\"");
    if (e.has("earth_rate")) c.earth.earth_rate_rad_s = e.get_quantity("earth_rate", dim::kAngularRate, "\"15 deg/h\"");
    validate(c.earth, e.path("latitude"), e.path("gravity"), e.path("earth_rate"));
  }
  if (root.has("laboratory")) parse_laboratory(root.child("laboratory"), c.lab);
  if (root.has("sensors")) parse_sensors(root.child("sensors"), c.sensors, base);
  if (root.has("estimation")) parse_estimation(root.child("estimation"), c);
  if (!c.prior.motion_given) c.prior.motion = prior_from_laboratory(c.lab.motion);
  const auto& runs = require_array(root, "runs");
  for (std::size_t i = 0; i < runs.size(); ++i) c.runs.push_back(parse_run(JsonObject(runs[i], array_path(root, "runs", i)), c, base));
  return c;
}

SimConfig load_sim_config(const std::string& file, const std::string& field) { return parse_sim_config(read_json_file(file, field), file); }

namespace {
std::vector<fs::path> preset_dirs(const std::string& presets_dir) {
  if (!presets_dir.empty()) return {fs::path(presets_dir)};
  return {fs::path(cases_dir("simulate"))};
}
}  // namespace

std::vector<std::string> preset_names(const std::string& presets_dir) {
  std::vector<std::string> names;
  for (const auto& d : preset_dirs(presets_dir)) {
    if (!fs::is_directory(d)) continue;
    for (const auto& entry : fs::directory_iterator(d))
      if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
    if (!names.empty()) break;
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string preset_path(const std::string& name, const std::string& presets_dir, const std::string& field) {
  for (const auto& d : preset_dirs(presets_dir)) {
    const fs::path p = d / (name + ".json");
    if (fs::is_regular_file(p)) return p.string();
  }
  const auto names = preset_names(presets_dir);
  std::string allowed;
  for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
  const auto d = did_you_mean(name, names);
  throw InputError(field, "unknown preset \"" + excerpt(name) + "\"; allowed: " + (allowed.empty() ? "(none found in cases/simulate)" : allowed) +
                                   (d.empty() ? "" : " (did you mean \"" + excerpt(d) + "\"?)"));
}

}  // namespace isu
