// isu import-noise FILE.yaml --out spec.json: the noise terms of a Kalibr / allan_variance_ros
// imu.yaml as an instrument spec, into --base (default: a spec with no calibration terms).
#include <iostream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/command_options.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "models/output_file.h"
#include "models/input_error.h"
#include "models/json_fields.h"
#include "models/noise_import.h"

namespace isu {

int import_noise_command(int argc, char** argv) {
  const CommandSpec& spec = command_spec("import-noise");
  // The YAML is the one positional argument (isu import-noise FILE.yaml --out spec.json), or --yaml FILE.
  std::vector<char*> rest(argv, argv + argc);
  std::string positional;
  if (argc > 2 && std::string(argv[2]).rfind("--", 0) != 0) {
    positional = argv[2];
    rest.erase(rest.begin() + 2);
  }
  const Args args(int(rest.size()), rest.data(), spec);
  check_command_outputs(args, spec);
  if (!positional.empty() && args.has("yaml"))
    throw InputError("--yaml", "the YAML is given twice (\"" + excerpt(positional) + "\" and --yaml); allowed: one of them");
  const std::string yaml = positional.empty() ? args.value_or("yaml", "") : positional;
  if (yaml.empty()) throw InputError("import-noise", "no YAML file given; allowed: isu import-noise FILE.yaml --out spec.json");
  if (!args.has("out")) throw InputError("--out", "missing; allowed: --out FILE (the spec to write) or --out - (standard output)");
  const std::optional<nlohmann::json> base = args.has("base") ? std::optional<nlohmann::json>(read_json_file(args.value("base"), "--base"))
                                                               : std::nullopt;
  const NoiseImport imported = import_noise(yaml, base ? &*base : nullptr, args.has("base") ? args.value("base") : yaml,
                                            args.has("name") ? std::optional<std::string>(args.value("name")) : std::nullopt);
  write_output(args.value("out"), imported.document, "--out");
  // Remarks reach the terminal with --out - (standard error is for them), but not with --quiet,
  // which prints nothing but errors: a remark is a check to make, not an error.
  if (!args.flag("quiet"))
    for (const auto& r : imported.remarks) std::cerr << "isu import-noise: remark: " << r << "\n";
  if (args.value("out") != "-" && !args.flag("quiet")) {
    std::cout << "isu import-noise: " << yaml << (args.has("base") ? " into " + args.value("base") : std::string()) << " -> "
              << args.value("out") << "\n";
    for (const auto& t : imported.terms)
      std::cout << "  " << t.kind << " " << t.term << ": " << t.action << " " << t.value
                << (t.action == "replaced" ? " (was " + t.previous + ")" : t.action == "kept" ? " (the YAML has none)" : "") << "\n";
    if (!args.has("base"))
      std::cout << "  (no --base: every calibration one-sigma is zero; give --base SPEC to add the noise to a spec)\n";
  }
  return 0;
}

}  // namespace isu
