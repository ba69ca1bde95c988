find_package(benchmark REQUIRED)
add_executable(bridgepound_bench bench_main.cpp)
target_link_libraries(bridgepound_bench PRIVATE bridgepound bridgepound_warnings benchmark::benchmark_main fmt::fmt)
target_compile_definitions(bridgepound_bench PRIVATE
  BRIDGEPOUND_SHARED_MOTIONS="${BRIDGEPOUND_MOTIONS_DIR}"
  BRIDGEPOUND_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
