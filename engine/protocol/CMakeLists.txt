# scenes, protocols and run output: the engine plus toml++ and nlohmann-json (header-only)
add_library(ovallab_protocol STATIC
  src/import.cpp
  src/output.cpp
  src/protocol.cpp
  src/run.cpp
  src/scene.cpp
  src/schema.cpp
  src/series.cpp
)
target_include_directories(ovallab_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ovallab_protocol PUBLIC ovallab_engine tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                      PRIVATE ovallab_options)
