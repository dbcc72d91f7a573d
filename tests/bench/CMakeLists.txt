# Google Benchmark programs; run from the release preset (see BENCHMARKS.md).
add_executable(needlelab_bench sim_bench.cpp control_bench.cpp calibrate_bench.cpp)
target_link_libraries(needlelab_bench PRIVATE needlelab_core benchmark::benchmark)
target_compile_definitions(needlelab_bench PRIVATE NEEDLELAB_PHANTOM_DIR="${NEEDLELAB_PHANTOM_DIR}")
needlelab_target_options(needlelab_bench)
