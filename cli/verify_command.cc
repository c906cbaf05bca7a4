#include <cstdio>
#include <filesystem>
#include <iostream>

#include "budget/published.h"
#include "cli/args.h"
#include "cli/commands.h"

#ifndef ISU_SOURCE_DIR
#define ISU_SOURCE_DIR "."
#endif

namespace isu {

int verify_command(int argc, char** argv) {
  const Args args(argc, argv, 2, {"published"}, {"quiet"});
  std::string dir = args.value_or("published", "cases/published");
  if (!args.has("published") && !std::filesystem::is_directory(dir))
    dir = std::string(ISU_SOURCE_DIR) + "/cases/published";
  const auto outcomes = verify_records(load_published(dir));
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
      std::printf("%-44s %-6s %13.6g %13.6g %11.3g %10.3g  %s\n", o.record.id.c_str(), o.record.chart.c_str(),
                  o.record.printed, o.ours, o.difference, o.record.tolerance, verdict);
  }
  std::printf("\nverify: %zu records from %s: %d reproduce, %d known discrepancies, %d failed\n", outcomes.size(),
              dir.c_str(), reproduced, known, failed);
  return failed ? 1 : 0;
}

}  // namespace isu
