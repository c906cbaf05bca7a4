#include <algorithm>
#include <cctype>
#include <cstdio>
#include <map>
#include <vector>
#include <string>
#include <iostream>

#include <nlohmann/json.hpp>

#include "verify/published.h"
#include "cli/args.h"
#include "cli/commands.h"
#include "models/cases_dir.h"
#include "models/units.h"

namespace isu {
namespace {

// Charts in the source's order: Charts 2-1..6-12 (a Section number such as 3.3 after its
// section's charts), then Appendix A, then Tables 5-1..5-4.
std::vector<double> chart_order(const std::string& chart) {
  std::vector<double> key = {chart.empty() ? 3.0 : chart[0] == 'A' ? 1.0 : chart[0] == 'T' ? 2.0 : 0.0};
  std::string number;
  for (const char c : chart + " ") {
    if (std::isdigit(static_cast<unsigned char>(c))) {
      number += c;
      continue;
    }
    if (!number.empty()) key.push_back(std::stod(number));
    number.clear();
    if (c == '.') key.push_back(99.0);  // "3.3", "A.4": a Section's text after its charts
  }
  return key;
}

// The counts per chart as a Markdown table, the last row the totals.
void print_summary(const std::vector<VerifyOutcome>& outcomes) {
  struct Counts {
    int records = 0, reproduce = 0, readings = 0, known = 0;
  };
  std::map<std::string, Counts> by_chart;
  for (const auto& o : outcomes) {
    Counts& c = by_chart[o.record.chart];
    ++c.records;
    const bool reading = !o.record.reading.empty();
    c.reproduce += o.record.status == "reproduces" && !reading;
    c.readings += reading;
    c.known += o.record.status != "reproduces";
  }
  std::vector<std::string> charts;
  for (const auto& [chart, counts] : by_chart) charts.push_back(chart);
  std::stable_sort(charts.begin(), charts.end(), [](const std::string& a, const std::string& b) { return chart_order(a) < chart_order(b); });
  std::printf("| chart | records | reproduce | readings | known discrepancies |\n|---|---|---|---|---|\n");
  Counts total;
  for (const auto& chart : charts) {
    const Counts& c = by_chart[chart];
    std::printf("| %s | %d | %d | %d | %d |\n", chart.c_str(), c.records, c.reproduce, c.readings, c.known);
    total.records += c.records;
    total.reproduce += c.reproduce;
    total.readings += c.readings;
    total.known += c.known;
  }
  std::printf("| all | %d | %d | %d | %d |\n", total.records, total.reproduce, total.readings, total.known);
}

}  // namespace

int verify_command(int argc, char** argv) {
  const Args args(argc, argv, command_spec("verify"));
  const std::string dir = args.has("published") ? args.value("published") : cases_dir("published");
  const auto outcomes = verify_published(dir, "--published");
  const bool summary = args.flag("summary");
  if (args.flag("json")) {
    // Every record's outcome at full precision, for scripts (and for reviewing a record's "ours").
    std::printf("%s\n", verify_outcomes_to_json(outcomes).dump(1).c_str());
    return std::any_of(outcomes.begin(), outcomes.end(), [](const VerifyOutcome& o) { return !o.ok; }) ? 1 : 0;
  }
  const VerifyCounts n = count_outcomes(outcomes);
  if (!args.flag("quiet") && !summary)
    std::printf("%-44s %-6s %13s %13s %11s %10s  %s\n", "record", "chart", "printed", "ours", "difference",
                "tolerance", "status");
  for (const auto& o : outcomes) {
    const char* verdict;
    std::string moved;
    if (o.ok) verdict = o.record.status != "reproduces" ? "known-discrepancy" : o.record.reading.empty() ? "reproduces" : "reading";
    else if (o.ours_moved) {
      moved = "FAIL: isu's value moved from the recorded " + format_number(*o.record.ours, 9) + " by more than " +
              format_number(o.record.ours_tolerance, 3);
      verdict = moved.c_str();
    } else verdict = o.record.status == "reproduces" ? "FAIL: outside tolerance" : "FAIL: now agrees (update the record)";
    if ((!args.flag("quiet") && !summary) || !o.ok) {
      // A range for the 10-trial rule, else the absolute tolerance. (Appended, not `"[" + s`:
      // GCC 12 warns falsely, -Wrestrict, on that operator+.)
      std::string tolerance = o.ranged ? std::string(1, '[') : format_number(o.record.tolerance, 3);
      if (o.ranged) tolerance.append(format_number(o.low, 3)).append(",").append(format_number(o.high, 3)).append("]");
      std::fprintf(summary ? stderr : stdout, "%-44s %-6s %13.6g %13.6g %11.3g %10s  %s\n", o.record.id.c_str(),
                   o.record.chart.c_str(), o.record.printed, o.ours, o.difference, tolerance.c_str(), verdict);
    }
  }
  if (summary) {
    // The table counts the records' statuses; a failed record is also named on standard error.
    print_summary(outcomes);
    if (n.failed) std::fprintf(stderr, "verify: %d records failed\n", n.failed);
    return n.failed ? 1 : 0;
  }
  // --quiet prints nothing but errors: the failed records above, and no summary.
  if (!args.flag("quiet"))
    std::printf("\nverify: %zu records from %s: %d reproduce, %d readings (agree by construction), %d known discrepancies, %d failed\n",
                outcomes.size(), dir.c_str(), n.reproduce, n.readings, n.known, n.failed);
  return n.failed ? 1 : 0;
}

}  // namespace isu
