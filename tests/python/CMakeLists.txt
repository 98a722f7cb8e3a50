# the Python module's tests, run by pytest from ctest when pytest is installed
execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
if(no_pytest)
  message(STATUS "python3-pytest or python3-numpy is missing: the Python tests are not registered (apt-get install python3-pytest python3-numpy)")
  return()
endif()
add_test(NAME python_tests COMMAND ${Python_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_tests PROPERTIES TIMEOUT 300 ENVIRONMENT
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python;OVALLAB_BIN=$<TARGET_FILE:ovallab>;OVALLAB_TESTDATA=${PROJECT_SOURCE_DIR}/tests/protocol/data;LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
