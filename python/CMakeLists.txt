# The Python module `import isu` (pybind11; Debian's pybind11-dev, python3-dev, python3-numpy).
# Built into build/python/isu/ with -DISU_PYTHON=ON (the test command turns it on), installed into
# PREFIX/lib/python3/dist-packages/isu, or by `pip install .` (pyproject.toml, setup.py). docs/python.md.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, whose NumPy python3-numpy provides
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

pybind11_add_module(isu_python MODULE NO_EXTRAS isu_module.cc)  # no LTO: GCC 12 warns falsely under it
# The results' class (isu.Result) is Python source, embedded in the module as a string.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/result_class.py isu_result_class_py)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/result_class_py.h
     "#pragma once\n// Generated from python/result_class.py by python/CMakeLists.txt.\n"
     "inline constexpr const char* kResultClassPy = R\"PY(${isu_result_class_py})PY\";\n")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS result_class.py)
target_include_directories(isu_python PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The package isu/: __init__.py (python/isu/) and the compiled _isu beside it, in build/python/isu.
set_target_properties(isu_python PROPERTIES OUTPUT_NAME _isu LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/isu)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/isu/__init__.py ${PROJECT_BINARY_DIR}/python/isu/__init__.py COPYONLY)
target_link_libraries(isu_python PRIVATE isu::isu isu::reports)
# The interpreter the module is built for, for the tests elsewhere that import it (the hostile suite).
set(ISU_MODULE_PYTHON ${Python3_EXECUTABLE} CACHE INTERNAL "the Python the isu module is built for")
install(TARGETS isu_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/isu)
install(FILES isu/__init__.py DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/isu)

if(ISU_BUILD_TESTS)
  # `pip install .` into a virtual environment (tests/test_pip_install.sh), whose Python then runs
  # the module's tests: they import the installed package, not the build tree's.
  set(isu_venv ${PROJECT_BINARY_DIR}/python-venv)
  add_test(NAME python_pip_install COMMAND bash ${PROJECT_SOURCE_DIR}/tests/test_pip_install.sh ${PROJECT_BINARY_DIR}
           ${PROJECT_SOURCE_DIR} ${Python3_EXECUTABLE} ${isu_venv})
  set_tests_properties(python_pip_install PROPERTIES FIXTURES_SETUP isu_venv TIMEOUT 600 RESOURCE_LOCK isu_build_tree)
  add_test(NAME python_unittest COMMAND ${isu_venv}/bin/python -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -v)
  set_tests_properties(python_unittest PROPERTIES FIXTURES_REQUIRED isu_venv WORKING_DIRECTORY ${isu_venv}
                       ENVIRONMENT "ISU_EXPECT_PREFIX=${isu_venv};ISU_SOURCE_DIR=${PROJECT_SOURCE_DIR};ISU_BINARY=$<TARGET_FILE:isu>;ISU_XSENS_DIR=${ISU_XSENS_DIR}")
  add_test(NAME python_example_what_if COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/notebook_what_if.py --no-plot)
  set_tests_properties(python_example_what_if PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
                       PASS_REGULAR_EXPRESSION "0\\.1 deg/h +3505\\.84")
endif()
