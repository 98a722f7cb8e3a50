find_package(GTest REQUIRED)
include(GoogleTest)

# engine tests: one file per engine area
file(GLOB ENGINE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
if(ENGINE_TEST_SOURCES)
  add_executable(engine_tests ${ENGINE_TEST_SOURCES})
  target_link_libraries(engine_tests PRIVATE ovallab_engine GTest::gtest_main ovallab_options)
  gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

if(OVALLAB_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
add_subdirectory(protocol)
add_subdirectory(app)
if(OVALLAB_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(sweep)
if(OVALLAB_GUI AND OVALLAB_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()
# cmake --install into a temporary prefix, used from outside the trees
set(install_python OFF)
if(OVALLAB_PYTHON)
  set(install_python ON)
endif()
set(install_gui OFF)
if(TARGET ovallab-gui)
  set(install_gui ON)
endif()
add_test(NAME install_prefix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_prefix.sh ${PROJECT_BINARY_DIR} ${install_python} ${install_gui})
set_tests_properties(install_prefix PROPERTIES TIMEOUT 120
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
# the Debian package (cpack -G DEB): its files, its dependencies, unpacked and used; label
# "package" (ctest -LE package skips it), skipped where dpkg-deb or dpkg-shlibdeps is missing
add_test(NAME deb_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_package.sh ${PROJECT_BINARY_DIR} ${install_python} ${install_gui})
set_tests_properties(deb_package PROPERTIES TIMEOUT 300 LABELS package SKIP_RETURN_CODE 77
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")

# the reproduction pages from the shipped tables (docs/data/): regenerated and compared, and every
# hand-written number of their checked sections against the data (Debian's python3-pandas and
# python3-matplotlib; skipped, saying so, without them). Neither runs a sweep.
find_program(OVALLAB_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(OVALLAB_DEBIAN_PYTHON)
  set(pages_skip_if_missing "import pandas, matplotlib, numpy")
  add_test(NAME pages COMMAND bash -c "${OVALLAB_DEBIAN_PYTHON} -c '${pages_skip_if_missing}' 2>/dev/null || { echo 'python3-pandas or python3-matplotlib is missing: apt-get install python3-pandas python3-matplotlib'; exit 77; }; exec ${OVALLAB_DEBIAN_PYTHON} tools/reproduction_report.py --check"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME page_numbers COMMAND bash -c "${OVALLAB_DEBIAN_PYTHON} -c '${pages_skip_if_missing}' 2>/dev/null || { echo 'python3-pandas is missing'; exit 77; }; exec ${OVALLAB_DEBIAN_PYTHON} tools/page_numbers.py"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(pages page_numbers PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
