#pragma once
// The command-line reader (CLI11 underneath): "--name value" and "--name=value", repeatable
// options, flags, `--help`. Options come from the command's table (command_options.h). An unknown
// option is an InputError naming it, suggesting the nearest and listing the allowed; `--help`
// prints the command's options, with their units and defaults, and ends the command (HelpShown).
#include <map>
#include <string>
#include <vector>

#include "cli/command_options.h"
#include "models/units.h"

namespace isu {

// Thrown after `--help` has been printed; main returns 0.
struct HelpShown {};

class Args {
 public:
  // Reads argv[2..] for the command `spec` (argv[1] is its name).
  Args(int argc, char** argv, const CommandSpec& spec);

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

// The help of one command, as `isu CMD --help` prints it.
std::string command_help(const CommandSpec& spec);

// A decimal number, the whole text ("45", "-1.5e3"; not "0x2d", "45deg", " 45", "inf"); throws
// InputError naming `option` and the value.
double parse_number(const std::string& text, const std::string& option);

// A number option that also takes a unit (issue 29): "48.1deg", "10min", "10 min"; a bare number
// keeps the option's historical unit `bare_unit_si` (degrees for --latitude, minutes for --dt).
// Returns SI; throws InputError naming `option`, the value and the units allowed (`examples`).
double parse_number_or_quantity(const std::string& text, Dimension d, double bare_unit_si, const std::string& option,
                                const std::string& examples);

// "a,b,c" -> {"a", "b", "c"} (option values that list several choices).
std::vector<std::string> split_commas(const std::string& s);

}  // namespace isu
