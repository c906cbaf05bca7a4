# isu::budget: the alignment budget (Charts 3-1, 3-6, 4-1..4-14, 6-2..6-12): the alignment
# computations, their exact sensitivities, propagation of the coefficient one-sigmas, worst
# cases, and the JSON budget. Ceres' Jet (autodiff) is included only by sensitivity.cc.
add_library(isu_budget
  alignment_method.cc
  alignment_geometry.cc
  sensitivity.cc
  error_measures.cc
  attitude_errors.cc
  propagation.cc
  noise_budget.cc
  budget.cc
  budget_json.cc
  target_answer_text.cc
)
add_library(isu::budget ALIAS isu_budget)
target_link_libraries(isu_budget PUBLIC isu::models isu::caltime PRIVATE $<BUILD_INTERFACE:isu_ceres_jet> Boost::headers isu_warnings)
