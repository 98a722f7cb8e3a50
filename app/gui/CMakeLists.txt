# ovallab-gui: GLFW + Dear ImGui around the renderer, the engine in a worker thread.
# ImGui lives only here; the worker/window exchange (worker.cpp) does not use it, so it is a
# library of its own that the tests (and a ThreadSanitizer build of it) link without a window.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)

add_library(ovallab_gui_worker STATIC worker.cpp worker_publish.cpp worker_timeline.cpp history.cpp replay.cpp)
target_include_directories(ovallab_gui_worker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ovallab_gui_worker PUBLIC ovallab_frames Threads::Threads PRIVATE ovallab_options)

add_executable(ovallab-gui main.cpp window_io.cpp view.cpp panels.cpp timeline_panel.cpp options.cpp recorder.cpp)
find_package(CLI11 REQUIRED)
target_link_libraries(ovallab-gui PRIVATE ovallab_gui_worker ovallab_render ovallab_options CLI11::CLI11
                      PkgConfig::IMGUI PkgConfig::GLFW3 ${CMAKE_DL_LIBS})
# scenes are found beside the sources, or relative to the working directory
target_compile_definitions(ovallab-gui PRIVATE OVALLAB_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
# beside the CLI: build/app/ovallab-gui
set_target_properties(ovallab-gui PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
install(TARGETS ovallab-gui RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
