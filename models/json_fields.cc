#include "models/json_fields.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/input_file.h"

namespace isu {

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  return parse_json_text(read_json_input_file(path, what), path);
}

namespace {

// The nesting depth of a JSON text, counted without recursion; brackets inside strings do not count.
int nesting_depth(const std::string& text) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

// Refuses a key given twice in one object (nlohmann keeps the last silently: a second "gyro"
// object replaced the first). Tracks the objects being parsed, with their key paths for the message.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const std::string& label) : label_(label) {}

  bool operator()(int, nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start: {
        std::string path;
        if (!frames_.empty()) path = frames_.back().object ? join(frames_.back().path, last_key_) : frames_.back().path + "[]";
        frames_.push_back({event == E::object_start, path, {}});
        break;
      }
      case E::key: {
        last_key_ = parsed.get<std::string>();
        Frame& f = frames_.back();
        if (!f.keys.insert(last_key_).second)
          throw InputError(label_ + ": " + (f.path.empty() ? "(top level)" : f.path),
                           "duplicate key \"" + excerpt(last_key_) + "\": given twice in this object (the second would silently "
                           "replace the first); allowed: each key once");
        break;
      }
      case E::object_end:
      case E::array_end:
        frames_.pop_back();
        break;
      case E::value:
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::string path;
    std::set<std::string> keys;
  };
  static std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

  std::string label_;
  std::vector<Frame> frames_;
  std::string last_key_;
};

}  // namespace

std::string json_excerpt(const nlohmann::json& v) { return excerpt(v.dump()); }

nlohmann::json parse_json_text(const std::string& text, const std::string& label) {
  if (const int depth = nesting_depth(text); depth > kMaxJsonNesting)
    throw InputError(label, "malformed JSON: arrays and objects nested " + std::to_string(depth) +
                                " deep; allowed: at most " + std::to_string(kMaxJsonNesting));
  try {
    return nlohmann::json::parse(text, DuplicateKeyCheck(label));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond a double (found by fuzzing: 7.8786487E2047344) is not a syntax error,
    // and nlohmann reports it apart; it is still bad input.
    throw InputError(label, std::string("malformed JSON: ") + e.what() + "; allowed: numbers within the range of a double");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(label, std::string("malformed JSON: ") + e.what());
  }
}

JsonObject::JsonObject(const nlohmann::json& j, std::string path) : j_(j), path_(std::move(path)) {
  if (!j_.is_object()) throw InputError(path_, "expected a JSON object, got " + std::string(j_.type_name()));
}

std::string JsonObject::path(const std::string& key) const { return join_field(path_, key); }

void JsonObject::allow_only(std::initializer_list<const char*> keys) const {
  allow_only(std::vector<std::string>(keys.begin(), keys.end()));
}

void JsonObject::allow_only(const std::vector<std::string>& allowed) const {
  for (const auto& [key, value] : j_.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string msg = "unknown key \"" + excerpt(key) + "\"";
    const std::string guess = did_you_mean(key, allowed);
    if (!guess.empty()) msg += " (did you mean \"" + excerpt(guess) + "\"?)";
    msg += "; allowed keys: ";
    for (std::size_t i = 0; i < allowed.size(); ++i) msg += (i ? ", " : "") + allowed[i];
    throw InputError(path_, msg);
  }
}

const nlohmann::json& JsonObject::raw(const std::string& key) const {
  if (!j_.contains(key)) throw InputError(path(key), "missing required field");
  return j_.at(key);
}

JsonObject JsonObject::child(const std::string& key) const { return JsonObject(raw(key), path(key)); }

std::string JsonObject::get_string(const std::string& key) const {
  const auto& v = raw(key);
  if (!v.is_string()) throw InputError(path(key), "expected a string, got " + json_excerpt(v));
  return v.get<std::string>();
}

double JsonObject::get_number(const std::string& key) const {
  const auto& v = raw(key);
  if (!v.is_number()) throw InputError(path(key), "expected a number, got " + json_excerpt(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(path(key), "expected a finite number");
  return d;
}

namespace {
void check_number_range(double v, double lo, double hi, const std::string& unit, const std::string& field) {
  if (v >= lo && v <= hi) return;
  const std::string u = unit.empty() ? "" : " " + unit;
  throw InputError(field, "got " + format_number(v) + u + "; allowed: from " + format_number(lo) + " to " + format_number(hi) + u);
}
}  // namespace

double JsonObject::get_number(const std::string& key, double lo, double hi, const std::string& unit) const {
  const double v = get_number(key);
  check_number_range(v, lo, hi, unit, path(key));
  return v;
}

std::vector<double> JsonObject::get_number_array(const std::string& key, std::size_t size, double lo, double hi,
                                                 const std::string& unit) const {
  auto v = get_number_array(key, size);
  for (std::size_t i = 0; i < v.size(); ++i) check_number_range(v[i], lo, hi, unit, path(key) + "[" + std::to_string(i) + "]");
  return v;
}

std::vector<double> JsonObject::get_number_array(const std::string& key, std::size_t size) const {
  const auto& v = raw(key);
  if (!v.is_array() || v.size() != size)
    throw InputError(path(key), "expected an array of " + std::to_string(size) + " numbers, got " + json_excerpt(v));
  std::vector<double> out;
  for (const auto& e : v) {
    if (!e.is_number()) throw InputError(path(key), "expected numbers, got " + json_excerpt(e));
    out.push_back(e.get<double>());
  }
  return out;
}

Eigen::Vector3d JsonObject::get_vector3(const std::string& key) const {
  const auto v = get_number_array(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

Eigen::Matrix3d JsonObject::get_matrix3(const std::string& key) const {
  const auto& v = raw(key);
  if (!v.is_array() || v.size() != 3)
    throw InputError(path(key), "expected a 3x3 matrix as three rows of three numbers, got " + json_excerpt(v));
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    const auto& row = v[std::size_t(i)];
    if (!row.is_array() || row.size() != 3)
      throw InputError(path(key), "row " + std::to_string(i) + " must have three numbers, got " + json_excerpt(row));
    for (int k = 0; k < 3; ++k) {
      if (!row[std::size_t(k)].is_number())
        throw InputError(path(key), "expected numbers, got " + json_excerpt(row[std::size_t(k)]));
      m(i, k) = row[std::size_t(k)].get<double>();
    }
  }
  return m;
}

double JsonObject::get_quantity(const std::string& key, Dimension expected, std::string_view examples) const {
  const auto& v = raw(key);
  if (v.is_number()) {
    // A bare JSON number is accepted only where no unit is needed, or for zero.
    return parse_quantity(v.dump(), expected, path(key), examples);
  }
  if (!v.is_string())
    throw InputError(path(key), "expected a quantity string with its unit (e.g. \"" + std::string(examples) +
                                    "\"), got " + json_excerpt(v));
  const double value = parse_quantity(v.get<std::string>(), expected, path(key), examples);
  return value;
}

namespace {
std::string given_text(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }
}  // namespace

double JsonObject::get_non_negative_quantity(const std::string& key, Dimension expected, std::string_view examples) const {
  const double v = get_quantity(key, expected, examples);
  if (v < 0.0)
    throw InputError(path(key), "\"" + excerpt(given_text(raw(key))) + "\" (" + format_si(v, expected) + ") is negative; allowed: zero or more");
  return v;
}

double JsonObject::get_positive_quantity(const std::string& key, Dimension expected, std::string_view examples) const {
  const double v = get_quantity(key, expected, examples);
  if (!(v > 0.0))
    throw InputError(path(key), "\"" + excerpt(given_text(raw(key))) + "\" (" + format_si(v, expected) + "); allowed: above zero");
  return v;
}

std::vector<std::string> JsonObject::keys() const {
  std::vector<std::string> k;
  for (const auto& [key, value] : j_.items()) k.push_back(key);
  return k;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

}  // namespace isu
