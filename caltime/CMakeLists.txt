# isu::caltime: calibration time (Section 2, Appendix A): exact noise integrals of the spectra
# against the calibration kernels, quantization, Charts 2-1..2-4, and caltime plans.
# Ceres' Jet (autodiff) is included only by noise_integral.cc.
add_library(isu_caltime
  noise_integral.cc
  kernel_closed_form.cc
  caltime.cc
  caltime_json.cc
)
add_library(isu::caltime ALIAS isu_caltime)
target_link_libraries(isu_caltime PUBLIC isu::models PRIVATE $<BUILD_INTERFACE:isu_ceres_jet> Boost::headers isu_warnings)
