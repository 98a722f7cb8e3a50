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
# the file formats (engine/files/: CSV, series, checkpoint, snapshots, VTK, sweep and import files,
# the run directory's files) are compiled into the same library: a run writes its files and a
# checkpoint holds the protocol's state, so the two call each other
set(OVALLAB_FILES ${PROJECT_SOURCE_DIR}/engine/files)
add_library(ovallab_protocol STATIC
  ${OVALLAB_STAGE_SOURCES}
  src/compare.cpp
  src/estimate.cpp
  src/plots.cpp
  src/presets.cpp
  src/protocol.cpp
  src/resume_policy.cpp
  src/run.cpp
  src/scene.cpp
  src/schema.cpp
  src/shear_measures.cpp
  ${OVALLAB_FILES}/src/checkpoint.cpp
  ${OVALLAB_FILES}/src/csv.cpp
  ${OVALLAB_FILES}/src/fabric_io.cpp
  ${OVALLAB_FILES}/src/import.cpp
  ${OVALLAB_FILES}/src/output.cpp
  ${OVALLAB_FILES}/src/run_files.cpp
  ${OVALLAB_FILES}/src/series.cpp
  ${OVALLAB_FILES}/src/snapshot.cpp
  ${OVALLAB_FILES}/src/snapshot_vtk.cpp
  ${OVALLAB_FILES}/src/sweep_file.cpp
  ${OVALLAB_FILES}/src/vtk_xml.cpp
)
add_dependencies(ovallab_protocol ovallab_version_header)
target_include_directories(ovallab_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${OVALLAB_FILES}/include
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/src ${OVALLAB_FILES}/src)
target_link_libraries(ovallab_protocol PUBLIC ovallab_engine tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                      PRIVATE ZLIB::ZLIB ovallab_options)
