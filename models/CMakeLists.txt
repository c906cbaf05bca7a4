# isu::models: earth, orientations, units, instrument error models and specs.
# Header-only templates for the models; no Ceres here (it stays in budget/).
add_library(isu_models
  units.cc
  document_csv.cc
  earth.cc
  orientation.cc
  mounting.cc
  instrument_terms.cc
  datasheet_noise.cc
  instrument_spec.cc
  instrument_spec_datasheet.cc
  instrument_spec_reader.cc
  instrument_spec_writer.cc
  spec_override.cc
  json_fields.cc
  json_writer.cc
  noise_import.cc
  noise_yaml.cc
  input_file.cc
  output_file.cc
  spectrum.cc
  test_table.cc
  cases_dir.cc
  version.cc
)
add_library(isu::models ALIAS isu_models)
# Inside the tree headers are included as "part/name.h", the public API as <isu/name.h> (include/isu);
# installed, the API is PREFIX/include/isu/*.h and the parts' headers it needs
# PREFIX/include/isu/internal/part/ (cmake/install_headers.cmake): a consumer has only PREFIX/include
# on its path.
target_include_directories(isu_models PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(isu_models PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE yaml-cpp ${CMAKE_DL_LIBS} isu_warnings)

set_source_files_properties(version.cc PROPERTIES COMPILE_DEFINITIONS ISU_VERSION="${PROJECT_VERSION}")
