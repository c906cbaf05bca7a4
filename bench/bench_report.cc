// isu report's speed goal (issue 35): a what-if report (a --set, --dt 10, no appendix) in at most
// 1 s without its PDF and 3 s with it, on a quiet 2-core machine. The PDF needs gnuplot and
// headless Chromium; without them that case is skipped with a message.
#include <filesystem>
#include <string>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include "models/instrument_spec.h"
#include "reports/external_programs.h"
#include "reports/report_run.h"

namespace {

void BM_WhatIfReport(benchmark::State& state) {
  const bool pdf = state.range(0) != 0;
  if (pdf && !(isu::program_exists("chromium") && isu::program_exists("gnuplot"))) {
    state.SkipWithError("the PDF needs gnuplot and chromium");
    return;
  }
  isu::ReportOptions o;
  isu::apply_override(o.request.spec, "gyro.bias=0.01deg/h");
  o.inputs.sets = {"gyro.bias=0.01deg/h"};
  o.request.dt_s = 600.0;
  o.pdf = pdf;
  o.dir = (std::filesystem::temp_directory_path() / ("isu-bench-report-" + std::to_string(::getpid()))).string();
  for (auto _ : state) benchmark::DoNotOptimize(isu::write_report(o));
  std::filesystem::remove_all(o.dir);
}
BENCHMARK(BM_WhatIfReport)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
