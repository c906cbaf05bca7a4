#include <iostream>
#include <nlohmann/json.hpp>

#include "budget/budget_json.h"
#include "cli/budget_request_args.h"
#include "cli/budget_table.h"
#include "cli/command_paths.h"
#include "cli/commands.h"
#include "cli/output_format.h"

namespace isu {

int budget_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("budget"));
  check_command_outputs(args, command_spec("budget"));
  const OutputFormat format = output_format(args);
  const AngleUnit unit = args.has("units") ? parse_angle_unit(args.value("units"), "--units") : AngleUnit{};
  std::vector<BudgetTarget> wanted;
  for (const auto& t : args.values("target")) wanted.push_back(parse_budget_target(t, "--target"));
  const BudgetRequest req = budget_request_from_args(args);
  const auto results = run_budget(req);
  const std::vector<BudgetTargetAnswers> targets = answer_targets(req, results, wanted);
  const bool to_stdout = args.has("out") && args.value("out") == "-";
  // Written (streamed, compact) and checked before anything is printed, so that neither the table
  // nor the file shows a NaN as a result.
  nlohmann::json target_json;
  for (const auto& t : targets) target_json.push_back(target_answers_to_json(t.target, results, t.answers));
  std::string text = budget_json_text(req, results, target_json);
  text += '\n';
  if (format == OutputFormat::kCsv) text = output_text(nlohmann::json::parse(text), format, -1);
  if (!args.flag("quiet") && !to_stdout) print_budget_table(std::cout, req, results, unit, targets);
  if (args.has("out")) {
    // Compact: the budget of many orientations is large, and the indentation would be 45 % of it.
    write_output(args.value("out"), std::move(text), "--out");
    if (!to_stdout && !args.flag("quiet")) std::cout << "\nwrote " << args.value("out") << "\n";
  }
  return 0;
}

}  // namespace isu
