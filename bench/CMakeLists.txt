add_executable(bench_isu bench_budget.cc bench_caltime.cc)
target_link_libraries(bench_isu PRIVATE isu::budget benchmark::benchmark isu_warnings)
