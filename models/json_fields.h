#pragma once
/// \file
/// Strict reading of JSON inputs: every object says which keys it allows, every
/// value is checked for type, and every error names the file and the field path
/// (e.g. "spec.json: gyro.one_sigma.bias: ..."). Units are read through units.h.
#include <initializer_list>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "models/units.h"

namespace isu {

/// Reads and parses a JSON file; a missing file or a syntax error is an InputError
/// naming the file (and the byte position of a syntax error).
nlohmann::json read_json_file(const std::string& path, const std::string& what);
/// The same for JSON text already in memory, labelled `label` in the message.
nlohmann::json parse_json_text(const std::string& text, const std::string& label);

/// The deepest nesting of arrays and objects a file may have. Our formats need 6; nlohmann copies and
/// dumps recursively, so a file nested thousands deep (a fuzzer's finding) would overflow the stack.
inline constexpr int kMaxJsonNesting = 64;

/// A JSON value for an error message: its text, shortened as excerpt() (models/input_error.h) shortens.
std::string json_excerpt(const nlohmann::json& v);

/// One JSON object read strictly: each getter checks the type and names the field in an InputError.
class JsonObject {
 public:
  /// `path` is the label of this object: "file.json" or "file.json: gyro.one_sigma".
  JsonObject(const nlohmann::json& j, std::string path);

  /// Whether the object has `key`.
  bool has(const std::string& key) const { return j_.contains(key); }
  /// The field path of `key`: "file.json: gyro.one_sigma.bias".
  std::string path(const std::string& key) const;
  /// Unknown keys are an error, with a did-you-mean suggestion.
  void allow_only(std::initializer_list<const char*> keys) const;
  /// The same for a list of keys.
  void allow_only(const std::vector<std::string>& keys) const;

  /// The value of `key` as it is; an InputError when it is missing.
  const nlohmann::json& raw(const std::string& key) const;
  /// The object at `key` (an InputError when missing or not an object).
  JsonObject child(const std::string& key) const;
  /// The string at `key`.
  std::string get_string(const std::string& key) const;
  /// The finite number at `key`.
  double get_number(const std::string& key) const;
  /// A number from `lo` to `hi`; outside, an InputError naming the field, the value and the range
  /// (in `unit`, e.g. "deg", when the number carries one by its key's name).
  double get_number(const std::string& key, double lo, double hi, const std::string& unit = "") const;
  /// An array of `size` finite numbers at `key`.
  std::vector<double> get_number_array(const std::string& key, std::size_t size) const;
  /// The same with every element from `lo` to `hi`.
  std::vector<double> get_number_array(const std::string& key, std::size_t size, double lo, double hi,
                                       const std::string& unit = "") const;
  /// A 3 x 3 matrix (three rows of three numbers) at `key`.
  Eigen::Matrix3d get_matrix3(const std::string& key) const;
  /// A three-element vector at `key`.
  Eigen::Vector3d get_vector3(const std::string& key) const;
  /// A string quantity with its unit ("0.1 deg/h"), converted to SI.
  double get_quantity(const std::string& key, Dimension expected, std::string_view examples) const;
  /// The same, zero or more / above zero; a value outside is refused naming the text given, its SI
  /// value with the SI unit, and what is allowed.
  double get_non_negative_quantity(const std::string& key, Dimension expected, std::string_view examples) const;
  /// The same, above zero.
  double get_positive_quantity(const std::string& key, Dimension expected, std::string_view examples) const;
  /// The object's keys, in order.
  std::vector<std::string> keys() const;

 private:
  const nlohmann::json& j_;
  std::string path_;
};

/// The closest of `candidates` to `word` (edit distance), or "" when none is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace isu
