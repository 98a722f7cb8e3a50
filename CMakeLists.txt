cmake_minimum_required(VERSION 3.20)
project(ovallab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OVALLAB_WERROR "Treat warnings as errors" OFF)
option(OVALLAB_ASAN "Build with address and undefined-behaviour sanitizers" OFF)
option(OVALLAB_TSAN "Build with the thread sanitizer" OFF)
option(OVALLAB_RENDER "Build the OpenGL renderer (OSMesa) and frame output" ON)
option(OVALLAB_GUI "Build ovallab-gui (GLFW + Dear ImGui)" ON)
option(OVALLAB_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})

# flags per target: ovallab_options (floating point, warnings, sanitizers) on each of ours
include(cmake/ovallab_targets.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# found here, not in engine/protocol: imported targets are seen only below where they are found
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED)  # CRC32 of checkpoints

add_subdirectory(engine)
add_subdirectory(engine/protocol)
if(OVALLAB_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
else()
  set(OVALLAB_RENDER OFF)
endif()
add_subdirectory(app)
if(OVALLAB_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
