# Benchmarks (not part of ctest): bench_channel_step times full solver steps.
add_executable(bench_channel_step bench_channel_step.cpp)
target_link_libraries(bench_channel_step PRIVATE dmhs_core dmhs_warnings benchmark::benchmark)
