#pragma once
// Every command's options, with the value they take, its unit and its default: the one table
// that `isu CMD --help` prints and the option reader (args.h) accepts. Option names are a
// contract: add freely, rename none.
#include <string>
#include <vector>

namespace isu {

struct OptionSpec {
  std::string name;   // without the leading "--"
  std::string value;  // what it takes ("DEG", "FILE|-"); empty for a flag
  std::string help;   // what it does, its unit and its default
  bool repeatable = false;
};

struct CommandSpec {
  std::string name;     // "budget"
  std::string usage;    // what follows "isu NAME" when the options alone do not say it
  std::string summary;  // one paragraph
  std::vector<OptionSpec> options;
};

// Every command, in the order `isu --help` lists them.
const std::vector<CommandSpec>& command_specs();
// Throws std::out_of_range for a name that is not a command.
const CommandSpec& command_spec(const std::string& name);

}  // namespace isu
