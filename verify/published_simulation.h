#pragma once
// Verification of the published Table 5-1..5-4 entries (cases/published/table5-*.json).
// A record {"kind": "simulation_rms", "preset": "table5-1", "select": {...}} names a preset
// and one of its results. The printed entry is an rms over 10 trials, itself a random
// quantity: the preset is run with kVerifyTrials trials, and the printed value must lie within
// the central 99 % of the distribution of a 10-trial rms of those trials' errors: kVerifyGroups
// groups of ten drawn from them with replacement (the trials are independent and alike), their
// rms' linear-interpolated quantiles. 200 consecutive groups (the rule before) estimate the 0.5 % and
// 99.5 % quantiles from one or two groups each, and a record near an edge then fell either side
// with the seed; the resampled band does not move with it (docs/simulation.md). "ours" is the rms
// over all the trials.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "verify/published.h"
#include "simulate/simulate_json.h"

namespace isu {

inline constexpr int kVerifyTrials = 2000;
inline constexpr int kVerifyGroups = 20000;

// The central quantiles (0.5 % and 99.5 % for central 0.99) of the rms of `groups` groups of
// `group` errors drawn from `errors` with replacement (a fixed generator: the same errors give the
// same range).
std::pair<double, double> resampled_rms_range(const std::vector<double>& errors, int group, double central, int groups);

class SimulationVerifier {
 public:
  // `seed`: the trials' seed (verify's is 1; a test judges with others).
  explicit SimulationVerifier(std::string presets_dir, std::uint64_t seed = 1) : presets_dir_(std::move(presets_dir)), seed_(seed) {}
  // Ranges a record of kind simulation_rms; nullopt for any other kind.
  std::optional<RangeEvaluation> operator()(const PublishedRecord& record);

 private:
  const nlohmann::json& run(const std::string& preset, const std::string& where);
  std::string presets_dir_;
  std::uint64_t seed_ = 1;
  std::map<std::string, nlohmann::json> runs_;
};

}  // namespace isu
