# isu's examples, a CMake project of their own built against an installed isu:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-examples
# The test suite does exactly this (tests/test_installed_package.sh) and checks what they print.
cmake_minimum_required(VERSION 3.25)
project(isu_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(isu 0.3 REQUIRED)

# A what-if sweep of the gyro-bias one-sigma through the alignment budget.
add_executable(what_if_budget what_if_budget.cc)
target_link_libraries(what_if_budget PRIVATE isu::budget)
