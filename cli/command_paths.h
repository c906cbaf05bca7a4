#pragma once
// The outputs of one command line, checked together before anything is computed: each can be
// written (models/output_file.h), no two name the same thing, and none names one of the inputs.
#include <vector>

#include "cli/args.h"
#include "cli/command_options.h"
#include "models/output_file.h"
#include "reports/external_programs.h"  // shell_quoted, program_exists

namespace isu {

// The output options are those the table (cli/command_options.cc) lists as taking "FILE|-"; the inputs
// those taking a FILE otherwise ("FILE", "NAME|FILE" with its comma-separated items). `extra_inputs`
// adds inputs that are not options (isu simulate --merge's files).
void check_command_outputs(const Args& args, const CommandSpec& spec, const std::vector<NamedPath>& extra_inputs = {});

}  // namespace isu
