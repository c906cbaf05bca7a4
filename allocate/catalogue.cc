// isu.catalogue/1, read strictly: the candidates of isu allocate's trade (allocate/trade.h).
#include <filesystem>

#include <nlohmann/json.hpp>

#include "allocate/trade.h"
#include "calibration/noise_option.h"
#include "models/data_time.h"
#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {
namespace {

// A path in the catalogue, relative to the catalogue's own folder.
std::string beside(const std::string& catalogue_path, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(catalogue_path).parent_path() / p).lexically_normal().string();
}

double read_cost(const JsonObject& o, const std::string& key) {
  return o.get_number(key, 0.0, 1e15);
}

std::vector<JsonObject> items(const JsonObject& root, const std::string& key) {
  const nlohmann::json& arr = root.raw(key);
  if (!arr.is_array() || arr.empty())
    throw InputError(root.path(key), json_excerpt(arr) + "; allowed: an array of one or more candidates");
  if (arr.size() > 100) throw InputError(root.path(key), std::to_string(arr.size()) + " candidates; allowed: up to 100");
  std::vector<JsonObject> out;
  for (std::size_t i = 0; i < arr.size(); ++i) out.emplace_back(arr[i], root.path(key + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace

Catalogue load_catalogue(const std::string& path, const std::string& field) {
  const nlohmann::json j = read_json_file(path, field);
  const JsonObject root(j, path);
  root.allow_only({"schema", "name", "comment", "currency", "gyros", "accelerometers", "laboratories", "cost_per_hour", "alignment_times"});
  if (root.get_string("schema") != "isu.catalogue/1")
    throw InputError(root.path("schema"), "\"" + excerpt(root.get_string("schema")) + "\"; allowed: isu.catalogue/1");
  Catalogue c;
  c.name = root.has("name") ? root.get_string("name") : path;
  if (root.has("currency")) c.currency = root.get_string("currency");
  for (const auto& [key, list] : {std::pair<const char*, std::vector<CatalogueInstrument>*>{"gyros", &c.gyros}, {"accelerometers", &c.accelerometers}})
    for (const JsonObject& o : items(root, key)) {
      o.allow_only({"name", "spec", "cost", "comment"});
      CatalogueInstrument x;
      x.name = o.get_string("name");
      x.source = o.get_string("spec");
      x.cost = read_cost(o, "cost");
      x.spec = load_instrument_spec(beside(path, x.source), o.path("spec"));
      list->push_back(std::move(x));
    }
  for (const JsonObject& o : items(root, "laboratories")) {
    o.allow_only({"name", "laboratory", "autocollimator", "table", "cost", "comment"});
    CatalogueLaboratory x;
    x.name = o.get_string("name");
    x.cost = read_cost(o, "cost");
    const std::string lab = o.has("laboratory") ? o.get_string("laboratory") : "source";
    x.laboratory = laboratory_option(lab == "source" || lab == "none" ? lab : beside(path, lab), o.path("laboratory"));
    if (o.has("autocollimator")) {
      const JsonObject a = o.child("autocollimator");
      a.allow_only({"one_sigma", "comment"});
      const JsonObject s = a.child("one_sigma");
      s.allow_only({"azimuth", "zenith"});
      if (s.has("azimuth")) x.autocollimator_azimuth_rad = s.get_non_negative_quantity("azimuth", dim::kAngle, "1 arcsec, 5 urad");
      if (s.has("zenith")) x.autocollimator_zenith_rad = s.get_non_negative_quantity("zenith", dim::kAngle, "1 arcsec, 5 urad");
    }
    if (o.has("table")) {
      x.table = parse_table_limits(o.raw("table"), o.path("table"));
      std::string why;
      if (!x.table->IsValid(&why)) throw InputError(o.path("table"), why);
    }
    c.laboratories.push_back(std::move(x));
  }
  const JsonObject rates = root.child("cost_per_hour");
  rates.allow_only({"calibration", "alignment", "comment"});
  c.calibration_cost_per_hour = read_cost(rates, "calibration");
  c.alignment_cost_per_hour = read_cost(rates, "alignment");
  if (root.has("alignment_times")) {
    const nlohmann::json& arr = root.raw("alignment_times");
    if (!arr.is_array() || arr.empty() || arr.size() > 20)
      throw InputError(root.path("alignment_times"), json_excerpt(arr) + "; allowed: an array of 1 to 20 data times, e.g. [\"5 min\", \"10 min\"]");
    c.alignment_times_s.clear();
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string at = root.path("alignment_times[" + std::to_string(i) + "]");
      if (!arr[i].is_string()) throw InputError(at, json_excerpt(arr[i]) + "; allowed: a data time with its unit, e.g. \"10 min\"");
      const double t = parse_quantity(arr[i].get<std::string>(), dim::kTime, at, "10 min, 600 s");
      if (!(t >= kMinDataTimeS && t <= kMaxDataTimeS))
        throw InputError(at, "\"" + excerpt(arr[i].get<std::string>()) + "\"; allowed: " + std::to_string(kMinDataTimeS) + " s to 1e6 min");
      c.alignment_times_s.push_back(t);
    }
  }
  return c;
}

}  // namespace isu
