# cmake -DSOURCE_DIR=... -DDOXYFILE=... -DDOXYGEN=... -P cmake/api_reference.cmake
# The API reference of exactly the headers the package installs (api_header_closure.cmake), computed
# when it runs so that a header added to the API line is documented, and checked, at once. DOXYFILE
# is docs/api/Doxyfile.in configured; its INPUT is appended here. A warning fails (WARN_AS_ERROR).
include("${CMAKE_CURRENT_LIST_DIR}/api_header_closure.cmake")
isu_api_header_closure("${SOURCE_DIR}" headers)
set(input "")
foreach(h ${headers})
  string(APPEND input " \"${SOURCE_DIR}/${h}\"")
endforeach()
file(READ "${DOXYFILE}" config)
string(APPEND config "\nINPUT = ${input} \"${SOURCE_DIR}/docs/api/mainpage.md\"\n")
file(WRITE "${DOXYFILE}.run" "${config}")
list(LENGTH headers n)
message(STATUS "API reference: ${n} headers")
execute_process(COMMAND "${DOXYGEN}" "${DOXYFILE}.run" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "doxygen failed (exit ${rc}): every entity of the API headers needs its documentation")
endif()
