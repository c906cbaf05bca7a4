#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <iostream>

#include "verify/published.h"
#include "cli/args.h"
#include "cli/commands.h"
#include "models/cases_dir.h"
#include "models/units.h"
#include "verify/published_simulation.h"

namespace isu {
int verify_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("verify"));
  const std::string dir = args.value_or("published", cases_dir("published"));
  // The simulation presets sit beside the published records (cases/simulate).
  SimulationVerifier simulation((std::filesystem::path(dir).parent_path() / "simulate").string());
  const auto outcomes = verify_records(load_published(dir, "--published"), std::ref(simulation));
  int failed = 0, reproduced = 0, known = 0;
  if (!args.flag("quiet"))
    std::printf("%-44s %-6s %13s %13s %11s %10s  %s\n", "record", "chart", "printed", "ours", "difference",
                "tolerance", "status");
  for (const auto& o : outcomes) {
    const char* verdict;
    if (o.ok) verdict = o.record.status == "reproduces" ? "reproduces" : "known-discrepancy";
    else verdict = o.record.status == "reproduces" ? "FAIL: outside tolerance" : "FAIL: now agrees (update the record)";
    failed += !o.ok;
    reproduced += o.ok && o.record.status == "reproduces";
    known += o.ok && o.record.status != "reproduces";
    if (!args.flag("quiet") || !o.ok)
    {
      // A range for the 10-trial rule, else the absolute tolerance. (Appended, not `"[" + s`:
      // GCC 12 warns falsely, -Wrestrict, on that operator+.)
      std::string tolerance = o.ranged ? std::string(1, '[') : format_number(o.record.tolerance, 3);
      if (o.ranged) tolerance.append(format_number(o.low, 3)).append(",").append(format_number(o.high, 3)).append("]");
      std::printf("%-44s %-6s %13.6g %13.6g %11.3g %10s  %s\n", o.record.id.c_str(), o.record.chart.c_str(),
                  o.record.printed, o.ours, o.difference, tolerance.c_str(), verdict);
    }
  }
  std::printf("\nverify: %zu records from %s: %d reproduce, %d known discrepancies, %d failed\n", outcomes.size(),
              dir.c_str(), reproduced, known, failed);
  return failed ? 1 : 0;
}

}  // namespace isu
