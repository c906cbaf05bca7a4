add_executable(bench_budget bench_budget.cc)
target_link_libraries(bench_budget PRIVATE isu::budget benchmark::benchmark isu_warnings)
