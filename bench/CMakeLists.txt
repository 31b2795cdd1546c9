find_package(benchmark REQUIRED)
add_executable(bench_resample bench_resample.cpp)
target_link_libraries(bench_resample PRIVATE envmap::analysis benchmark::benchmark)
