#pragma once
// The outputs of one command line, checked together before anything is computed: each can be
// written (cli/output_file.h), no two name the same thing, and none names one of the inputs.
#include <vector>

#include "cli/args.h"
#include "cli/command_options.h"
#include "cli/output_file.h"

namespace isu {

// The output options are those the table (cli/command_options.cc) lists as taking "FILE|-"; the inputs
// those taking a FILE otherwise ("FILE", "NAME|FILE" with its comma-separated items). `extra_inputs`
// adds inputs that are not options (isu simulate --merge's files).
// A path or word single-quoted for /bin/sh (report's gnuplot runs, allan --plot).
std::string shell_quoted(const std::string& s);
// Whether /bin/sh finds `program` ("none" never is): gnuplot, chromium.
bool program_exists(const std::string& program);

void check_command_outputs(const Args& args, const CommandSpec& spec, const std::vector<NamedPath>& extra_inputs = {});

}  // namespace isu
