# scenes, protocol and the ovallab binary
add_executable(app_tests test_scene.cpp test_protocol.cpp test_cli.cpp)
target_link_libraries(app_tests PRIVATE ovallab_protocol GTest::gtest_main)
target_compile_definitions(app_tests PRIVATE
  OVALLAB_ASSETS="${PROJECT_SOURCE_DIR}/assets"
  OVALLAB_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  OVALLAB_BIN="$<TARGET_FILE:ovallab>"
  OVALLAB_HAS_RENDER=$<BOOL:${OVALLAB_RENDER}>)
add_dependencies(app_tests ovallab)
gtest_discover_tests(app_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
