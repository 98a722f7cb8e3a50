# renderer tests: tiny known frames drawn through OSMesa, checked pixel by pixel
add_executable(render_tests
  render_test_util.cpp
  test_colour.cpp
  test_ovals.cpp
  test_chains.cpp
  test_layouts.cpp
  test_periodic.cpp
  test_roses.cpp
  test_vector_figures.cpp)
# the geometry helpers are tested directly, so the tests see the library's private headers
target_include_directories(render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../render/src)
target_link_libraries(render_tests PRIVATE ovallab_render ovallab_engine GTest::gtest_main ovallab_options
                      PkgConfig::CAIRO)  # engine: test shapes; cairo: the vector figures' canvas
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
