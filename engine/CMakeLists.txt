# the DEM engine: Eigen and the standard library only (no GL, GLFW or ImGui)
add_library(ovallab_engine STATIC
  src/cell.cpp
  src/contact_pass.cpp
  src/pair_kernel_avx2.cpp
  src/grain_kernel_avx2.cpp
  src/control.cpp
  src/fabric.cpp
  src/measures.cpp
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
target_include_directories(ovallab_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ovallab_engine PUBLIC Eigen3::Eigen Threads::Threads PRIVATE ovallab_options)
target_compile_features(ovallab_engine PUBLIC cxx_std_20)
