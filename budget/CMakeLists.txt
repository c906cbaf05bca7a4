# isu::budget: alignment computations, sensitivities, propagation, budgets, verification.
# Ceres (ceres::Jet) is included only by sensitivity.cc.
add_library(isu_budget
  alignment_method.cc
  alignment_geometry.cc
  sensitivity.cc
  error_measures.cc
  propagation.cc
  budget.cc
  budget_json.cc
  published.cc
  noise_integral.cc
  caltime.cc
  calibration_data.cc
  calibration_simulation.cc
  calibration_solve.cc
  reduced_equations.cc
)
add_library(isu::budget ALIAS isu_budget)
target_link_libraries(isu_budget PUBLIC isu::models PRIVATE Ceres::ceres Boost::headers isu_warnings)
