# scenes, the schema, the series and the protocol: one file per area
add_executable(protocol_tests test_scene.cpp test_protocol.cpp test_output.cpp test_extremes.cpp test_fabric_output.cpp
               test_resume_policy.cpp test_readers.cpp test_sweep_file.cpp test_stages.cpp test_rotation.cpp)
target_link_libraries(protocol_tests PRIVATE ovallab_protocol GTest::gtest_main ovallab_options)
target_compile_definitions(protocol_tests PRIVATE
  OVALLAB_ASSETS="${PROJECT_SOURCE_DIR}/assets"
  OVALLAB_SCENE_DOC="${PROJECT_SOURCE_DIR}/docs/scenes.md"
  OVALLAB_SWEEP_DOC="${PROJECT_SOURCE_DIR}/docs/sweeps.md"
  OVALLAB_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(protocol_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
