# scenes, protocols and run output: the engine plus toml++, nlohmann-json (header-only) and zlib
# the git commit and compiler for --version and the manifests, refreshed at every build
set(OVALLAB_VERSION_H ${CMAKE_CURRENT_BINARY_DIR}/generated/version.h)
add_custom_target(ovallab_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${OVALLAB_VERSION_H}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${OVALLAB_VERSION_H}
  COMMENT "ovallab version header")
# the stage kinds, one source each (stages.h lists them)
file(GLOB OVALLAB_STAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/stages/*.cpp)
add_library(ovallab_protocol STATIC
  ${OVALLAB_STAGE_SOURCES}
  src/checkpoint.cpp
  src/compare.cpp
  src/csv.cpp
  src/estimate.cpp
  src/fabric_io.cpp
  src/import.cpp
  src/output.cpp
  src/plots.cpp
  src/presets.cpp
  src/protocol.cpp
  src/resume_policy.cpp
  src/run.cpp
  src/run_files.cpp
  src/scene.cpp
  src/schema.cpp
  src/series.cpp
  src/shear_measures.cpp
  src/snapshot.cpp
  src/sweep_file.cpp
  src/snapshot_vtk.cpp
  src/vtk_xml.cpp
)
add_dependencies(ovallab_protocol ovallab_version_header)
target_include_directories(ovallab_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ovallab_protocol PUBLIC ovallab_engine tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                      PRIVATE ZLIB::ZLIB ovallab_options)
