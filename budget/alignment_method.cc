#include "budget/alignment_method.h"

#include "models/input_error.h"

namespace isu {

const char* method_name(Method m) {
  switch (m) {
    case Method::kLevel: return "level";
    case Method::kGyrocompass: return "gyrocompass";
    case Method::kMirror: return "mirror";
  }
  return "?";
}

Method parse_method(const std::string& name, const std::string& field) {
  if (name == "level") return Method::kLevel;
  if (name == "gyrocompass") return Method::kGyrocompass;
  if (name == "mirror") return Method::kMirror;
  throw InputError(field, "unknown method \"" + excerpt(name) + "\"; allowed: level, gyrocompass, mirror, all");
}

std::vector<Method> parse_methods(const std::vector<std::string>& words, const std::string& field) {
  std::vector<Method> out;
  for (const auto& w : words) {
    if (w == "all") return {Method::kLevel, Method::kGyrocompass, Method::kMirror};
    out.push_back(parse_method(w, field));
  }
  if (out.empty()) throw InputError(field, "empty; allowed: level, gyrocompass, mirror, all");
  return out;
}

AlignmentAids parse_aids(const std::string& list, const std::string& field) {
  AlignmentAids aids;
  if (list == "none" || list.empty()) return aids;
  std::size_t start = 0;
  for (;;) {
    const auto comma = list.find(',', start);
    const std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item == "latitude") aids.known_latitude = true;
    else if (item == "g") aids.known_gravity = true;
    else if (item == "omega") aids.known_earth_rate = true;
    else if (item == "zenith") aids.known_zenith = true;
    else throw InputError(field, "unknown aid \"" + excerpt(item) + "\"; allowed: latitude, g, omega, zenith (comma-separated) or none");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return aids;
}

std::string aids_to_string(const AlignmentAids& a) {
  std::string s;
  auto add = [&](bool on, const char* n) {
    if (!on) return;
    if (!s.empty()) s += ',';
    s += n;
  };
  add(a.known_latitude, "latitude");
  add(a.known_gravity, "g");
  add(a.known_earth_rate, "omega");
  add(a.known_zenith, "zenith");
  return s.empty() ? "none" : s;
}

}  // namespace isu
