#include "models/json_writer.h"

#include <array>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace isu {
namespace {

// Bytes that nlohmann's dump() copies unchanged into a string: printable ASCII but '"' and '\'.
bool plain(std::string_view s) {
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f || c == '"' || c == '\\') return false;
  }
  return true;
}

void append_string(std::string& out, std::string_view s) {
  if (plain(s)) {
    out += '"';
    out += s;
    out += '"';
  } else {
    // Escapes, control characters and UTF-8 (validated, refused when invalid): nlohmann's own.
    out += nlohmann::json(std::string(s)).dump();
  }
}

// "/" + step + rest (built by appending: GCC 12 warns, wrongly, of an overlapping copy in
// "/" + std::string, which inserts at the front).
std::string prefixed(const std::string& step, const std::string& rest) {
  std::string p(1, '/');
  p.append(step).append(rest);
  return p;
}

}  // namespace

void JsonWriter::begin_value() {
  if (levels_.empty()) {
    if (started_) throw std::logic_error("JsonWriter: a second value at the root");
    started_ = true;
    return;
  }
  Level& top = levels_.back();
  if (top.object) {
    if (!after_key_) throw std::logic_error("JsonWriter: a value in an object without its key");
    after_key_ = false;
    return;
  }
  if (top.count++ > 0) out_ += ',';
}

JsonWriter& JsonWriter::open(bool object) {
  begin_value();
  out_ += object ? '{' : '[';
  levels_.push_back({object, {}, 0});
  return *this;
}

JsonWriter& JsonWriter::close(bool object) {
  if (levels_.empty() || levels_.back().object != object || after_key_)
    throw std::logic_error(object ? "JsonWriter: end_object without its object" : "JsonWriter: end_array without its array");
  levels_.pop_back();
  out_ += object ? '}' : ']';
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view k) {
  if (levels_.empty() || !levels_.back().object || after_key_) throw std::logic_error("JsonWriter: a key outside an object");
  Level& top = levels_.back();
  // nlohmann::json keeps an object's members in a std::map: the text lists them in that order.
  if (top.count > 0 && !(std::string_view(top.last_key) < k))
    throw std::logic_error("JsonWriter: key \"" + std::string(k) + "\" after \"" + top.last_key +
                           "\"; an object's keys go in std::map order, as nlohmann::json writes them");
  if (top.count++ > 0) out_ += ',';
  append_string(out_, k);
  out_ += ':';
  top.last_key.assign(k);
  after_key_ = true;
  return *this;
}

void JsonWriter::note_non_finite(const std::string& inside) {
  if (!non_finite_.empty()) return;
  std::string where;
  for (const Level& l : levels_) {
    where += '/';
    if (l.object) where += l.last_key;
    else where += std::to_string(l.count - 1);
  }
  where += inside;
  non_finite_ = where.empty() ? "/" : where;
}

JsonWriter& JsonWriter::number(double v) {
  begin_value();
  if (!std::isfinite(v)) {
    out_ += "null";  // what nlohmann writes; the document is refused by whoever reads first_non_finite
    note_non_finite("");
    return *this;
  }
  std::array<char, 64> buf;
  char* end = nlohmann::detail::to_chars(buf.data(), buf.data() + buf.size(), v);
  out_.append(buf.data(), static_cast<std::size_t>(end - buf.data()));
  return *this;
}

JsonWriter& JsonWriter::integer(long long v) {
  begin_value();
  out_ += std::to_string(v);
  return *this;
}

JsonWriter& JsonWriter::boolean(bool v) {
  begin_value();
  out_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::string(std::string_view s) {
  begin_value();
  append_string(out_, s);
  return *this;
}

JsonWriter& JsonWriter::tree(const nlohmann::json& j) {
  begin_value();
  out_ += j.dump();
  if (std::string inside; non_finite_.empty() && find_non_finite(j, inside)) note_non_finite(inside);
  return *this;
}

// The path is built only for the one found (building it for every element took most of a
// check's time).
bool find_non_finite(const nlohmann::json& j, std::string& where) {
  if (j.is_number_float()) return !std::isfinite(j.get<double>());
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (find_non_finite(it.value(), where)) {
        where = prefixed(it.key(), where);
        return true;
      }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      if (find_non_finite(j[i], where)) {
        where = prefixed(std::to_string(i), where);
        return true;
      }
  }
  return false;
}

}  // namespace isu
