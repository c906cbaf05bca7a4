// isu import-noise FILE.yaml --out spec.json: the noise terms of a Kalibr / allan_variance_ros
// imu.yaml as an instrument spec, into --base (default: a spec with no calibration terms).
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/command_options.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/output_file.h"
#include "models/datasheet_noise.h"
#include "models/input_error.h"
#include "models/noise_yaml.h"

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
  InstrumentSpec out = args.has("base") ? spec_from_noise_yaml(yaml, load_instrument_spec(args.value("base"), "--base"), yaml)
                                        : noise_only_spec_from_yaml(yaml, yaml);
  if (args.has("name")) out.name = args.value("name");
  write_output(args.value("out"), spec_to_json(out).dump(2) + "\n", "--out");
  if (args.value("out") != "-" && !args.flag("quiet")) {
    std::cout << "isu import-noise: " << yaml << " -> " << args.value("out") << "\n"
              << "  gyro:          " << datasheet_noise_to_json(out.noise[0], true).dump() << "\n"
              << "  accelerometer: " << datasheet_noise_to_json(out.noise[3], false).dump() << "\n";
    if (!args.has("base"))
      std::cout << "  (no --base: every calibration one-sigma is zero; give --base SPEC to add the noise to a spec)\n";
  }
  return 0;
}

}  // namespace isu
