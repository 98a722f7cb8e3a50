cmake_minimum_required(VERSION 3.20)
project(ovallab VERSION 0.2.0 LANGUAGES C CXX)  # as ovallab --version says (ovallab_version)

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
option(OVALLAB_PYTHON "Build the Python module (pybind11, Debian's pybind11-dev)" ON)

# flags per target: ovallab_options (floating point, warnings, sanitizers) on each of ours
include(cmake/ovallab_targets.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# found here, not in engine/protocol: imported targets are seen only below where they are found
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED)  # CRC32 of checkpoints
if(OVALLAB_PYTHON AND (OVALLAB_ASAN OR OVALLAB_TSAN))
  # a sanitized extension module needs its runtime preloaded into an unsanitized python3
  message(STATUS "OVALLAB_ASAN/OVALLAB_TSAN: no Python module (a sanitized module cannot load into Debian's python3)")
  set(OVALLAB_PYTHON OFF)
endif()
if(OVALLAB_PYTHON)
  # Debian's python3 (its numpy and pandas), not another one first on the PATH
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python COMPONENTS Interpreter Development)
  find_package(pybind11 CONFIG)
  if(NOT pybind11_FOUND OR NOT Python_FOUND)
    message(STATUS "pybind11 or Python development files not found: no Python module (apt-get install pybind11-dev python3-dev)")
    set(OVALLAB_PYTHON OFF)
  endif()
endif()
# the libraries go into the Python module too: position-independent code (no bit changes)
set(CMAKE_POSITION_INDEPENDENT_CODE ${OVALLAB_PYTHON})

add_subdirectory(engine)
add_subdirectory(engine/protocol)
if(OVALLAB_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
else()
  set(OVALLAB_RENDER OFF)
endif()
add_subdirectory(app)
if(OVALLAB_PYTHON)
  add_subdirectory(python)
endif()
if(OVALLAB_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)

# cmake --install: the binaries in PREFIX/bin, the Python package where python3 finds it, the
# scenes in PREFIX/share/ovallab/scenes (the GUI lists them)
include(GNUInstallDirs)
install(DIRECTORY assets/scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/ovallab)

# `lab`: what a user runs (the quick start builds only this): the CLI, the GUI and the Python
# module where they are configured; the tests and benches are built by tools/test.sh
add_custom_target(lab)
foreach(t ovallab ovallab-gui _ovallab)
  if(TARGET ${t})
    add_dependencies(lab ${t})
  endif()
endforeach()

# man pages, the GUI's menu entry, and the Debian package (cpack -G DEB)
include(cmake/ovallab_package.cmake)
