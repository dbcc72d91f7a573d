# Google Benchmark programs; run from the release preset (see BENCHMARKS.md).
add_executable(needlelab_bench sim_bench.cpp control_bench.cpp calibrate_bench.cpp io_bench.cpp)
target_link_libraries(needlelab_bench PRIVATE needlelab_core benchmark::benchmark)
target_compile_definitions(needlelab_bench PRIVATE NEEDLELAB_PHANTOM_DIR="${NEEDLELAB_PHANTOM_DIR}")
needlelab_target_options(needlelab_bench)

# The window's responsiveness while it steers and plots live (offscreen).
add_executable(gui_bench gui_bench.cpp)
target_link_libraries(gui_bench PRIVATE needlelab_ui benchmark::benchmark Qt6::Test)
target_compile_definitions(gui_bench PRIVATE NEEDLELAB_PHANTOM_DIR="${NEEDLELAB_PHANTOM_DIR}")
needlelab_target_options(gui_bench)
