// isu.weights/1, read strictly: isu allocate's weights and least one-sigmas per group or term from a file.
#include <algorithm>

#include <nlohmann/json.hpp>

#include "allocate/allocation.h"
#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {

AllocationWeights load_allocation_weights(const std::string& path, const std::string& field) {
  const nlohmann::json j = read_json_file(path, field);
  const JsonObject root(j, path);
  root.allow_only({"schema", "comment", "weights", "at_least"});
  if (root.get_string("schema") != "isu.weights/1")
    throw InputError(root.path("schema"), "\"" + excerpt(root.get_string("schema")) + "\"; allowed: isu.weights/1");
  AllocationWeights w;
  if (root.has("weights")) {
    const JsonObject o = root.child("weights");
    for (const std::string& key : o.keys()) {
      const double v = o.get_number(key, 1e-6, 1e6);
      const std::vector<std::string> names = allocation_term_names();
      if (std::find(names.begin(), names.end(), key) == names.end()) {
        const std::string near = did_you_mean(key, names);
        throw InputError(o.path(key), "not a term or group" + (near.empty() ? std::string() : " (did you mean " + near + "?)") +
                                          "; allowed: a coefficient group (gyro.bias, ...), a term (gyro2.bias), autocollimator, quantization or noise");
      }
      w.weights[key] = v;
    }
  }
  if (root.has("at_least")) {
    const JsonObject o = root.child("at_least");
    for (const std::string& key : o.keys()) {
      const nlohmann::json& v = o.raw(key);
      if (!v.is_string()) throw InputError(o.path(key), json_excerpt(v) + "; allowed: a value with its unit, e.g. \"0.001 deg/h\"");
      w.at_least[key] = parse_at_least(key + "=" + v.get<std::string>(), o.path(key)).second;
    }
  }
  return w;
}

}  // namespace isu
