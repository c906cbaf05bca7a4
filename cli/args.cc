#include "cli/args.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {

Args::Args(int argc, char** argv, int first, const std::vector<std::string>& valued, const std::vector<std::string>& flags) {
  std::vector<std::string> all;
  for (const auto& v : valued) all.push_back("--" + v);
  for (const auto& f : flags) all.push_back("--" + f);
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    std::string inline_value;
    bool has_inline = false;
    if (const auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
      inline_value = a.substr(eq + 1);
      a = a.substr(0, eq);
      has_inline = true;
    }
    if (a.rfind("--", 0) != 0) throw InputError(a, "unexpected argument; options start with --");
    const std::string name = a.substr(2);
    if (std::find(valued.begin(), valued.end(), name) != valued.end()) {
      if (!has_inline) {
        if (i + 1 >= argc) throw InputError(a, "needs a value");
        inline_value = argv[++i];
      }
      values_[name].push_back(inline_value);
    } else if (std::find(flags.begin(), flags.end(), name) != flags.end()) {
      if (has_inline) throw InputError(a, "takes no value");
      flags_[name] = true;
    } else {
      std::string allowed;
      for (const auto& o : all) allowed += (allowed.empty() ? "" : ", ") + o;
      const std::string guess = did_you_mean(a, all);
      throw InputError(a, "unknown option" + (guess.empty() ? std::string() : " (did you mean " + guess + "?)") +
                              "; allowed: " + allowed);
    }
  }
}

std::string Args::value(const std::string& name) const { return values_.at(name).back(); }

std::string Args::value_or(const std::string& name, const std::string& fallback) const {
  return has(name) ? value(name) : fallback;
}

std::vector<std::string> Args::values(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

double parse_number(const std::string& text, const std::string& option) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw InputError(option, "\"" + text + "\" is not a number");
  return v;
}

}  // namespace isu

namespace isu {

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto c = s.find(',', start);
    out.push_back(s.substr(start, c == std::string::npos ? std::string::npos : c - start));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return out;
}

}  // namespace isu
