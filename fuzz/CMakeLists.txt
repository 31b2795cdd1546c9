# libFuzzer targets (fuzz/README.md): image reading, batch manifests, OBJ meshes, writing.
foreach(target fuzz_convert fuzz_manifest fuzz_obj fuzz_write)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE envmap::envmap)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
