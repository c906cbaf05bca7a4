#include <iostream>

#include "budget/budget_json.h"
#include "cli/command_paths.h"
#include "cli/budget_request_args.h"
#include "cli/budget_table.h"
#include "cli/commands.h"

namespace isu {

int budget_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("budget"));
  check_command_outputs(args, command_spec("budget"));
  const BudgetRequest req = budget_request_from_args(args);
  const auto results = run_budget(req);
  const bool to_stdout = args.has("out") && args.value("out") == "-";
  // Checked before anything is printed, so that neither the table nor the file shows a NaN as a result.
  const nlohmann::json j = budget_to_json(req, results);
  require_finite(j);
  if (!args.flag("quiet") && !to_stdout) print_budget_table(std::cout, req, results);
  if (args.has("out")) {
    write_output(args.value("out"), j.dump(2) + "\n", "--out");
    if (!to_stdout && !args.flag("quiet")) std::cout << "\nwrote " << args.value("out") << "\n";
  }
  return 0;
}

}  // namespace isu
