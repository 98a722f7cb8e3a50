# the ovallab binary as a user runs it
add_executable(app_tests test_cli.cpp test_cli_fabric.cpp test_cli_figures.cpp test_cli_stages.cpp)
target_link_libraries(app_tests PRIVATE GTest::gtest_main ovallab_options)
target_compile_definitions(app_tests PRIVATE
  OVALLAB_TESTDATA="${PROJECT_SOURCE_DIR}/tests/protocol/data"
  OVALLAB_ASSETS="${PROJECT_SOURCE_DIR}/assets"
  OVALLAB_BIN="$<TARGET_FILE:ovallab>"
  OVALLAB_HAS_RENDER=$<BOOL:${OVALLAB_RENDER}>)
add_dependencies(app_tests ovallab)
gtest_discover_tests(app_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")

# every door of the binary as strong as run (issue 17): the reproducers and the fuzz of each file
# a command reads (OVALLAB_TEST_BIN runs them against another binary)
add_executable(doors_tests test_doors.cpp test_fuzz_files.cpp)
target_link_libraries(doors_tests PRIVATE GTest::gtest_main ovallab_options)
target_compile_definitions(doors_tests PRIVATE
  OVALLAB_TESTDATA="${PROJECT_SOURCE_DIR}/tests/protocol/data"
  OVALLAB_ASSETS="${PROJECT_SOURCE_DIR}/assets"
  OVALLAB_BIN="$<TARGET_FILE:ovallab>"
  OVALLAB_HAS_RENDER=$<BOOL:${OVALLAB_RENDER}>)
add_dependencies(doors_tests ovallab)
gtest_discover_tests(doors_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
