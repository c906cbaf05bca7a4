#include "verify/published_simulation.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {

namespace {

std::pair<double, double> central_range(std::vector<double> rms, double central) {
  if (rms.empty()) return {0.0, 0.0};
  std::sort(rms.begin(), rms.end());
  auto quantile = [&](double p) {
    const double pos = p * double(rms.size() - 1);
    const std::size_t i = std::size_t(std::floor(pos));
    const double f = pos - double(i);
    return i + 1 < rms.size() ? rms[i] * (1.0 - f) + rms[i + 1] * f : rms.back();
  };
  const double tail = 0.5 * (1.0 - central);
  return {quantile(tail), quantile(1.0 - tail)};
}

}  // namespace

std::pair<double, double> resampled_rms_range(const std::vector<double>& e, int group, double central, int groups) {
  if (e.empty() || group < 1 || groups < 1) return {0.0, 0.0};
  // splitmix64: a fixed, portable stream of indices (the same errors give the same range everywhere).
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  auto next = [&state]() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  const std::uint64_t n = e.size();
  std::vector<double> rms(static_cast<std::size_t>(groups));
  for (auto& r : rms) {
    double s = 0.0;
    for (int i = 0; i < group; ++i) {
      const double x = e[std::size_t(next() % n)];
      s += x * x;
    }
    r = std::sqrt(s / group);
  }
  return central_range(std::move(rms), central);
}

const nlohmann::json& SimulationVerifier::run(const std::string& preset, const std::string& where) {
  auto it = runs_.find(preset);
  if (it != runs_.end()) return it->second;
  SimConfig config;
  try {
    config = load_sim_config(preset_path(preset, presets_dir_));  // its inputs.config is not read by the verifier
  } catch (const InputError& e) {
    throw InputError(where + ": quantity.preset", e.what());
  }
  config.trials = kVerifyTrials;
  config.seed = seed_;
  const SimOutput out = run_simulation(config, 0, config.trials, 0);
  return runs_[preset] = simulation_to_json(config, preset, out, "");
}

std::optional<RangeEvaluation> SimulationVerifier::operator()(const PublishedRecord& record) {
  if (!record.quantity.simulation) return std::nullopt;
  const std::string where = record.file + ": " + record.id;
  const SimulationSelection& sel = *record.quantity.simulation;
  if (record.tolerance_rule != "ten_trial_rms_99")
    throw InputError(where + ": tolerance", "a simulation_rms record takes the tolerance \"ten_trial_rms_99\"");
  const nlohmann::json& results = run(sel.preset, where)["results"];
  const nlohmann::json* found = nullptr;
  int matches = 0;
  for (const auto& r : results) {
    auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); };
    bool ok = true;
    if (sel.estimator) ok &= r["estimator"] == *sel.estimator;
    if (sel.orientation) ok &= r["orientation"] == *sel.orientation;
    if (sel.noise) ok &= r["noise"] == *sel.noise;
    if (sel.K) ok &= r["K"].get<double>() == *sel.K;
    if (sel.step) ok &= r["step"].get<double>() == *sel.step;
    if (sel.dt_s) ok &= close(r["dt_s"].get<double>(), *sel.dt_s);
    if (sel.accelerometer_ft_s) ok &= close(r["quantization"]["accelerometer_ft_s"].get<double>(), *sel.accelerometer_ft_s);
    if (sel.gyro_rad) ok &= close(r["quantization"]["gyro_rad"].get<double>(), *sel.gyro_rad);
    if (sel.word_bits) ok &= !r["word_bits"].is_null() && r["word_bits"].get<double>() == *sel.word_bits;
    else ok &= r["word_bits"].is_null() || results.size() == 1;
    if (ok) {
      found = &r;
      ++matches;
    }
  }
  if (matches != 1)
    throw InputError(where + ": quantity.select", std::to_string(matches) + " results of preset \"" + sel.preset +
                                                      "\" match; the selection must name exactly one");
  std::vector<double> e;
  for (const auto& v : (*found)["per_trial_arcsec"]) e.push_back(v.get<double>());
  const auto [lo, hi] = resampled_rms_range(e, 10, 0.99, kVerifyGroups);
  return RangeEvaluation{(*found)["rms_arcsec"].get<double>(), lo, hi};
}

}  // namespace isu
