find_package(benchmark REQUIRED)
add_executable(bench_resample bench_resample.cpp)
target_link_libraries(bench_resample PRIVATE envmap::analysis benchmark::benchmark)

# The prefiltered chain against a brute-force GGX average, per level (docs/ibl.md).
add_executable(prefilter_accuracy prefilter_accuracy.cpp)
target_link_libraries(prefilter_accuracy PRIVATE envmap::envmap)
