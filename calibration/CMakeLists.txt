# isu::calibration: multi-position calibration (Section 2.1): plans, readings, the readout
# model, the readings generator, the Ceres solve (calibration_solve.cc) and the reduced equations;
# and the calibration from a raw log without a rate table (tableless_calibration.cc). Those two
# are the translation units that include the solver.
add_library(isu_calibration
  calibration_plan.cc
  calibration_data.cc
  calibration_simulation.cc
  calibration_solve.cc
  reduced_equations.cc
  tableless_calibration.cc
  tableless_json.cc
  log_readings.cc
  plan_information.cc
  plan_design.cc
  plan_design_targets.cc
)
add_library(isu::calibration ALIAS isu_calibration)
target_link_libraries(isu_calibration PUBLIC isu::budget isu::caltime isu::imu_log isu::models PRIVATE Ceres::ceres isu_warnings)
