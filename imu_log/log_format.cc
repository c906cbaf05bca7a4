// The description of a log's columns (docs/lab-data.md, "Log formats"): a JSON file
// (isu.log-format/1) or the same keys inline, comma-separated.
#include "imu_log/imu_log.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/units.h"

namespace isu {
namespace {

// "rate:deg/s", "increment:counts", "acceleration:g" -> the channel's format.
ChannelFormat channel(const std::string& text, bool gyro, const std::string& field) {
  const auto colon = text.find(':');
  const std::string kind = colon == std::string::npos ? text : text.substr(0, colon);
  const std::string unit = colon == std::string::npos ? "" : text.substr(colon + 1);
  ChannelFormat c;
  const char* rate_word = gyro ? "rate" : "acceleration";
  if (kind == rate_word || (!gyro && kind == "rate")) c.kind = ChannelKind::kRate;
  else if (kind == "increment") c.kind = ChannelKind::kIncrement;
  else
    throw InputError(field, "\"" + excerpt(text) + "\": the " + std::string(gyro ? "gyro" : "accelerometer") + " channels are " +
                                "KIND:UNIT; allowed kinds: " + rate_word + ", increment (e.g. " +
                                (gyro ? "rate:deg/s, increment:rad, rate:counts" : "acceleration:m/s^2, increment:m/s, acceleration:counts") + ")");
  if (unit.empty()) throw InputError(field, "\"" + excerpt(text) + "\" gives no unit; allowed: KIND:UNIT, a unit or counts");
  c.unit_text = unit;
  if (unit == "counts" || unit == "count" || unit == "lsb" || unit == "LSB") {
    c.counts = true;
    return c;
  }
  const Dimension d = gyro ? (c.kind == ChannelKind::kRate ? dim::kAngularRate : dim::kAngle)
                           : (c.kind == ChannelKind::kRate ? dim::kAcceleration : dim::kVelocity);
  c.unit_si = parse_quantity("1 " + unit, d, field, gyro ? (c.kind == ChannelKind::kRate ? "rad/s, deg/s, counts" : "rad, deg, counts")
                                                         : (c.kind == ChannelKind::kRate ? "m/s^2, g, counts" : "m/s, counts"));
  return c;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace

bool LogFormat::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(time_unit_s > 0.0) || !std::isfinite(time_unit_s)) return fail("LogFormat.time_unit_s: " + format_number(time_unit_s) + "; allowed: above 0");
  for (const auto* c : {&gyro, &accel})
    if (!c->counts && !(c->unit_si > 0.0)) return fail("LogFormat." + std::string(c == &gyro ? "gyro" : "accel") + ".unit_si: above 0");
  if (!columns.empty()) {
    if (columns.size() != 7) return fail("LogFormat.columns: " + std::to_string(columns.size()) + " names; allowed: 7 (t gx gy gz ax ay az, - to skip)");
    for (const char* need : {"t", "gx", "gy", "gz", "ax", "ay", "az"})
      if (std::count(columns.begin(), columns.end(), std::string(need)) != 1)
        return fail(std::string("LogFormat.columns: \"") + need + "\" must appear once; allowed: t gx gy gz ax ay az in any order");
  }
  return true;
}

LogFormat parse_log_format(const std::string& text, const std::string& field) {
  LogFormat f;
  std::vector<std::pair<std::string, std::string>> items;
  std::string label = field;
  if (text.size() > 5 && text.compare(text.size() - 5, 5, ".json") == 0) {
    const nlohmann::json j = read_json_file(text, field);
    const JsonObject o(j, text);
    o.allow_only({"schema", "comment", "time", "gyro", "accelerometer", "columns"});
    if (o.has("schema") && o.get_string("schema") != "isu.log-format/1")
      throw InputError(o.path("schema"), "unknown schema; allowed: isu.log-format/1");
    for (const char* k : {"time", "gyro", "accelerometer"})
      if (o.has(k)) items.emplace_back(k, o.get_string(k));
    if (o.has("columns")) {
      const auto& c = o.raw("columns");
      if (!c.is_array()) throw InputError(o.path("columns"), "expected an array of names, e.g. [\"t\", \"gx\", ...]");
      std::string joined;
      for (const auto& n : c) {
        if (!n.is_string()) throw InputError(o.path("columns"), "expected names, got " + json_excerpt(n));
        joined += (joined.empty() ? "" : ":") + n.get<std::string>();
      }
      items.emplace_back("columns", joined);
    }
    label = text;
  } else {
    for (const auto& part : split(text, ',')) {
      const auto eq = part.find('=');
      if (eq == std::string::npos)
        throw InputError(field, "\"" + excerpt(part) + "\": expected KEY=VALUE; allowed keys: time, gyro, accelerometer, columns "
                                "(e.g. time=s,gyro=rate:counts,accelerometer=acceleration:counts)");
      items.emplace_back(part.substr(0, eq), part.substr(eq + 1));
    }
  }
  std::vector<std::string> given;
  for (const auto& [key, value] : items) {
    const std::string at = label == field ? field + " " + key : join_field(label, key);
    // Each key once: "time=s,time=ms" would leave the last to win unseen.
    const std::string canonical = key == "accel" ? "accelerometer" : key;
    if (std::find(given.begin(), given.end(), canonical) != given.end())
      throw InputError(at, "given twice; allowed: each of time, gyro, accelerometer, columns once");
    given.push_back(canonical);
    if (key == "time") {
      // The time units of recorded logs: seconds, milli-, micro- and nanoseconds (robot logs stamp ns).
      static const std::vector<std::pair<std::string, double>> kTimeUnits = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"ns", 1e-9}};
      const std::string& unit = value;  // clang 14 cannot capture a structured binding
      const auto it = std::find_if(kTimeUnits.begin(), kTimeUnits.end(), [&](const auto& u) { return u.first == unit; });
      if (it == kTimeUnits.end()) throw InputError(at, "\"" + excerpt(value) + "\"; allowed: s, ms, us, ns");
      f.time_unit_s = it->second;
    }
    else if (key == "gyro") f.gyro = channel(value, true, at);
    else if (key == "accelerometer" || key == "accel") f.accel = channel(value, false, at);
    else if (key == "columns") f.columns = split(value, ':');
    else {
      const std::string guess = did_you_mean(key, {"time", "gyro", "accelerometer", "columns"});
      throw InputError(at, "unknown key" + (guess.empty() ? "" : " (did you mean \"" + guess + "\"?)") +
                               "; allowed: time, gyro, accelerometer, columns");
    }
  }
  if (std::string why; !f.IsValid(&why)) throw InputError(label, why);
  return f;
}

}  // namespace isu
