# isu::reports: the report charts (data and gnuplot scripts) and the report page.
add_library(isu_reports
  chart.cc
  report_charts.cc
  simulation_charts.cc
  allan_charts.cc
  report_page.cc
  report_answers.cc
  report_appendix.cc
  report_inputs.cc
  plan_design_charts.cc
  navigation_charts.cc
  trade_chart.cc
  external_programs.cc
  child_process.cc
  chromium_printer.cc
  report_run.cc
)
add_library(isu::reports ALIAS isu_reports)
target_link_libraries(isu_reports PUBLIC isu::budget isu::caltime isu::simulate isu::verify isu::imu_log isu::calibration isu::navigate isu::allocate PRIVATE isu_warnings)
