# the bridge from engine state to render frames, shared by the CLI and the GUI
add_library(ovallab_frames STATIC common/frame_builder.cpp)
target_include_directories(ovallab_frames PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common
                                                 ${PROJECT_SOURCE_DIR}/render/include)
target_link_libraries(ovallab_frames PUBLIC ovallab_protocol PRIVATE ovallab_options)

find_package(CLI11 REQUIRED)
file(GLOB OVALLAB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(ovallab ${OVALLAB_CLI_SOURCES})
target_link_libraries(ovallab PRIVATE ovallab_frames CLI11::CLI11 Threads::Threads ovallab_options)
if(OVALLAB_RENDER)
  target_link_libraries(ovallab PRIVATE ovallab_render)
  target_compile_definitions(ovallab PRIVATE OVALLAB_HAVE_RENDER=1)
endif()

if(OVALLAB_GUI AND OVALLAB_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()

include(GNUInstallDirs)
install(TARGETS ovallab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
