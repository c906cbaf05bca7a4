#pragma once
// Verification of the published Table 5-1..5-4 entries (cases/published/table5-*.json).
// A record {"kind": "simulation_rms", "preset": "table5-1", "select": {...}} names a preset
// and one of its results. The printed entry is an rms over 10 trials, itself a random
// quantity: the preset is run with kVerifyTrials trials, cut into consecutive groups of
// ten, and the printed value must lie within the central 99 % of the groups' 10-trial
// rms values (linear-interpolated quantiles). "ours" is the rms over all the trials.
#include <map>
#include <optional>
#include <string>

#include "verify/published.h"
#include "simulate/simulate_json.h"

namespace isu {

inline constexpr int kVerifyTrials = 2000;

// The 0.5 % and 99.5 % quantiles of the rms of consecutive groups of `group` errors.
std::pair<double, double> group_rms_range(const std::vector<double>& errors, int group, double central);

class SimulationVerifier {
 public:
  explicit SimulationVerifier(std::string presets_dir) : presets_dir_(std::move(presets_dir)) {}
  // Ranges a record of kind simulation_rms; nullopt for any other kind.
  std::optional<RangeEvaluation> operator()(const PublishedRecord& record);

 private:
  const nlohmann::json& run(const std::string& preset, const std::string& where);
  std::string presets_dir_;
  std::map<std::string, nlohmann::json> runs_;
};

}  // namespace isu
