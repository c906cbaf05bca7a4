#pragma once
/// \file
/// The one exception type for bad user input (JSON files, command-line values).
/// Its message names the field (a dotted path, prefixed by the file when known),
/// the offending value and what is allowed; `isu` prints it and exits with status 2.
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace isu {

/// Bad input: a message naming the field, the value and what is allowed.
class InputError : public std::runtime_error {
 public:
  /// The error of `field` ("" when none), with `message`.
  InputError(const std::string& field, const std::string& message)
      : std::runtime_error(field.empty() ? message : field + ": " + message), field_(field) {}
  /// The field named.
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// Bad input of one kind the callers tell apart: a file or folder that does not exist (ENOENT). The
/// command line treats it as any bad input (exit 2); Python raises FileNotFoundError for it.
class MissingFileError : public InputError {
 public:
  /// As InputError.
  using InputError::InputError;
};

/// A value as a message quotes it: up to 80 characters as it is; longer, its first 30 and its last 40
/// (each cut at a whole UTF-8 character) about "...", so that the message stays one line and a path
/// keeps its file name ("/a/very/long/folder/.../and/the/file.json").
inline std::string excerpt(std::string_view text) {
  if (text.size() <= 80) return std::string(text);
  const auto continuation = [&](std::size_t i) { return (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80; };
  std::size_t head = 30;
  while (head > 0 && continuation(head)) --head;
  std::size_t tail = text.size() - 40;
  while (tail < text.size() && continuation(tail)) ++tail;
  // Appended, not operator+ (GCC 12 warns falsely, -Wrestrict, on that).
  std::string out(text.substr(0, head));
  out.append("...").append(text.substr(tail));
  return out;
}

/// "cannot open file "PATH": REASON; allowed: ..." (the system's reason for `error_number`, an errno), as
/// MissingFileError for ENOENT and InputError otherwise.
[[noreturn]] inline void throw_cannot_open(const std::string& field, const std::string& path, int error_number) {
  std::string why("cannot open file \"");  // appended: GCC 12 warns falsely (-Wrestrict) on literal + string
  why.append(excerpt(path)).append("\": ").append(std::strerror(error_number)).append("; allowed: an existing file this user may read");
  if (error_number == ENOENT) throw MissingFileError(field, why);
  throw InputError(field, why);
}

/// The path of `key` inside the field labelled `label`: a label is "file.json" or "file.json: a.b",
/// so the first key follows ": " and the next ones a dot ("file.json: gyro.mounting", never
/// "file.json.gyro"). A label without a file ("--set") works the same way; a label that ends in a
/// dot is the engine's struct path ("BudgetRequest.spec.") and takes the key as it is.
inline std::string join_field(const std::string& label, const std::string& key) {
  if (label.empty() || label.back() == '.') return label + key;
  return label.find(": ") == std::string::npos ? label + ": " + key : label + "." + key;
}

/// Numerical trouble that the user can fix by changing the input (a singular
/// geometry, an orientation where a method degenerates): exit status 3.
class GeometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output that could not be written (a full disk, a closed pipe, a failed rename): exit status 5.
/// Its message names the path and the system's reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace isu
