#include <iostream>

#include "budget/budget_json.h"
#include "cli/output_file.h"
#include "cli/budget_request_args.h"
#include "cli/budget_table.h"
#include "cli/commands.h"

namespace isu {

int budget_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("budget"));
  if (args.has("out")) check_output_path(args.value("out"), "--out");
  const BudgetRequest req = budget_request_from_args(args);
  const auto results = run_budget(req);
  const bool to_stdout = args.has("out") && args.value("out") == "-";
  if (!args.flag("quiet") && !to_stdout) print_budget_table(std::cout, req, results);
  if (args.has("out")) {
    const nlohmann::json j = budget_to_json(req, results);
    require_finite(j);
    write_output(args.value("out"), j.dump(2) + "\n", "--out");
    if (!to_stdout && !args.flag("quiet")) std::cout << "\nwrote " << args.value("out") << "\n";
  }
  return 0;
}

}  // namespace isu
