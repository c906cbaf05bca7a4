# isu::navigate: what the calibration costs in navigation (issue 33, docs/navigation.md): the
# free-inertial error of the aligned system at rest, by linear covariance propagation of the
# phi-angle error equations (Van Loan's discretisation), its initial attitude correlated with the
# sensor errors through the alignment budget's exact sensitivities.
add_library(isu_navigate
  rest_error_model.cc
  van_loan.cc
  navigation.cc
  navigation_json.cc
  trajectory.cc
  strapdown_monte_carlo.cc
)
add_library(isu::navigate ALIAS isu_navigate)
target_link_libraries(isu_navigate PUBLIC isu::budget PRIVATE Threads::Threads isu_warnings)
