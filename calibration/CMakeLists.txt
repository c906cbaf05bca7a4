# isu::calibration: multi-position calibration (Section 2.1): plans, readings, the readout
# model, the readings generator, the calibration solve and the reduced equations; and the
# calibration from a raw log without a rate table. The solves themselves run in the solver module
# (solver/), which solver_module.cc loads on the first solve: this library does not link Ceres.
add_library(isu_calibration
  calibration_plan.cc
  calibration_data.cc
  calibration_simulation.cc
  calibration_solve.cc
  solver_module.cc
  solver_module_file.cc
  reduced_equations.cc
  tableless_calibration.cc
  tableless_solve.cc
  least_squares_covariance.cc
  rotation_preintegration.cc
  gyro_direction_fit.cc
  log_plausibility.cc
  tableless_spec.cc
  tableless_json.cc
  log_readings.cc
  plan_information.cc
  plan_design.cc
  plan_design_evaluation.cc
  plan_design_points.cc
  plan_design_relaxation.cc
  plan_design_rounding.cc
  plan_design_targets.cc
  plan_design_report.cc
  noise_option.cc
)
add_library(isu::calibration ALIAS isu_calibration)
target_link_libraries(isu_calibration PUBLIC isu::budget isu::caltime isu::imu_log isu::models PRIVATE $<BUILD_INTERFACE:isu_ceres_jet> ${CMAKE_DL_LIBS} isu_warnings)
# Where solver_module.cc looks for the module besides $ISU_SOLVER_MODULE: beside the program or
# library that holds it (PREFIX/lib/isu, PREFIX/LIBDIR/isu), never a path of this build.
target_compile_definitions(isu_calibration PRIVATE ISU_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
# The build tree's id, which the solver module must hold (solver_module_file.h).
set_source_files_properties(solver_module_file.cc PROPERTIES COMPILE_DEFINITIONS ISU_BUILD_ID="${ISU_BUILD_ID}")
