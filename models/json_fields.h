#pragma once
// Strict reading of JSON inputs: every object says which keys it allows, every
// value is checked for type, and every error names the file and the field path
// (e.g. "spec.json: gyro.one_sigma.bias: ..."). Units are read through units.h.
#include <initializer_list>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "models/units.h"

namespace isu {

// Reads and parses a JSON file; a missing file or a syntax error is an InputError
// naming the file (and the byte position of a syntax error).
nlohmann::json read_json_file(const std::string& path, const std::string& what);
// The same for JSON text already in memory, labelled `label` in the message.
nlohmann::json parse_json_text(const std::string& text, const std::string& label);

// The deepest nesting of arrays and objects a file may have. Our formats need 6; nlohmann copies and
// dumps recursively, so a file nested thousands deep (a fuzzer's finding) would overflow the stack.
inline constexpr int kMaxJsonNesting = 64;

// A JSON value for an error message: its text, shortened as excerpt() (models/input_error.h) shortens.
std::string json_excerpt(const nlohmann::json& v);

class JsonObject {
 public:
  // `path` is the label of this object: "file.json" or "file.json: gyro.one_sigma".
  JsonObject(const nlohmann::json& j, std::string path);

  bool has(const std::string& key) const { return j_.contains(key); }
  std::string path(const std::string& key) const;
  // Unknown keys are an error, with a did-you-mean suggestion.
  void allow_only(std::initializer_list<const char*> keys) const;
  void allow_only(const std::vector<std::string>& keys) const;

  const nlohmann::json& raw(const std::string& key) const;
  JsonObject child(const std::string& key) const;
  std::string get_string(const std::string& key) const;
  double get_number(const std::string& key) const;
  // A number from `lo` to `hi`; outside, an InputError naming the field, the value and the range
  // (in `unit`, e.g. "deg", when the number carries one by its key's name).
  double get_number(const std::string& key, double lo, double hi, const std::string& unit = "") const;
  std::vector<double> get_number_array(const std::string& key, std::size_t size) const;
  // The same with every element from `lo` to `hi`.
  std::vector<double> get_number_array(const std::string& key, std::size_t size, double lo, double hi,
                                       const std::string& unit = "") const;
  Eigen::Matrix3d get_matrix3(const std::string& key) const;
  Eigen::Vector3d get_vector3(const std::string& key) const;
  // A string quantity with its unit ("0.1 deg/h"), converted to SI.
  double get_quantity(const std::string& key, Dimension expected, std::string_view examples) const;
  // The same, zero or more / above zero; a value outside is refused naming the text given, its SI
  // value with the SI unit, and what is allowed.
  double get_non_negative_quantity(const std::string& key, Dimension expected, std::string_view examples) const;
  double get_positive_quantity(const std::string& key, Dimension expected, std::string_view examples) const;
  std::vector<std::string> keys() const;

 private:
  const nlohmann::json& j_;
  std::string path_;
};

// The closest of `candidates` to `word` (edit distance), or "" when none is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace isu
