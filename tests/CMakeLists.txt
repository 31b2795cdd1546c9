find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests mirror lib/: one executable per module.
set(ENVMAP_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Shared test material")
function(envmap_unit_test name)
  add_executable(${name} unit/${name}.cpp unit/test_support.cpp)
  target_link_libraries(${name} PRIVATE envmap::envmap GTest::gtest_main OpenEXR::OpenEXR)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_compile_definitions(${name} PRIVATE
    ENVMAP_SHARED_DIR="${ENVMAP_SHARED_DIR}"
    ENVMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

file(GLOB unit_tests CONFIGURE_DEPENDS unit/test_*.cpp)
foreach(src IN LISTS unit_tests)
  get_filename_component(name ${src} NAME_WE)
  if(NOT name STREQUAL "test_support")
    envmap_unit_test(${name})
  endif()
endforeach()

# End-to-end: the real CLI on real files.
function(envmap_e2e_test name)
  add_executable(${name} e2e/${name}.cpp e2e/cli_support.cpp unit/test_support.cpp)
  target_link_libraries(${name} PRIVATE envmap::envmap GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit ${CMAKE_CURRENT_SOURCE_DIR}/e2e)
  target_compile_definitions(${name} PRIVATE
    ENVMAP_SHARED_DIR="${ENVMAP_SHARED_DIR}"
    ENVMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    ENVMAP_EXE="$<TARGET_FILE:envmap>")
  add_dependencies(${name} envmap)
  if(ENVMAP_SANITIZE)
    # sanitized binaries run several times slower: scale the time bounds of the tests
    target_compile_definitions(${name} PRIVATE ENVMAP_TIME_SCALE=6)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()
envmap_e2e_test(test_cli)
envmap_e2e_test(test_hostile)
envmap_e2e_test(test_batch_cli)
envmap_e2e_test(test_render_cli)
