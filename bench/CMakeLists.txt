# benchmarks: speed is measured here, never in timed tests
add_executable(engine_bench engine_bench.cpp)
target_link_libraries(engine_bench PRIVATE ovallab_engine ovallab_protocol ovallab_options)
add_executable(stability_bench stability_bench.cpp)
target_link_libraries(stability_bench PRIVATE ovallab_engine ovallab_options)
