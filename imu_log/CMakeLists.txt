# isu::imu_log: raw IMU logs of today's laboratories (docs/lab-data.md): reading them, finding their
# static intervals, and the Allan deviation of their channels. No Ceres here.
add_library(isu_imu_log
  log_format.cc
  imu_log.cc
  static_intervals.cc
  allan.cc
  allan_deviations.cc
  allan_edf.cc
  allan_analysis.cc
  allan_term_text.cc
  calibrated_log.cc
)
add_library(isu::imu_log ALIAS isu_imu_log)
find_package(Threads REQUIRED)
target_link_libraries(isu_imu_log PUBLIC isu::models PRIVATE Threads::Threads Boost::headers isu_warnings)
