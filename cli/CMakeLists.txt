# The isu program: the command-line front end over isu::budget.
add_library(isu_cli STATIC
  args.cc
  command_options.cc
  command_paths.cc
  budget_request_args.cc
  text_table.cc
  output_format.cc
  budget_table.cc
  budget_command.cc
  verify_command.cc
  caltime_command.cc
  navigate_command.cc
  allocate_command.cc
  calibration_commands.cc
  log_options.cc
  log_calibration_command.cc
  allan_command.cc
  apply_calibration_command.cc
  simulate_command.cc
  report_command.cc
  import_noise_command.cc
  design_plan_command.cc
)
find_package(CLI11 2.1 CONFIG REQUIRED)  # Debian's libcli11-dev; only args.cc includes it
target_link_libraries(isu_cli PUBLIC isu::isu isu::reports PRIVATE CLI11::CLI11 isu_warnings)

add_executable(isu main.cc)
target_link_libraries(isu PRIVATE isu_cli isu_warnings)
