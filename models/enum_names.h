#pragma once
// One strict string-to-enum parser for every named choice (methods, sensors, axes, bubble models,
// kernels): the whole name or an InputError naming the field and the value and listing the
// allowed names, with the nearest suggested. "gyr" is not "gyro", and not "accelerometer".
#include <string>
#include <vector>

#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {

template <typename E>
E parse_enum(const std::string& text, const std::string& field, const std::vector<E>& all, const char* (*name)(E),
             const char* what = "") {
  std::vector<std::string> names;
  for (E e : all) {
    if (text == name(e)) return e;
    names.emplace_back(name(e));
  }
  std::string allowed;
  for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
  const std::string guess = did_you_mean(text, names);
  throw InputError(field, std::string(*what ? "unknown " : "") + what + (*what ? " " : "") + "\"" + excerpt(text) + "\"" +
                              (guess.empty() ? "" : " (did you mean \"" + guess + "\"?)") + "; allowed: " + allowed);
}

}  // namespace isu
