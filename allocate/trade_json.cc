// isu.trade/1: the trade table, the cheapest combination with its plan and spec, and the front.
#include <algorithm>

#include <nlohmann/json.hpp>

#include "allocate/trade.h"
#include "models/units.h"
#include "models/version.h"

namespace isu {
namespace {

nlohmann::json or_null(bool has, double v) { return has ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

nlohmann::json trade_to_json(const TradeOptions& o, const TradeResult& r) {
  const Catalogue& c = o.catalogue;
  nlohmann::json j;
  j["schema"] = "isu.trade/1";
  j["isu_version"] = isu_version();
  nlohmann::json targets = nlohmann::json::array();
  for (const auto& t : o.targets) targets.push_back(t.text);
  j["inputs"] = {{"catalogue", c.name},
                 {"currency", c.currency},
                 {"targets", targets},
                 {"latitude_deg", o.budget.earth.latitude_rad / unit::kDeg},
                 {"calibration_cost_per_hour", c.calibration_cost_per_hour},
                 {"alignment_cost_per_hour", c.alignment_cost_per_hour},
                 {"alignment_times_s", c.alignment_times_s},
                 {"weights", o.weights}};
  nlohmann::json candidates;
  for (const auto& [key, list] : {std::pair<const char*, const std::vector<CatalogueInstrument>*>{"gyros", &c.gyros}, {"accelerometers", &c.accelerometers}}) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& x : *list) a.push_back({{"name", x.name}, {"spec", x.source}, {"cost", x.cost}});
    candidates[key] = a;
  }
  nlohmann::json labs = nlohmann::json::array();
  for (const auto& x : c.laboratories)
    labs.push_back({{"name", x.name}, {"laboratory", x.laboratory.name}, {"cost", x.cost},
                    {"autocollimator_azimuth_arcsec", or_null(x.autocollimator_azimuth_rad.has_value(), x.autocollimator_azimuth_rad.value_or(0.0) / unit::kArcsec)},
                    {"autocollimator_zenith_arcsec", or_null(x.autocollimator_zenith_rad.has_value(), x.autocollimator_zenith_rad.value_or(0.0) / unit::kArcsec)},
                    {"table_axes", or_null(x.table.has_value(), x.table ? double(x.table->axes) : 0.0)}});
  candidates["laboratories"] = labs;
  j["candidates"] = candidates;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const TradeRow& x = r.rows[i];
    rows.push_back({{"gyro", c.gyros[x.gyro].name},
                    {"accelerometer", c.accelerometers[x.accelerometer].name},
                    {"laboratory", c.laboratories[x.laboratory].name},
                    {"data_time_s", x.data_time_s},
                    {"feasible", x.feasible},
                    {"failed_target", x.feasible ? nlohmann::json(nullptr) : nlohmann::json(x.failed_target)},
                    {"floor", x.feasible || x.failed_target.empty() ? nlohmann::json(nullptr) : nlohmann::json(x.floor)},
                    {"reason", x.feasible ? nlohmann::json(nullptr) : nlohmann::json(x.reason)},
                    {"calibrated_terms", x.calibrated_terms},
                    {"calibration_time_s", or_null(x.feasible, x.calibration_time_s)},
                    {"positions", x.positions},
                    {"alignment_time_s", or_null(x.feasible, x.alignment_time_s)},
                    {"hardware_cost", x.hardware_cost},
                    {"calibration_cost", or_null(x.feasible, x.calibration_cost)},
                    {"alignment_cost", or_null(x.feasible, x.alignment_cost)},
                    {"total_cost", or_null(x.feasible, x.total_cost)},
                    {"binding_target", x.feasible ? nlohmann::json(x.binding_target) : nlohmann::json(nullptr)},
                    {"binding_floor_ratio", or_null(x.feasible, x.binding_floor_ratio)},
                    {"pareto", std::find(r.pareto.begin(), r.pareto.end(), i) != r.pareto.end()},
                    {"cheapest", r.best && *r.best == i}});
  }
  j["rows"] = rows;
  j["pareto"] = r.pareto;
  if (r.best) {
    const TradeRow& b = r.rows[*r.best];
    j["best"] = {{"row", *r.best},
                 {"plan", b.plan ? calibration_plan_to_json(*b.plan) : nlohmann::json(nullptr)},
                 {"spec", b.spec ? spec_to_json(*b.spec) : nlohmann::json(nullptr)}};
  } else {
    j["best"] = nullptr;
  }
  j["notes"] = {"each row: the calibration one-sigmas allocated at its alignment data time with the hardware's noise, quantization and "
                "autocollimator held and no one-sigma above the instrument's own; the plan designed against those below it in the "
                "laboratory's noise and on its table; the alignment time the budget's time to target with the plan's one-sigmas",
                "binding_floor_ratio: the binding target's part that no calibration lowers (noise, quantization, laboratory) over the target",
                "pareto: no row is cheaper with a smaller binding_floor_ratio"};
  return j;
}

}  // namespace isu
