# isu::allocate: the source's own trade (issue 36, docs/allocation.md): the allocation (the
# largest allowable one-sigma of every term that meets the accuracy requirements, by NLopt on the
# budget's exact sensitivities) and the trade over a catalogue of candidates (trade.h).
find_package(NLopt CONFIG REQUIRED)
find_package(Threads REQUIRED)
if(TARGET NLopt::nlopt)
  set(isu_nlopt NLopt::nlopt)
else()
  set(isu_nlopt NLopt::nlopt_cxx)
endif()
add_library(isu_allocate
  allocation.cc
  allocation_json.cc
  allocation_weights.cc
  catalogue.cc
  trade.cc
  trade_json.cc
)
add_library(isu::allocate ALIAS isu_allocate)
target_link_libraries(isu_allocate PUBLIC isu::budget isu::calibration PRIVATE isu::navigate Threads::Threads ${isu_nlopt} isu_warnings)
