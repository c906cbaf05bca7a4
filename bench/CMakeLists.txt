add_executable(bench_isu bench_budget.cc bench_caltime.cc bench_calibration.cc bench_simulate.cc bench_lab_data.cc bench_plan_design.cc bench_navigate.cc bench_allocate.cc bench_report.cc)
target_link_libraries(bench_isu PRIVATE isu::isu isu::reports benchmark::benchmark isu_warnings)
target_compile_definitions(bench_isu PRIVATE ISU_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ISU_XSENS_DIR="${ISU_XSENS_DIR}")

add_executable(page_fault_cost page_fault_cost.cc)
target_link_libraries(page_fault_cost PRIVATE isu_warnings)
