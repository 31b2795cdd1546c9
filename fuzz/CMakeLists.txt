add_executable(fuzz_convert fuzz_convert.cpp)
target_link_libraries(fuzz_convert PRIVATE envmap::envmap)
target_link_options(fuzz_convert PRIVATE -fsanitize=fuzzer)
