find_package(GTest 1.10 REQUIRED)

include(GoogleTest)

# One helper for every test program: a GoogleTest executable registered with CTest.
function(isu_add_test name)
  add_executable(${name} ${name}.cc ${ARGN})
  target_link_libraries(${name} PRIVATE isu::isu GTest::gtest_main isu_warnings)
  target_compile_definitions(${name} PRIVATE ISU_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ISU_BINARY="$<TARGET_FILE:isu>"
                                             ISU_XSENS_DIR="${ISU_XSENS_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

isu_add_test(test_units)
isu_add_test(test_navigation)
isu_add_test(test_allocation)
isu_add_test(test_allocate_command)
isu_add_test(test_trade)
isu_add_test(test_published_simulation)
isu_add_test(test_estimator_prior)
isu_add_test(test_navigate_command)
isu_add_test(test_navigation_monte_carlo)
isu_add_test(test_json_fields)
isu_add_test(test_json_writer)
isu_add_test(test_least_squares_covariance)
isu_add_test(test_tableless_steps)
isu_add_test(test_plan_design_steps)
isu_add_test(test_round_trip_writers)
isu_add_test(test_orientation)
isu_add_test(test_instrument_spec)
isu_add_test(test_alignment_sensitivity)
isu_add_test(test_component_sensitivity)
isu_add_test(test_models_scalar_types)
isu_add_test(test_public_api)
isu_add_test(test_propagation)
isu_add_test(test_caltime)
isu_add_test(test_modern_instrument)
isu_add_test(test_modern_cli)
isu_add_test(test_lab_data)
isu_add_test(test_tableless_uncertainty)
isu_add_test(test_tableless_spec)
add_dependencies(test_tableless_spec isu)
isu_add_test(test_tableless_prior)
add_dependencies(test_tableless_prior isu)
isu_add_test(test_allan)
add_dependencies(test_lab_data isu)
add_dependencies(test_modern_cli isu)
isu_add_test(test_calibration)
isu_add_test(test_cli)
add_dependencies(test_cli isu)

# The published numbers, recomputed through the command line as a user runs it.
add_test(NAME isu_verify_published COMMAND isu verify --published ${PROJECT_SOURCE_DIR}/cases/published)
# The table of counts in docs/published-numbers.md is generated from the records: stale fails.
add_test(NAME docs_published_table COMMAND ${PROJECT_SOURCE_DIR}/scripts/published-table.sh --check $<TARGET_FILE:isu>)
# The README's default table is generated from isu budget: stale fails.
add_test(NAME readme_default_table COMMAND ${PROJECT_SOURCE_DIR}/scripts/readme-default.sh --check $<TARGET_FILE:isu>)
# The hostile suite (issue 31): several hundred bad inputs against every command, classified
# (scripts/hostile-suite.py says what handled well means); every case in a temporary folder.
find_program(ISU_PYTHON3 python3)
if(ISU_PYTHON3)
  if(TARGET isu_python)  # the module's own bad inputs too, under the interpreter it is built for
    add_test(NAME hostile_suite COMMAND ${ISU_MODULE_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/hostile-suite.py $<TARGET_FILE:isu>
             ${PROJECT_SOURCE_DIR} --python-path ${PROJECT_BINARY_DIR}/python)
  else()
    add_test(NAME hostile_suite COMMAND ${ISU_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/hostile-suite.py $<TARGET_FILE:isu> ${PROJECT_SOURCE_DIR})
  endif()
  # It imports build/python's module, which pip's build (python_pip_install) may be relinking.
  set_tests_properties(hostile_suite PROPERTIES TIMEOUT 1200 RESOURCE_LOCK isu_build_tree)
endif()

isu_add_test(test_simulation)
target_link_libraries(test_simulation PRIVATE isu::simulate)
isu_add_test(test_plan_design)
add_dependencies(test_plan_design isu)
isu_add_test(test_plan_design_noise)
isu_add_test(test_count_error)
isu_add_test(test_noise_import)
isu_add_test(test_budget_assumptions)
isu_add_test(test_allan_stability)
isu_add_test(test_simulation_memory)
target_link_libraries(test_simulation_memory PRIVATE isu::simulate)
isu_add_test(test_pulse_counter)
target_link_libraries(test_pulse_counter PRIVATE isu::simulate)

# The report end to end. The browser test renders the page in headless Chromium
# (Debian's chromium); scripts/test.sh installs it and turns the test on.
option(ISU_BROWSER_TESTS "Render the report page in headless Chromium in the test suite" OFF)
isu_add_test(test_report)
find_package(ZLIB REQUIRED)
target_link_libraries(test_report PRIVATE ZLIB::ZLIB isu::reports)
add_dependencies(test_report isu)
if(ISU_BROWSER_TESTS)
  find_program(ISU_CHROMIUM NAMES chromium chromium-browser REQUIRED)
  # The PDF test turns the PDF's first page into an image with poppler's pdftoppm (poppler-utils).
  find_program(ISU_PDFTOPPM NAMES pdftoppm REQUIRED)
  target_compile_definitions(test_report PRIVATE ISU_BROWSER_TESTS ISU_CHROMIUM="${ISU_CHROMIUM}" ISU_PDFTOPPM="${ISU_PDFTOPPM}")
  # The PDF's pages, paper and text (poppler's pdfinfo and pdftotext).
  find_program(ISU_PDFINFO NAMES pdfinfo REQUIRED)
  find_program(ISU_PDFTOTEXT NAMES pdftotext REQUIRED)
  isu_add_test(test_report_pdf)
  add_dependencies(test_report_pdf isu)
  # Every isu command the README shows runs verbatim (some print PDFs: Chromium).
  add_test(NAME readme_commands COMMAND ${PROJECT_SOURCE_DIR}/scripts/readme-commands.sh ${PROJECT_BINARY_DIR})
  target_compile_definitions(test_report_pdf PRIVATE ISU_CHROMIUM="${ISU_CHROMIUM}" ISU_PDFINFO="${ISU_PDFINFO}" ISU_PDFTOTEXT="${ISU_PDFTOTEXT}")
endif()

# The report as a lab engineer sends it: the answers first, the appendix, progress, no leftovers.
isu_add_test(test_report_answers)
add_dependencies(test_report_answers isu)

# --quiet in every command.
isu_add_test(test_quiet)
add_dependencies(test_quiet isu)

# --format csv: the documents as tables.
isu_add_test(test_csv_output)
add_dependencies(test_csv_output isu)

# The programs isu starts (gnuplot, Chromium) end with everything they start.
isu_add_test(test_child_process)
target_link_libraries(test_child_process PRIVATE isu::reports)

# Every input the fuzzers keep (fuzz/regressions, fuzz/seeds) replayed through the readers.
isu_add_test(test_fuzz_regressions)
target_link_libraries(test_fuzz_regressions PRIVATE isu_fuzz_readers)

# Bad input by part, each through the command line as a user meets it (docs/hardening.md).
foreach(t test_bad_inputs test_input_files test_instrument_inputs test_calibration_inputs test_log_inputs test_solver_module_file)
  isu_add_test(${t})
  add_dependencies(${t} isu)
endforeach()

# What each kind of output path gets: files, links, FIFOs, sockets, devices, lost outputs.
isu_add_test(test_output_paths)
target_link_libraries(test_output_paths PRIVATE isu_cli)
add_dependencies(test_output_paths isu)

# The dependency rule of docs/architecture.md against the includes of the tree.
isu_add_test(test_architecture)
add_dependencies(test_architecture isu)

# The installed package: cmake --install, examples/ built against it, the installed and a copied
# program finding their data.
# Not in the sanitizer build: the examples project links the installed libraries without the
# sanitizers' runtime.
if(NOT ISU_SANITIZE)
  add_test(NAME installed_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_installed_package.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/installed-package)
  # cmake --install reads the build tree that pip's build (python_pip_install) may be checking.
  set_tests_properties(installed_package PROPERTIES RESOURCE_LOCK isu_build_tree)
endif()

# The API reference of the public headers (Doxygen, Debian's doxygen; the test command installs it):
# a warning of Doxygen fails the test.
find_program(ISU_DOXYGEN doxygen)
if(ISU_DOXYGEN)
  configure_file(${PROJECT_SOURCE_DIR}/docs/api/Doxyfile.in ${PROJECT_BINARY_DIR}/Doxyfile @ONLY)
  set(api_reference_command ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DDOXYFILE=${PROJECT_BINARY_DIR}/Doxyfile
      -DDOXYGEN=${ISU_DOXYGEN} -P ${PROJECT_SOURCE_DIR}/cmake/api_reference.cmake)
  add_custom_target(api_reference COMMAND ${api_reference_command}
                    COMMENT "The API reference: build/api/html/index.html")
  add_test(NAME api_reference COMMAND ${api_reference_command})
endif()

# Every options struct validates itself, naming the field, and the engine calls it first.
isu_add_test(test_options_validation)
