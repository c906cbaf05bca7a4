cmake_minimum_required(VERSION 3.25)
project(isu VERSION 0.3.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ISU_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ISU_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(ISU_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ISU_FUZZ "Build the libFuzzer targets (clang; implies the sanitizers)" OFF)
option(ISU_PYTHON "Build the Python module (pybind11)" OFF)

# The libraries are linked into the Python module and into other projects' shared libraries.
# -fno-semantic-interposition: position-independent code may otherwise not inline or specialise
# calls between a library's own functions (measured: calibration time 1.6x, the solve 1.4x slower).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-fno-semantic-interposition>)

if(ISU_SANITIZE OR ISU_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen stops trusting malloc's alignment and allocates through its own aligned
  # allocator, while the (static, uninstrumented) Ceres library was built trusting it. The linker
  # merges the two sides' Eigen instantiations, so memory allocated one way was freed the other:
  # ASan's bad-free in Ceres' covariance SVD. Both sides must agree; ASan's heap returns
  # 16-byte-aligned blocks on x86-64, as glibc's does.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(ISU_SANITIZE)
  # The sanitizer suite starts thousands of processes (each test, each command a test runs, the
  # hostile suite's 724 cases), and an instrumented position-independent executable of 200 MB spends
  # half its start in the dynamic loader's relocations: 0.30 s against 0.16 s linked -no-pie for a
  # budget. Only the sanitizer build's executables; the shipped build stays position-independent.
  add_link_options($<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)
endif()
if(ISU_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.Math (header-only): quadrature
find_package(yaml-cpp 0.7 REQUIRED)  # Kalibr / allan_variance_ros imu.yaml (models/noise_yaml.cc)
find_package(NLopt CONFIG REQUIRED)  # isu allocate's optimiser (allocate/allocation.cc; Debian's libnlopt-cxx-dev)

include(GNUInstallDirs)

# Ceres's Jet (the autodiff number type) is header-only: the parts that differentiate include it
# without linking Ceres, whose library and its 27 shared dependencies only the solver module
# (solver/) links, so that a command that does not solve does not load them.
add_library(isu_ceres_jet INTERFACE)
target_include_directories(isu_ceres_jet SYSTEM INTERFACE $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(isu_ceres_jet INTERFACE Eigen3::Eigen)

# One place for the warning flags every target shares.
add_library(isu_warnings INTERFACE)
target_compile_options(isu_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

if(ISU_BUILD_TESTS)
  enable_testing()  # before the parts: python/ registers tests of its own
endif()

# The real Xsens MTi log (tests/data/xsens-mti, with its licence), unpacked into the build tree for
# the tests, the benchmarks and docs/lab-data.md's example.
file(ARCHIVE_EXTRACT INPUT ${PROJECT_SOURCE_DIR}/tests/data/xsens-mti/xsens-mti.tar.xz DESTINATION ${PROJECT_BINARY_DIR}/test-data/xsens-mti)
set(ISU_XSENS_DIR ${PROJECT_BINARY_DIR}/test-data/xsens-mti)

# The build tree's id (made once, kept across reconfigures): the solver module holds it and the
# loader refuses a module without it, a copy from another build (calibration/solver_module_file.h).
if(NOT EXISTS ${PROJECT_BINARY_DIR}/isu_build_id.txt)
  string(RANDOM LENGTH 32 ALPHABET 0123456789abcdef ISU_NEW_BUILD_ID)
  file(WRITE ${PROJECT_BINARY_DIR}/isu_build_id.txt "${ISU_NEW_BUILD_ID}")
endif()
file(READ ${PROJECT_BINARY_DIR}/isu_build_id.txt ISU_BUILD_ID)
string(STRIP "${ISU_BUILD_ID}" ISU_BUILD_ID)

add_subdirectory(models)
add_subdirectory(imu_log)
add_subdirectory(caltime)
add_subdirectory(budget)
add_subdirectory(calibration)
add_subdirectory(solver)
add_subdirectory(navigate)
add_subdirectory(allocate)
add_subdirectory(simulate)
add_subdirectory(verify)

# isu::isu: every engine part (models, imu_log, budget, caltime, calibration, simulate, verify).
add_library(isu_all INTERFACE)
add_library(isu::isu ALIAS isu_all)
target_link_libraries(isu_all INTERFACE isu::models isu::imu_log isu::budget isu::caltime isu::calibration isu::navigate isu::allocate isu::simulate isu::verify)
# Whatever links isu::isu gets the solver module built before it (it is loaded at run time).
add_dependencies(isu_all isu_solver)

# libisu.so: every engine part in one shared library, which another project links as isu::isu
# from an installed package (cmake/install.cmake). It finds its data (PREFIX/share/isu) and the
# solver module (PREFIX/lib/isu) beside itself at run time, wherever the prefix is moved; nothing
# of this build's paths is compiled in. The program, the tests and the Python module link the
# parts statically (start-up, and a build tree that can be copied as one program).
set(isu_shared_parts isu_models isu_imu_log isu_budget isu_caltime isu_calibration isu_navigate isu_allocate isu_simulate isu_verify)
add_library(isu_shared SHARED)
foreach(part ${isu_shared_parts})  # the parts' own objects, compiled once (position-independent)
  target_sources(isu_shared PRIVATE $<TARGET_OBJECTS:${part}>)
endforeach()
set_target_properties(isu_shared PROPERTIES OUTPUT_NAME isu VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib LINKER_LANGUAGE CXX)
target_link_libraries(isu_shared PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE yaml-cpp $<IF:$<TARGET_EXISTS:NLopt::nlopt>,NLopt::nlopt,NLopt::nlopt_cxx> ${CMAKE_DL_LIBS})
target_include_directories(isu_shared PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_dependencies(isu_shared isu_solver)

# The data every build tree carries (build/share/isu/cases, refreshed by every build), as an
# installed isu does (PREFIX/share/isu/cases): the programs find it beside themselves.
add_custom_target(isu_data ALL
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${PROJECT_BINARY_DIR}/share/isu/cases
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/cases ${PROJECT_BINARY_DIR}/share/isu/cases
  COMMENT "Copying cases/ into the build tree's share/isu")

add_subdirectory(reports)
add_subdirectory(cli)
if(ISU_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(fuzz)

include(cmake/install.cmake)

if(ISU_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ISU_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
