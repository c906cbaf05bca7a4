#pragma once
// A streaming JSON writer whose text is byte for byte what nlohmann::json's compact dump() gives
// for the same document: keys in std::map order (the writer refuses keys out of that order, so a
// document written by hand cannot drift from the tree's), numbers by nlohmann's own shortest
// round-trip conversion, strings escaped as nlohmann escapes them. It exists for the large
// outputs (the budget of many orientations), where building the tree first costs ten times the
// arithmetic and megabytes of short-lived nodes.
//
// Non-finite numbers are written as nlohmann writes them ("null"), and the first one's JSON
// pointer is kept: the caller refuses the document (require_finite's rule) before writing it.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace isu {

class JsonWriter {
 public:
  explicit JsonWriter(std::string& out) : out_(out) {}

  JsonWriter& begin_object() { return open(true); }
  JsonWriter& end_object() { return close(true); }
  JsonWriter& begin_array() { return open(false); }
  JsonWriter& end_array() { return close(false); }
  // The next member's key. Throws std::logic_error if it does not follow the previous key of
  // this object in std::map order, or outside an object.
  JsonWriter& key(std::string_view k);

  JsonWriter& number(double v);
  JsonWriter& integer(long long v);
  JsonWriter& boolean(bool v);
  JsonWriter& string(std::string_view s);
  // A subtree built as nlohmann::json (small parts: the spec, the targets), written by its own dump.
  JsonWriter& tree(const nlohmann::json& j);

  // key(k) then the value.
  JsonWriter& field(std::string_view k, double v) { return key(k).number(v); }
  JsonWriter& field(std::string_view k, bool v) { return key(k).boolean(v); }
  JsonWriter& field(std::string_view k, const char* v) { return key(k).string(v); }
  JsonWriter& field(std::string_view k, std::string_view v) { return key(k).string(v); }
  JsonWriter& field(std::string_view k, const std::string& v) { return key(k).string(v); }

  // The JSON pointer of the first non-finite number written, or empty. A non-finite number at
  // the root has the pointer "/".
  const std::string& first_non_finite() const { return non_finite_; }
  bool complete() const { return levels_.empty() && started_; }

 private:
  struct Level {
    bool object = false;
    std::string last_key;   // object: the current member's key (valid once count > 0)
    long long count = 0;    // members or elements begun so far
  };
  JsonWriter& open(bool object);
  JsonWriter& close(bool object);
  void begin_value();  // the comma before a member or element, and its place for the pointer
  void note_non_finite(const std::string& inside);

  std::string& out_;
  std::vector<Level> levels_;
  bool after_key_ = false;
  bool started_ = false;
  std::string non_finite_;
};

// The JSON pointer of the first non-finite number in `j` (document order), appended to `where`;
// false if there is none.
bool find_non_finite(const nlohmann::json& j, std::string& where);

}  // namespace isu
