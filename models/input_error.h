#pragma once
// The one exception type for bad user input (JSON files, command-line values).
// Its message names the field (a dotted path, prefixed by the file when known),
// the offending value and what is allowed; `isu` prints it and exits with status 2.
#include <stdexcept>
#include <string>

namespace isu {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& field, const std::string& message)
      : std::runtime_error(field.empty() ? message : field + ": " + message), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// Numerical trouble that the user can fix by changing the input (a singular
// geometry, an orientation where a method degenerates): exit status 3.
class GeometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace isu
