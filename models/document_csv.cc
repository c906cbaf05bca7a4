#include "models/document_csv.h"

#include <cctype>
#include <stdexcept>

namespace isu {
namespace {

using nlohmann::json;

// A value as a field: numbers to the shortest text that reads back (nlohmann's), strings as
// they are, null and absent as empty.
std::string field(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

const json& at_or_null(const json& j, const char* key) {
  static const json null;
  return j.is_object() && j.contains(key) ? j.at(key) : null;
}

// The column index of `name`, added to the header when new (rows then pad to its length).
std::size_t column(CsvTable& t, const std::string& name) {
  for (std::size_t i = 0; i < t.header.size(); ++i)
    if (t.header[i] == name) return i;
  t.header.push_back(name);
  return t.header.size() - 1;
}

void set(CsvTable& t, std::vector<std::string>& row, const std::string& name, const std::string& value) {
  const std::size_t c = column(t, name);
  if (row.size() <= c) row.resize(c + 1);
  row[c] = value;
}

void pad(CsvTable& t) {
  for (auto& r : t.rows) r.resize(t.header.size());
}

std::string join(const std::string& a, const std::string& b) { return b.empty() ? a : a + "_" + b; }

}  // namespace

std::string csv_text(const CsvTable& t) {
  std::string out;
  auto line = [&](const std::vector<std::string>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i) out += ',';
      const std::string& f = fields[i];
      if (f.find_first_of(",\"\r\n") == std::string::npos) {
        out += f;
        continue;
      }
      out += '"';
      for (const char c : f) out += c == '"' ? std::string("\"\"") : std::string(1, c);
      out += '"';
    }
    out += '\n';
  };
  line(t.header);
  for (const auto& r : t.rows) line(r);
  return out;
}

std::string unit_suffix(const std::string& unit) {
  if (unit.empty() || unit == "1") return "";
  std::string out;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    const char c = unit[i];
    if (c == '/') out += "_per_";
    else if (c == '^') continue;
    else if (c == ' ' || c == '*') out += '_';
    else if (c == '(' || c == ')') continue;
    else out += char(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

CsvTable budget_csv(const json& doc) {
  CsvTable t;
  t.header = {"orientation", "method"};
  for (const auto& r : doc.at("results")) {
    std::vector<std::string> row = {field(r.at("orientation")), field(r.at("method"))};
    for (const char* block : {"one_sigma", "worst_case", "quantization", "quantization_one_sigma", "noise", "combined"}) {
      const json& b = at_or_null(r, block);
      if (!b.is_object()) continue;
      const json& cone = at_or_null(b, "cone_angles_arcsec");
      for (const char* axis : {"up", "east", "north"}) set(t, row, std::string(block) + "_" + axis + "_arcsec", field(at_or_null(cone, axis)));
      set(t, row, std::string(block) + "_total_arcsec", field(at_or_null(b, "total_rotation_arcsec")));
      set(t, row, std::string(block) + "_azimuth_arcsec", field(at_or_null(b, "azimuth_arcsec")));
    }
    t.rows.push_back(std::move(row));
  }
  pad(t);
  return t;
}

CsvTable caltime_csv(const json& doc) {
  CsvTable t;
  t.header = {"sensor", "axis", "bubble", "kernel", "dt_s"};
  for (const auto& c : doc.at("curves")) {
    const json& dt = c.at("dt_s");
    const json& units = at_or_null(at_or_null(c, "noise"), "units");
    for (std::size_t i = 0; i < dt.size(); ++i) {
      std::vector<std::string> row = {field(c.at("sensor")), field(c.at("axis")), field(c.at("bubble")), field(at_or_null(c, "kernel")),
                                      field(dt[i])};
      for (const char* part : {"quantization", "noise"}) {
        const json& p = at_or_null(c, part);
        if (!p.is_object()) continue;
        for (const auto& [beta, values] : p.items()) {
          if (!values.is_array() || i >= values.size() || !values[i].is_number()) continue;
          const std::string unit = units.is_object() && units.contains(beta) ? units.at(beta).get<std::string>() : "";
          set(t, row, join(std::string(part) + "_" + beta, unit_suffix(unit)), field(values[i]));
        }
      }
      // Each source's share of the noise variance: "variance_sensor_noise_deg_per_h2".
      const json& shares = at_or_null(c, "variance_contributions");
      if (shares.is_array())
        for (const auto& v : shares) {
          const json& values = at_or_null(v, "variance");
          if (values.is_array() && i < values.size())
            set(t, row, join("variance_" + field(at_or_null(v, "source")), unit_suffix(field(at_or_null(v, "unit")))), field(values[i]));
        }
      const json& allan = at_or_null(c, "allan_deviation");
      if (allan.is_object() && at_or_null(allan, "value").is_array() && i < allan.at("value").size()) {
        set(t, row, "allan_tau_s", field(allan.at("tau_s")[i]));
        set(t, row, join("allan_deviation", unit_suffix(field(at_or_null(allan, "unit")))), field(allan.at("value")[i]));
      }
      t.rows.push_back(std::move(row));
    }
  }
  pad(t);
  return t;
}

CsvTable allan_csv(const json& doc) {
  CsvTable t;
  t.header = {"channel", "deviation", "tau_s", "m"};
  for (const auto& ch : doc.at("channels")) {
    const std::string unit = unit_suffix(field(at_or_null(ch, "unit")));
    const json& devs = at_or_null(ch, "deviations");
    if (!devs.is_object()) continue;
    for (const auto& [name, points] : devs.items())
      for (const auto& p : points) {
        std::vector<std::string> row = {field(ch.at("channel")), name, field(at_or_null(p, "tau_s")), field(at_or_null(p, "m"))};
        set(t, row, join("value", unit), field(at_or_null(p, "deviation")));
        set(t, row, join("low", unit), field(at_or_null(p, "low")));
        set(t, row, join("high", unit), field(at_or_null(p, "high")));
        set(t, row, "edf", field(at_or_null(p, "edf")));
        set(t, row, "alpha", field(at_or_null(p, "alpha")));
        set(t, row, "noise_identified_by", field(at_or_null(p, "noise_identified_by")));
        t.rows.push_back(std::move(row));
      }
  }
  pad(t);
  return t;
}

CsvTable calibration_csv(const json& doc) {
  CsvTable t;
  t.header = {"name"};
  for (const auto& p : doc.at("parameters")) {
    std::vector<std::string> row = {field(p.at("name"))};
    for (const auto& [k, v] : p.items())
      if (k != "name") set(t, row, k, field(v));
    t.rows.push_back(std::move(row));
  }
  pad(t);
  return t;
}

CsvTable navigation_csv(const json& doc) {
  CsvTable t;
  t.header = {"time_s"};
  const json& times = doc.at("times_s");
  struct Group {
    const char* key;
    const char* prefix;
    const char* unit;
    std::vector<const char*> axes;
  };
  const Group groups[] = {{"position_one_sigma_m", "position", "m", {"north", "east", "down", "horizontal"}},
                          {"velocity_one_sigma_m_s", "velocity", "m_per_s", {"north", "east", "down"}},
                          {"attitude_error_ned_one_sigma_rad", "attitude_error", "rad", {"north", "east", "down"}},
                          {"attitude_one_sigma_rad", "attitude", "rad", {"roll", "pitch", "heading"}}};
  for (std::size_t i = 0; i < times.size(); ++i) {
    std::vector<std::string> row = {field(times[i])};
    for (const auto& g : groups) {
      const json& block = at_or_null(doc, g.key);
      if (!block.is_object()) continue;
      for (const char* axis : g.axes) {
        const json& values = at_or_null(block, axis);
        if (values.is_array() && i < values.size()) set(t, row, std::string(g.prefix) + "_" + axis + "_one_sigma_" + g.unit, field(values[i]));
      }
    }
    const json& cep = at_or_null(doc, "cep50_m");
    if (cep.is_array() && i < cep.size()) set(t, row, "cep50_m", field(cep[i]));
    t.rows.push_back(std::move(row));
  }
  pad(t);
  return t;
}

CsvTable document_csv(const json& doc) {
  const std::string schema = doc.is_object() ? doc.value("schema", "") : "";
  if (schema == "isu.budget/1") return budget_csv(doc);
  if (schema == "isu.caltime/1") return caltime_csv(doc);
  if (schema == "isu.allan/1") return allan_csv(doc);
  if (schema == "isu.calibration/1") return calibration_csv(doc);
  if (schema == "isu.navigate/1") return navigation_csv(doc);
  throw std::invalid_argument("document_csv: no table for the schema \"" + schema + "\"");
}

}  // namespace isu
