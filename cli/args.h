#pragma once
// A small command-line reader: "--name value" and "--name=value", repeatable options,
// flags; unknown options are an InputError naming the option and listing the allowed.
#include <map>
#include <string>
#include <vector>

namespace isu {

class Args {
 public:
  // `valued` lists options that take a value, `flags` those that do not.
  Args(int argc, char** argv, int first, const std::vector<std::string>& valued, const std::vector<std::string>& flags);

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  // The last value given for the option.
  std::string value(const std::string& name) const;
  std::string value_or(const std::string& name, const std::string& fallback) const;
  // Every value given (for repeatable options).
  std::vector<std::string> values(const std::string& name) const;

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::map<std::string, bool> flags_;
};

double parse_number(const std::string& text, const std::string& option);

// "a,b,c" -> {"a", "b", "c"} (option values that list several choices).
std::vector<std::string> split_commas(const std::string& s);

}  // namespace isu
