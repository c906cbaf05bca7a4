#include "simulate/simulate_json.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <utility>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/json_writer.h"
#include "models/units.h"
#include "models/version.h"

namespace isu {

void set_summary(nlohmann::json& r, const std::vector<double>& per_trial_arcsec, bool per_trial) {
  const RmsSummary s = summarize(per_trial_arcsec);
  r["trials"] = per_trial_arcsec.size();
  r["rms_arcsec"] = s.rms;
  r["rms_ci95_arcsec"] = {s.ci_low, s.ci_high};
  r["mean_arcsec"] = s.mean;
  r["max_arcsec"] = s.max;
  if (per_trial) r["per_trial_arcsec"] = per_trial_arcsec;
}

// A gyrocompass result's east-gyro count errors (quanta) and how many trials carry a quantum
// event: an error of at least half a quantum (with a counter the error is otherwise near 0).
void set_east_gyro_summary(nlohmann::json& r, const std::vector<double>& quanta, bool per_trial = true) {
  int events = 0;
  for (const double q : quanta) events += std::abs(q) >= 0.5;
  r["east_gyro_quantum_events"] = events;
  if (per_trial) r["per_trial_east_gyro_count_error_quanta"] = quanta;
}

namespace {

// The document; `arrays`: with every trial's error (when per_trial), or without them, for the
// summaries and the streamed text.
nlohmann::json simulation_document(const SimConfig& config, const std::string& preset, const SimOutput& output,
                                   const std::string& shard, bool per_trial, bool arrays, const nlohmann::json& config_as_read) {
  nlohmann::json j;
  j["schema"] = "isu.simulate/1";
  j["isu_version"] = isu_version();
  nlohmann::json& in = j["inputs"];
  in["name"] = config.name;
  in["preset"] = preset.empty() ? nlohmann::json(nullptr) : nlohmann::json(preset);
  in["trials"] = output.trials;
  in["seed"] = config.seed;
  in["trial_begin"] = output.trial_begin;
  in["trial_end"] = output.trial_end;
  in["shard"] = shard.empty() ? nlohmann::json(nullptr) : nlohmann::json(shard);
  in["per_trial"] = per_trial;
  in["latitude_deg"] = config.earth.latitude_rad / unit::kDeg;
  in["quantization_mode"] = quantization_mode_name(config.sensors.quantization_mode);
  in["config"] = config_as_read;
  nlohmann::json results = nlohmann::json::array();
  for (const auto& r : output.results) {
    nlohmann::json x;
    x["method"] = method_name(r.method);
    x["estimator"] = estimator_code(r.estimator);
    x["estimator_name"] = estimator_name(r.estimator);
    x["orientation"] = r.orientation;
    x["K"] = r.window.K;
    x["dt_s"] = r.window.dt_s;
    x["quantization"] = {{"accelerometer_ft_s", r.quantization.accel_quantum_m_s / unit::kFoot},
                         {"gyro_rad", r.quantization.gyro_quantum_rad}};
    x["word_bits"] = r.word_bits > 0 ? nlohmann::json(r.word_bits) : nlohmann::json(nullptr);
    x["word_rounding"] = r.word_bits > 0 ? (config.word_rounding == WordRounding::kTruncate ? "truncate" : "round") : "none";
    x["noise"] = hf_noise_code(r.noise);
    x["step"] = r.step;
    x["steps"] = r.steps;
    x["t_end_s"] = r.t_end_s;
    std::vector<double> arcsec;
    arcsec.reserve(r.per_trial_rad.size());
    for (const double e : r.per_trial_rad) arcsec.push_back(e / unit::kArcsec);
    set_summary(x, arcsec, per_trial && arrays);
    if (!r.per_trial_east_gyro_quanta.empty()) set_east_gyro_summary(x, r.per_trial_east_gyro_quanta, per_trial && arrays);
    results.push_back(std::move(x));
  }
  j["results"] = std::move(results);
  return j;
}

}  // namespace

nlohmann::json simulation_to_json(const SimConfig& config, const std::string& preset, const SimOutput& output,
                                  const std::string& shard, bool per_trial, const nlohmann::json& config_as_read) {
  return simulation_document(config, preset, output, shard, per_trial, true, config_as_read);
}

nlohmann::json simulation_summary_json(const SimConfig& config, const std::string& preset, const SimOutput& output,
                                       const std::string& shard, bool per_trial, const nlohmann::json& config_as_read) {
  return simulation_document(config, preset, output, shard, per_trial, false, config_as_read);
}

namespace {

// A result's summary members and its per-trial arrays, in the tree's key order.
void write_result(JsonWriter& w, const nlohmann::json& summary, const SimResult& r) {
  std::vector<std::pair<std::string, std::function<void()>>> arrays;
  arrays.emplace_back("per_trial_arcsec", [&] {
    w.begin_array();
    for (const double e : r.per_trial_rad) w.number(e / unit::kArcsec);  // as simulation_to_json converts
    w.end_array();
  });
  if (!r.per_trial_east_gyro_quanta.empty())
    arrays.emplace_back("per_trial_east_gyro_count_error_quanta", [&] {
      w.begin_array();
      for (const double q : r.per_trial_east_gyro_quanta) w.number(q);
      w.end_array();
    });
  std::sort(arrays.begin(), arrays.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  auto next = arrays.begin();
  w.begin_object();
  for (auto it = summary.begin(); it != summary.end(); ++it) {
    for (; next != arrays.end() && next->first < it.key(); ++next) {
      w.key(next->first);
      next->second();
    }
    w.key(it.key()).tree(it.value());
  }
  for (; next != arrays.end(); ++next) {
    w.key(next->first);
    next->second();
  }
  w.end_object();
}

}  // namespace

std::string simulation_json_text(const nlohmann::json& summary, const SimOutput& output) {
  const bool per_trial = summary.at("inputs").at("per_trial").get<bool>();
  std::string text;
  JsonWriter w(text);
  w.begin_object();
  for (auto it = summary.begin(); it != summary.end(); ++it) {
    w.key(it.key());
    if (it.key() != "results" || !per_trial) {
      w.tree(it.value());
      continue;
    }
    w.begin_array();
    for (std::size_t i = 0; i < output.results.size(); ++i) write_result(w, it.value()[i], output.results[i]);
    w.end_array();
  }
  w.end_object();
  if (!w.first_non_finite().empty()) throw std::runtime_error("refusing to write a non-finite number at " + w.first_non_finite());
  return text;
}

namespace {

// A shard as isu simulate writes it, checked completely before anything is merged (found by
// fuzzing: a result without per_trial_arcsec escaped as an internal error).
void check_shard(const nlohmann::json& part, const std::string& file) {
  auto fail = [&](const std::string& field, const std::string& what) { throw InputError(file + (field.empty() ? "" : ": " + field), what); };
  if (!part.is_object() || !part.contains("schema") || part["schema"] != "isu.simulate/1")
    fail("schema", "not an isu.simulate/1 output (its \"schema\" must be \"isu.simulate/1\")");
  if (!part.contains("inputs") || !part["inputs"].is_object()) fail("inputs", "missing or not an object");
  const auto& in = part["inputs"];
  for (const char* k : {"trials", "trial_begin", "trial_end"})
    if (!in.contains(k) || !in[k].is_number_integer()) fail(std::string("inputs.") + k, "missing or not a whole number");
  const long long trials = in["trials"].get<long long>(), b = in["trial_begin"].get<long long>(), e = in["trial_end"].get<long long>();
  if (trials < 1 || trials > 100000000 || b < 0 || b > e || e > trials)
    fail("inputs", "trial block [" + std::to_string(b) + ", " + std::to_string(e) + ") of " + std::to_string(trials) +
                       " trials; allowed: 0 <= trial_begin <= trial_end <= trials, 1 <= trials <= 1e8");
  if (!part.contains("results") || !part["results"].is_array()) fail("results", "missing or not an array");
  for (std::size_t r = 0; r < part["results"].size(); ++r) {
    const auto& res = part["results"][r];
    const std::string field = "results[" + std::to_string(r) + "].per_trial_arcsec";
    if (!res.is_object() || !res.contains("per_trial_arcsec") || !res["per_trial_arcsec"].is_array())
      fail(field, "missing or not an array; allowed: shards written with --shard, which carry every trial's error (not --summary-only)");
    const auto& per = res["per_trial_arcsec"];
    if ((long long)per.size() != e - b)
      fail(field, std::to_string(per.size()) + " values for the " + std::to_string(e - b) + " trials of the block");
    for (const auto& v : per)
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0)
        fail(field, json_excerpt(v) + " is not allowed; allowed: finite errors >= 0 (arcsec)");
    const bool gyrocompass = res.value("method", "") == "gyrocompass";
    const std::string east_field = "results[" + std::to_string(r) + "].per_trial_east_gyro_count_error_quanta";
    if (gyrocompass != res.contains("per_trial_east_gyro_count_error_quanta"))
      fail(east_field, gyrocompass ? "missing; a gyrocompass result carries it" : "present in a result that is not gyrocompass");
    if (gyrocompass) {
      const auto& east = res["per_trial_east_gyro_count_error_quanta"];
      if (!east.is_array() || (long long)east.size() != e - b)
        fail(east_field, "not an array of one value per trial of the block");
      for (const auto& v : east)
        if (!v.is_number() || !std::isfinite(v.get<double>()))
          fail(east_field, json_excerpt(v) + " is not allowed; allowed: finite count errors (quanta)");
    }
  }
}

}  // namespace

nlohmann::json merge_simulations(const std::vector<nlohmann::json>& parts, const std::vector<std::string>& files) {
  if (parts.empty()) throw InputError("merge", "no files; allowed: one or more shards of one run");
  for (std::size_t i = 0; i < parts.size(); ++i) check_shard(parts[i], files[i]);
  auto field = [&](std::size_t i, const char* key) -> const nlohmann::json& { return parts[i].at(key); };
  auto comparable_inputs = [&](std::size_t i) {
    nlohmann::json in = field(i, "inputs");
    for (const char* k : {"trial_begin", "trial_end", "shard"}) in.erase(k);
    return in;
  };
  std::vector<std::size_t> order(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return parts[a]["inputs"]["trial_begin"].get<int>() < parts[b]["inputs"]["trial_begin"].get<int>();
  });
  const nlohmann::json reference = comparable_inputs(order[0]);
  const int trials = reference["trials"].get<int>();
  int expected_begin = 0;
  for (const std::size_t i : order) {
    if (comparable_inputs(i) != reference)
      throw InputError(files[i] + ": inputs", "differs from " + files[order[0]] + "; only shards of one configuration (same config, seed and trials) merge");
    const int begin = parts[i]["inputs"]["trial_begin"].get<int>(), end = parts[i]["inputs"]["trial_end"].get<int>();
    if (begin != expected_begin)
      throw InputError(files[i] + ": inputs.trial_begin", std::to_string(begin) + " leaves a gap or an overlap; expected " +
                                                           std::to_string(expected_begin));
    expected_begin = end;
    if (field(i, "results").size() != field(order[0], "results").size())
      throw InputError(files[i] + ": results", "has a different number of results from " + files[order[0]]);
  }
  if (expected_begin != trials)
    throw InputError("merge", "the shards cover trials 0 to " + std::to_string(expected_begin) + " of " + std::to_string(trials) +
                                    "; a shard is missing");
  nlohmann::json out = parts[order[0]];
  out["isu_version"] = isu_version();  // the merge is this version's output
  out["inputs"]["trial_begin"] = 0;
  out["inputs"]["trial_end"] = trials;
  out["inputs"]["shard"] = nullptr;
  for (std::size_t r = 0; r < out["results"].size(); ++r) {
    std::vector<double> all, east;
    const bool has_east = out["results"][r].contains("per_trial_east_gyro_count_error_quanta");
    for (const std::size_t i : order) {
      const auto& res = parts[i]["results"][r];
      nlohmann::json a = res, b = out["results"][r];
      for (auto* x : {&a, &b})
        for (const char* k : {"trials", "rms_arcsec", "rms_ci95_arcsec", "mean_arcsec", "max_arcsec", "per_trial_arcsec",
                              "east_gyro_quantum_events", "per_trial_east_gyro_count_error_quanta"})
          x->erase(k);
      if (a != b) throw InputError(files[i] + ": results[" + std::to_string(r) + "]", "describes a different configuration from " + files[order[0]]);
      const auto& p = res.at("per_trial_arcsec");
      for (const auto& v : p) all.push_back(v.get<double>());
      if (has_east)
        for (const auto& v : res.at("per_trial_east_gyro_count_error_quanta")) east.push_back(v.get<double>());
    }
    set_summary(out["results"][r], all);
    if (has_east) set_east_gyro_summary(out["results"][r], east);
  }
  return out;
}

}  // namespace isu
