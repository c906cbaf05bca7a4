# Run by `cmake --install` (cmake/install.cmake): installs the public API headers
# (include/isu/*.h -> PREFIX/include/isu/) and the closure of the parts' headers they include
# (PART/NAME.h -> PREFIX/include/isu/internal/PART/NAME.h), each include of a part's header
# rewritten to "isu/internal/PART/NAME.h". Nothing else of the tree is installed: the rest is internal.
include("${CMAKE_CURRENT_LIST_DIR}/api_header_closure.cmake")
string(REPLACE ";" "|" parts_regex "${ISU_API_PARTS}")
set(destination "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/${ISU_HEADER_INCLUDEDIR}/isu")

isu_api_header_closure("${ISU_HEADER_SOURCE_DIR}" seen)
set(public)
foreach(file ${seen})
  file(READ "${ISU_HEADER_SOURCE_DIR}/${file}" text)
  string(REGEX REPLACE "#include \"(${parts_regex})/" "#include \"isu/internal/\\1/" text "${text}")
  if(file MATCHES "^include/isu/")
    string(REGEX REPLACE "^include/isu/" "" out "${file}")
    list(APPEND public "${out}")
  else()
    set(out "internal/${file}")
  endif()
  message(STATUS "Installing: ${destination}/${out}")
  file(WRITE "${destination}/${out}" "${text}")
endforeach()
list(LENGTH public n_public)
list(LENGTH seen n_all)
math(EXPR n_internal "${n_all} - ${n_public}")
message(STATUS "isu headers: ${n_public} public, ${n_internal} internal")
