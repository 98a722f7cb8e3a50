# the DEM engine: Eigen, Highway and the standard library only (no GL, GLFW or ImGui)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET GLOBAL libhwy)  # Debian's libhwy-dev
add_library(ovallab_engine STATIC
  src/cell.cpp
  src/contact.cpp
  src/control.cpp
  src/fabric.cpp
  src/kernels.cpp
  src/measures.cpp
  src/memory.cpp
  src/neighbours.cpp
  src/oval.cpp
  src/packing.cpp
  src/particles.cpp
  src/sample.cpp
  src/simulation.cpp
  src/thread_pool.cpp
  src/tiling.cpp
  src/grain_order.cpp
)
target_include_directories(ovallab_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# the passes are compiled for each Highway target: on x86 one lane, SSE4 (2 lanes), AVX2 (4),
# AVX-512 (8); on Arm NEON and SVE. SSSE3 is left out (SSE4 serves a processor that has it):
# each target is another copy of every law's passes to compile
target_compile_definitions(ovallab_engine PRIVATE "HWY_DISABLED_TARGETS=HWY_SSSE3")
target_link_libraries(ovallab_engine PUBLIC Eigen3::Eigen Threads::Threads PkgConfig::HWY PRIVATE ovallab_options)
target_compile_features(ovallab_engine PUBLIC cxx_std_20)
