# isu::calibration: multi-position calibration (Section 2.1): plans, readings, the readout
# model, the readings generator, the Ceres solve (calibration_solve.cc, the one translation
# unit that includes the solver) and the reduced equations.
add_library(isu_calibration
  calibration_plan.cc
  calibration_data.cc
  calibration_simulation.cc
  calibration_solve.cc
  reduced_equations.cc
)
add_library(isu::calibration ALIAS isu_calibration)
target_link_libraries(isu_calibration PUBLIC isu::caltime isu::models PRIVATE Ceres::ceres isu_warnings)
