#include <nlohmann/json.hpp>

#include "allocate/allocation.h"
#include "models/units.h"
#include "models/version.h"

namespace isu {

nlohmann::json allocation_to_json(const AllocateOptions& o, const AllocationResult& r) {
  nlohmann::json j;
  j["schema"] = "isu.allocation/1";
  j["isu_version"] = isu_version();
  j["inputs"] = {{"spec", o.budget.spec.name},
                 {"latitude_deg", o.budget.earth.latitude_rad / unit::kDeg},
                 {"dt_s", o.budget.dt_s ? nlohmann::json(*o.budget.dt_s) : nlohmann::json(nullptr)},
                 {"at_most_baseline", o.at_most_baseline},
                 {"weights", o.weights},
                 {"held", o.held},
                 {"at_least", o.at_least}};
  nlohmann::json targets = nlohmann::json::array();
  for (const auto& t : r.targets)
    targets.push_back({{"text", t.target.text},
                       {"orientation", t.target.orientation.name},
                       {"method", method_name(t.target.method)},
                       {"measure", t.target.navigation ? (t.target.navigation_axes == 3 ? "horizontal" : t.target.navigation_axes == 1 ? "north" : "east")
                                                       : measure_name(t.target.measure)},
                       {"worst_case", t.target.worst_case},
                       {"navigation", t.target.navigation},
                       {"navigation_time_s", t.target.navigation ? nlohmann::json(t.target.navigation_time_s) : nlohmann::json(nullptr)},
                       {"unit", t.target.navigation ? "m" : "rad"},
                       {"target", t.target.target_rad},
                       {"value", t.value_rad},
                       {"fixed", t.fixed_rad},
                       {"target_arcsec", t.target.navigation ? nlohmann::json(nullptr) : nlohmann::json(t.target.target_rad / unit::kArcsec)},
                       {"value_arcsec", t.target.navigation ? nlohmann::json(nullptr) : nlohmann::json(t.value_rad / unit::kArcsec)},
                       {"multiplier", t.multiplier},
                       {"binding", t.binding}});
  j["targets"] = targets;
  nlohmann::json terms = nlohmann::json::array();
  for (const auto& t : r.terms)
    terms.push_back({{"name", t.name},
                     {"unit", t.unit},
                     {"allowed_one_sigma", t.allowed},
                     {"baseline_one_sigma", t.baseline},
                     {"ratio_to_baseline", t.baseline > 0.0 ? nlohmann::json(t.allowed / t.baseline) : nlohmann::json(nullptr)},
                     {"weight", t.weight},
                     {"at_bound", t.at_bound},
                     {"free", t.free},
                     {"held", t.held},
                     {"at_least", t.at_least}});
  j["terms"] = terms;
  j["objective"] = r.objective;
  j["kkt"] = {{"stationarity", r.stationarity}, {"feasibility", r.feasibility}, {"complementarity", r.complementarity}};
  j["evaluations"] = r.iterations;
  j["notes"] = {"the spec's correlations are taken as zero (a correlation is not linear in the variances)",
                "with a data time the laboratory's tilt and vibration are terms (scales on their spectra); an instrument noise the spec "
                "has no terms for (the spectra's) is kept and takes its part of each target first",
                "a free term (no target depends on it) keeps its baseline one-sigma"};
  return j;
}

}  // namespace isu
