# isu's examples, a CMake project of their own built against an installed isu:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-examples
#   cmake --install build-examples --prefix PREFIX   # optional: PREFIX/bin, found again if PREFIX moves
# The test suite does exactly this (tests/test_installed_package.sh), moves the prefix, and checks
# what they print.
cmake_minimum_required(VERSION 3.25)
project(isu_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include(GNUInstallDirs)

find_package(isu 0.3 REQUIRED)

# Installed beside libisu.so's prefix, the programs find it relative to themselves: the prefix may move.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# A what-if sweep of the gyro-bias one-sigma through the alignment budget.
add_executable(what_if_budget what_if_budget.cc)
target_link_libraries(what_if_budget PRIVATE isu::isu)
# A calibration from the package's own plan, solved by its solver module.
add_executable(calibrate_plan calibrate_plan.cc)
target_link_libraries(calibrate_plan PRIVATE isu::isu)
install(TARGETS what_if_budget calibrate_plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
