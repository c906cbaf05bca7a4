# isu::verify: the published numbers (cases/published), recomputed and compared: the budget
# and calibration-time records, and the Monte Carlo records of Section 5.
add_library(isu_verify
  published.cc
  published_simulation.cc
  published_spectra.cc
  verify_run.cc
)
add_library(isu::verify ALIAS isu_verify)
target_link_libraries(isu_verify PUBLIC isu::budget isu::caltime isu::simulate PRIVATE isu_warnings)
