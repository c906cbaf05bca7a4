# The solver module isu_solver.so: the translation units that solve with Ceres, and Ceres with its
# shared dependencies (SuiteSparse, BLAS/LAPACK, glog, gflags), loaded by calibration/solver_module.cc
# on the first solve. It exports one symbol (isu_solver_module_v1); everything it links statically
# (Ceres, its own copy of isu's parts) stays local to it.
add_library(isu_solver MODULE
  ceres_calibrate.cc
  module_entry.cc
)
set_target_properties(isu_solver PROPERTIES PREFIX "" OUTPUT_NAME isu_solver
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/isu
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(isu_solver PRIVATE isu::calibration Ceres::ceres isu_warnings)
target_link_options(isu_solver PRIVATE -Wl,--exclude-libs,ALL -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
# Every symbol resolved at link time; not under the sanitizers, whose runtime the program provides.
if(NOT ISU_SANITIZE AND NOT ISU_FUZZ)
  target_link_options(isu_solver PRIVATE -Wl,--no-undefined)
endif()
set_source_files_properties(module_entry.cc PROPERTIES COMPILE_DEFINITIONS ISU_BUILD_ID="${ISU_BUILD_ID}")
set_property(TARGET isu_solver APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
install(TARGETS isu_solver LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/isu)
