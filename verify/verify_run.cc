// isu verify as the engine runs it, for the command line and the Python module alike: the records
// of a folder recomputed (the Monte Carlo ones with the presets beside them) and their outcomes as
// the JSON that `isu verify --json` prints.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "models/cases_dir.h"
#include "verify/published.h"
#include "verify/published_simulation.h"

namespace isu {

VerifyCounts count_outcomes(const std::vector<VerifyOutcome>& outcomes) {
  VerifyCounts c;
  for (const auto& o : outcomes) {
    if (!o.ok) ++c.failed;
    else if (o.record.status != "reproduces") ++c.known;
    else if (o.record.reading.empty()) ++c.reproduce;
    else ++c.readings;
  }
  return c;
}

std::vector<VerifyOutcome> verify_published(const std::string& dir_given, const std::string& field) {
  const std::string dir = dir_given.empty() ? cases_dir("published") : dir_given;
  // The simulation presets sit beside the published records (cases/simulate).
  SimulationVerifier simulation((std::filesystem::path(dir).parent_path() / "simulate").string());
  return verify_records(load_published(dir, field), std::ref(simulation));
}

nlohmann::json verify_outcomes_to_json(const std::vector<VerifyOutcome>& outcomes) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& o : outcomes) {
    nlohmann::json e = {{"id", o.record.id}, {"chart", o.record.chart}, {"status", o.record.status},
                        {"printed", o.record.printed}, {"ours", o.ours}, {"difference", o.difference},
                        {"within", o.within}, {"ours_moved", o.ours_moved}, {"ok", o.ok}};
    if (!o.record.reading.empty()) e["reading"] = o.record.reading;
    if (o.ranged) e["range"] = {o.low, o.high};
    else e["tolerance"] = o.record.tolerance;
    if (o.record.ours) e["recorded_ours"] = *o.record.ours;
    j.push_back(std::move(e));
  }
  return j;
}

}  // namespace isu
