# The readers under fuzzing, as a library: the libFuzzer targets link it, and so does the
# regression test of the normal suite (tests/test_fuzz_regressions.cc).
add_library(isu_fuzz_readers STATIC fuzz_readers.cc)
# The parts the readers use, not isu::isu: that one builds the Ceres solver module first, which no
# reader loads and which is most of a fuzzing tree's build time.
target_link_libraries(isu_fuzz_readers PUBLIC isu::models isu::imu_log isu::caltime isu::calibration isu::allocate isu::simulate isu::verify
                      PRIVATE isu_warnings)

if(NOT ISU_FUZZ)
  return()
endif()
# libFuzzer targets, one per reader (docs/hardening.md). A tree of its own, built with clang:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DISU_FUZZ=ON; scripts/fuzz.sh runs them.
foreach(reader spec orientation plan readings spectra caltime_plan sim_config published set merge noise_yaml imu_log catalogue weights)
  add_executable(fuzz_${reader} fuzz_${reader}.cc)
  target_link_libraries(fuzz_${reader} PRIVATE isu_fuzz_readers)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
endforeach()
