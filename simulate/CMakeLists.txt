# isu::simulate: the Monte Carlo alignment simulation and estimators of Section 5.
# No Ceres here: the estimators are closed-form linear-Gaussian posteriors (Eigen).
add_library(isu_simulate
  lab_motion.cc
  estimators.cc
  sim_config.cc
  calibration_errors.cc
  posterior_model.cc
  word_length.cc
  worker_pool.cc
  trial_data.cc
  estimator_bank.cc
  simulation.cc
  simulate_json.cc
)
add_library(isu::simulate ALIAS isu_simulate)
find_package(Threads REQUIRED)
target_link_libraries(isu_simulate PUBLIC isu::budget Threads::Threads PRIVATE Boost::headers isu_warnings)
