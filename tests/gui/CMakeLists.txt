# ovallab-gui tests: the worker/window exchange (plain and under ThreadSanitizer) and an
# end-to-end screenshot of the window under Xvfb.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

set(GUI_TEST_DEFS OVALLAB_QUICK_SCENE="${PROJECT_SOURCE_DIR}/assets/scenes/quick.toml")

add_executable(gui_tests worker_test.cpp screenshot_test.cpp)
target_link_libraries(gui_tests PRIVATE ovallab_gui_worker PkgConfig::STB GTest::gtest_main)
target_compile_definitions(gui_tests PRIVATE ${GUI_TEST_DEFS} OVALLAB_GUI_EXE="$<TARGET_FILE:ovallab-gui>")
add_dependencies(gui_tests ovallab-gui)
gtest_discover_tests(gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)

# The same worker test under ThreadSanitizer. The worker, the frame builder and the engine and
# protocol sources it needs are compiled into this one executable with -fsanitize=thread, so no
# uninstrumented copy of the engine hides a race. Only GoogleTest itself is not instrumented.
option(OVALLAB_GUI_TSAN_TEST "Build gui_worker_tsan_test (ThreadSanitizer)" ON)
if(OVALLAB_GUI_TSAN_TEST)
  find_package(tomlplusplus REQUIRED)   # imported targets are directory-scoped: find them here too
  find_package(nlohmann_json REQUIRED)
  file(GLOB TSAN_ENGINE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/src/*.cpp)
  file(GLOB TSAN_PROTOCOL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/protocol/src/*.cpp)
  add_executable(gui_worker_tsan_test worker_test.cpp ${PROJECT_SOURCE_DIR}/app/gui/worker.cpp
                 ${PROJECT_SOURCE_DIR}/app/common/frame_builder.cpp ${TSAN_ENGINE_SOURCES} ${TSAN_PROTOCOL_SOURCES})
  target_include_directories(gui_worker_tsan_test PRIVATE
    ${PROJECT_SOURCE_DIR}/app/gui ${PROJECT_SOURCE_DIR}/app/common ${PROJECT_SOURCE_DIR}/render/include
    ${PROJECT_SOURCE_DIR}/engine/include ${PROJECT_SOURCE_DIR}/engine/protocol/include
    ${PROJECT_SOURCE_DIR}/engine/protocol/src)
  target_compile_definitions(gui_worker_tsan_test PRIVATE ${GUI_TEST_DEFS} OVALLAB_TSAN_BUILD=1)
  target_compile_options(gui_worker_tsan_test PRIVATE -fsanitize=thread -fno-omit-frame-pointer -O1 -g)
  target_link_options(gui_worker_tsan_test PRIVATE -fsanitize=thread)
  target_link_libraries(gui_worker_tsan_test PRIVATE Eigen3::Eigen tomlplusplus::tomlplusplus
                        nlohmann_json::nlohmann_json Threads::Threads GTest::gtest_main)
  # TSan of GCC 12 cannot map its shadow memory with the kernel's full address randomisation:
  # run it with ASLR off (setarch -R). halt_on_error makes any report fail the test.
  find_program(SETARCH setarch)
  set(TSAN_LAUNCH)
  if(SETARCH)
    set(TSAN_LAUNCH ${SETARCH} ${CMAKE_SYSTEM_PROCESSOR} -R)
  endif()
  add_test(NAME gui_worker_tsan COMMAND ${TSAN_LAUNCH} $<TARGET_FILE:gui_worker_tsan_test>)
  set_tests_properties(gui_worker_tsan PROPERTIES TIMEOUT 120
    ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1 second_deadlock_stack=1 exitcode=66")
endif()

# engine throughput without a window, the baseline for ovallab-gui's particle-steps/s (not a test)
add_executable(gui_worker_bench worker_bench.cpp)
target_link_libraries(gui_worker_bench PRIVATE ovallab_gui_worker)
