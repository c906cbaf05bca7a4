#include "cli/command_paths.h"

namespace isu {

void check_command_outputs(const Args& args, const CommandSpec& spec, const std::vector<NamedPath>& extra_inputs) {
  std::vector<NamedPath> outputs, inputs = extra_inputs;
  for (const auto& o : spec.options) {
    if (!args.has(o.name)) continue;
    const std::string option = "--" + o.name;
    if (o.value == "FILE|-") {
      const std::string path = args.value(o.name);
      check_output_path(path, option);
      outputs.push_back({option, path});
    } else if (o.value.find("FILE") != std::string::npos) {
      for (const auto& value : args.values(o.name))
        for (const auto& item : split_commas(value)) inputs.push_back({option, item});
    }
  }
  check_distinct_paths(outputs, inputs);
}

}  // namespace isu
