# `cmake --install build --prefix P`: the libraries, the public headers (P/include/isu/*.h) and the
# parts' headers they include (P/include/isu/internal/PART/*.h, cmake/install_headers.cmake),
# the isu program, the data (P/share/isu/cases), the docs, and the CMake package, so that another
# project writes find_package(isu 0.2 REQUIRED) and links isu::isu or a part (isu::budget, ...).
include(CMakePackageConfigHelpers)

set(isu_parts models imu_log budget caltime calibration navigate allocate simulate verify)
foreach(part ${isu_parts})
  set_target_properties(isu_${part} PROPERTIES EXPORT_NAME ${part})
endforeach()
# isu::isu is libisu.so (relocatable: it finds its data and solver module beside itself);
# isu::parts links every part statically, as isu::models, isu::budget, ... do one by one.
set_target_properties(isu_shared PROPERTIES EXPORT_NAME isu)
set_target_properties(isu_all PROPERTIES EXPORT_NAME parts)
set_target_properties(isu_warnings PROPERTIES EXPORT_NAME warnings)

install(TARGETS isu_models isu_imu_log isu_budget isu_caltime isu_calibration isu_navigate isu_allocate isu_simulate isu_verify isu_all isu_shared isu_warnings
        EXPORT isuTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS isu RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The API line: only the public headers and what they include, their includes rewritten to
# isu/internal/PART/NAME.h so that the consumer's path holds PREFIX/include alone.
install(CODE "set(ISU_HEADER_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")\nset(ISU_HEADER_INCLUDEDIR \"${CMAKE_INSTALL_INCLUDEDIR}\")")
install(SCRIPT cmake/install_headers.cmake)
install(DIRECTORY cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/isu/cases)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES LICENSE CITATION.cff README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(isu_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/isu)
install(EXPORT isuTargets NAMESPACE isu:: DESTINATION ${isu_cmake_dir})
configure_package_config_file(cmake/isuConfig.cmake.in ${PROJECT_BINARY_DIR}/isuConfig.cmake INSTALL_DESTINATION ${isu_cmake_dir}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
# 0.x: a minor version may change the API, so 0.2 accepts 0.2.* only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/isuConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/isuConfig.cmake ${PROJECT_BINARY_DIR}/isuConfigVersion.cmake DESTINATION ${isu_cmake_dir})
