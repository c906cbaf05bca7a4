# isu::models: earth, orientations, units, instrument error models and specs.
# Header-only templates for the models; no Ceres here (it stays in budget/).
add_library(isu_models
  units.cc
  earth.cc
  orientation.cc
  mounting.cc
  instrument_terms.cc
  instrument_spec.cc
  json_fields.cc
  spectrum.cc
  test_table.cc
  cases_dir.cc
)
add_library(isu::models ALIAS isu_models)
target_include_directories(isu_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isu_models PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE isu_warnings)

# cases_dir.cc falls back to the source tree the program was built from.
set_source_files_properties(cases_dir.cc PROPERTIES COMPILE_DEFINITIONS ISU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
