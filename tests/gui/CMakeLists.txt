# ovallab-gui tests: the worker/window exchange (plain and under ThreadSanitizer) and an
# end-to-end screenshot of the window under Xvfb.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

set(GUI_TEST_DEFS OVALLAB_QUICK_SCENE="${PROJECT_SOURCE_DIR}/assets/scenes/quick.toml"
                  OVALLAB_SPLIT_SCENE="${CMAKE_CURRENT_SOURCE_DIR}/data/split.toml"
                  OVALLAB_BIN="$<TARGET_FILE:ovallab>")

add_executable(gui_tests worker_test.cpp history_test.cpp options_test.cpp screenshot_test.cpp e2e_test.cpp)
target_link_libraries(gui_tests PRIVATE ovallab_gui_worker PkgConfig::STB GTest::gtest_main ovallab_options)
target_compile_definitions(gui_tests PRIVATE ${GUI_TEST_DEFS} OVALLAB_GUI_EXE="$<TARGET_FILE:ovallab-gui>")
add_dependencies(gui_tests ovallab-gui ovallab)
gtest_discover_tests(gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp;TSAN_OPTIONS=halt_on_error=1:suppressions=${PROJECT_SOURCE_DIR}/tests/tsan.supp")

# The same worker test under ThreadSanitizer, in an ordinary build: the worker and the engine,
# protocol and frame libraries below it are copies of those targets built with
# -fsanitize=thread (ovallab_sanitized_copy), so no uninstrumented engine hides a race. Only
# GoogleTest itself is not instrumented. A sanitizer build (OVALLAB_ASAN, OVALLAB_TSAN) leaves
# it out: there the whole suite is already sanitized, and -fsanitize=thread cannot be mixed in.
option(OVALLAB_GUI_TSAN_TEST "Build gui_worker_tsan_test (ThreadSanitizer)" ON)
if(OVALLAB_GUI_TSAN_TEST AND NOT OVALLAB_ASAN AND NOT OVALLAB_TSAN)
  set(TSAN_FLAGS -fsanitize=thread -fno-omit-frame-pointer -O1 -g)
  foreach(lib ovallab_engine ovallab_protocol ovallab_frames ovallab_gui_worker)
    ovallab_sanitized_copy(${lib} _tsan ${TSAN_FLAGS})
  endforeach()
  add_executable(gui_worker_tsan_test worker_test.cpp)
  target_compile_definitions(gui_worker_tsan_test PRIVATE ${GUI_TEST_DEFS} OVALLAB_TSAN_BUILD=1)
  target_compile_options(gui_worker_tsan_test PRIVATE ${TSAN_FLAGS})
  target_link_libraries(gui_worker_tsan_test PRIVATE ovallab_gui_worker_tsan GTest::gtest_main)
  add_dependencies(gui_worker_tsan_test ovallab)
  # TSan of GCC 12 cannot map its shadow memory with the kernel's full address randomisation:
  # run it with ASLR off (setarch -R). halt_on_error makes any report fail the test.
  find_program(SETARCH setarch)
  set(TSAN_LAUNCH)
  if(SETARCH)
    set(TSAN_LAUNCH ${SETARCH} ${CMAKE_SYSTEM_PROCESSOR} -R)
  endif()
  add_test(NAME gui_worker_tsan COMMAND ${TSAN_LAUNCH} $<TARGET_FILE:gui_worker_tsan_test>)
  set_tests_properties(gui_worker_tsan PROPERTIES TIMEOUT 180
    ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1 second_deadlock_stack=1 exitcode=66")
endif()

# engine throughput without a window, the baseline for ovallab-gui's particle-steps/s (not a test)
add_executable(gui_worker_bench worker_bench.cpp)
target_link_libraries(gui_worker_bench PRIVATE ovallab_gui_worker ovallab_options)

# the history's memory per kept state, its cost to the engine and the latency of going back
# (docs/gui.md; not a test)
add_executable(gui_history_bench history_bench.cpp)
target_link_libraries(gui_history_bench PRIVATE ovallab_gui_worker ovallab_options)
