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

// A list of choices ("gyro,accelerometer" split by the caller), each a whole name as parse_enum takes
// it; "all" (or "both", for two) stands for every one, and the message lists it among the allowed.
template <typename E>
std::vector<E> parse_enum_list(const std::vector<std::string>& words, const std::string& field, const std::vector<E>& all,
                               const char* (*name)(E)) {
  std::vector<E> out;
  for (const auto& w : words) {
    if (w == "all" || (w == "both" && all.size() == 2)) {
      out.insert(out.end(), all.begin(), all.end());
      continue;
    }
    bool found = false;
    for (E e : all)
      if (w == name(e)) {
        out.push_back(e);
        found = true;
      }
    if (found) continue;
    std::vector<std::string> names;
    for (E e : all) names.emplace_back(name(e));
    names.emplace_back(all.size() == 2 ? "both" : "all");
    std::string allowed;
    for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
    const std::string guess = did_you_mean(w, names);
    throw InputError(field, "\"" + excerpt(w) + "\"" + (guess.empty() ? "" : " (did you mean \"" + guess + "\"?)") + "; allowed: " + allowed);
  }
  if (out.empty()) throw InputError(field, "empty; allowed: one or more names, or all");
  return out;
}

}  // namespace isu
