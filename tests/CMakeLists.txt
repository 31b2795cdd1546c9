find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests mirror lib/envmap/: one executable per module, in a folder per layer.
set(ENVMAP_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Shared test material")

# One precompiled header (GoogleTest and the standard library) and one compiled copy of
# the shared helpers for every test program: most of a test's compile time is gtest.h.
add_library(envmap_test_support STATIC unit/test_support.cpp)
target_link_libraries(envmap_test_support PUBLIC envmap::envmap GTest::gtest)
target_compile_definitions(envmap_test_support PUBLIC
  ENVMAP_SHARED_DIR="${ENVMAP_SHARED_DIR}"
  ENVMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_precompile_headers(envmap_test_support PRIVATE
  <gtest/gtest.h> <algorithm> <cmath> <cstdio> <filesystem> <functional> <map> <memory>
  <string> <vector>)

# Labels (one per test; gtest_discover_tests takes no lists): a unit test's layer (core, io,
# render, analysis, tasks, frontend), then e2e, peers, engine, slurm, install, layering.
# scripts/fresh-machine-check.sh and scripts/test-sanitize.sh select by them.
# Every Release test takes under 60 s on the 2-core machine, quiet; the bound leaves room
# for two CPU-bound processes beside the suite. Sanitized code runs several times slower.
if(ENVMAP_SANITIZE)
  set(ENVMAP_UNIT_TIMEOUT 600)
else()
  set(ENVMAP_UNIT_TIMEOUT 240)
endif()
function(envmap_unit_test name src)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR}/unit ${src})
  string(REGEX REPLACE "/.*" "" layer "${rel}")
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE envmap_test_support GTest::gtest_main OpenEXR::OpenEXR)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_precompile_headers(${name} REUSE_FROM envmap_test_support)
  # NO_PRETTY_VALUES: parameterized tests name their instances themselves.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
    PROPERTIES TIMEOUT ${ENVMAP_UNIT_TIMEOUT} LABELS ${layer})
endfunction()

# unit/<layer>/[<room>/]test_<module>.cpp, as lib/envmap/<layer>/[<room>/]<module>.cpp
file(GLOB unit_tests CONFIGURE_DEPENDS unit/*/test_*.cpp unit/*/*/test_*.cpp)
foreach(src IN LISTS unit_tests)
  get_filename_component(name ${src} NAME_WE)
  envmap_unit_test(${name} ${src})
endforeach()

# The core layer links and works with no other layer and no third-party library.
add_executable(test_core_alone unit/core/core_alone.cpp)
target_link_libraries(test_core_alone PRIVATE envmap::core)
add_test(NAME CoreAlone.ResamplesWithoutAnyOtherLayer COMMAND test_core_alone)
set_tests_properties(CoreAlone.ResamplesWithoutAnyOtherLayer PROPERTIES LABELS core)

# Below the front end no message names a command-line flag: errors carry a Remedy that the
# front end words (frontend/messages.h). Any string literal holding "--x" fails this.
add_test(NAME Layering.NoCommandLineFlagsBelowTheFrontEnd
  COMMAND sh -c "! grep -rnE '\"[^\"]*--[a-z]' core io render analysis tasks"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/lib/envmap)
set_tests_properties(Layering.NoCommandLineFlagsBelowTheFrontEnd PROPERTIES LABELS layering)

# End-to-end: the real CLI on real files.
function(envmap_e2e_test name)
  add_executable(${name} e2e/${name}.cpp e2e/cli_support.cpp)
  target_link_libraries(${name} PRIVATE envmap_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit ${CMAKE_CURRENT_SOURCE_DIR}/e2e)
  target_compile_definitions(${name} PRIVATE ENVMAP_EXE="$<TARGET_FILE:envmap>")
  target_precompile_headers(${name} REUSE_FROM envmap_test_support)
  add_dependencies(${name} envmap)
  if(ENVMAP_SANITIZE)
    # sanitized binaries run several times slower: scale the time bounds of the tests
    target_compile_definitions(${name} PRIVATE ENVMAP_TIME_SCALE=6)
  endif()
  set(label e2e)
  if(name STREQUAL "test_peers")
    set(label peers)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
    PROPERTIES TIMEOUT 900 LABELS ${label})
endfunction()
envmap_e2e_test(test_cli)
envmap_e2e_test(test_cli_usability)
envmap_e2e_test(test_hostile)
envmap_e2e_test(test_outputs_safe)
envmap_e2e_test(test_batch_cli)
envmap_e2e_test(test_render_cli)
envmap_e2e_test(test_peers)
# The check against OpenImageIO's texture system calls it directly.
target_link_libraries(test_peers PRIVATE OpenImageIO::OpenImageIO)

# Every envmap command of the README's ```sh blocks, as written, in order, in three parts.
foreach(part examples ibl analysis)
  add_test(NAME Readme.${part}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/readme_commands.sh $<TARGET_FILE:envmap>
            ${CMAKE_SOURCE_DIR}/README.md ${part} ${ENVMAP_SHARED_DIR})
  set_tests_properties(Readme.${part} PROPERTIES TIMEOUT 240 LABELS e2e)
endforeach()

# A real single-node SLURM (munged, slurmctld, slurmd) started and stopped by the fixture:
# job arrays, cancellation and requeue, SIGKILL mid-write, the merge step, two tasks on
# one output (tests/slurm/cases.sh). Its state lives under /tmp (a Unix socket path must
# stay short), one folder per build tree. Serial, because the cases count on the node's two
# CPUs being theirs and the e2e tests have time bounds.
string(MD5 slurm_hash "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${slurm_hash}" 0 10 slurm_hash)
set(ENVMAP_SLURM_DIR /tmp/envmap-slurm-${slurm_hash})
add_test(NAME Slurm.ClusterStart
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/cluster.sh start ${ENVMAP_SLURM_DIR} $<TARGET_FILE:envmap>)
add_test(NAME Slurm.ClusterStop
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/cluster.sh stop ${ENVMAP_SLURM_DIR})
set_tests_properties(Slurm.ClusterStart PROPERTIES FIXTURES_SETUP slurm
  SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 120 LABELS slurm)
set_tests_properties(Slurm.ClusterStop PROPERTIES FIXTURES_CLEANUP slurm
  RUN_SERIAL TRUE TIMEOUT 60 LABELS slurm)
foreach(case arrays cancel kill merge shared)
  add_test(NAME Slurm.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/cases.sh ${case} ${ENVMAP_SLURM_DIR} $<TARGET_FILE:envmap>)
  set_tests_properties(Slurm.${case} PROPERTIES FIXTURES_REQUIRED slurm
    SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 300 LABELS slurm)
endforeach()

# Texture files (KTX2, DDS) read by readers envmap did not write, and a real engine
# (three.js in Debian's chromium): npm packages pinned by tests/engine/package-lock.json,
# installed into the build folder by the fixture (a no-op once installed). Skipped (77)
# without node and npm unless ENVMAP_REQUIRE_PEERS=1 (scripts/install-deps.sh --tests
# installs them).
set(ENVMAP_JS_DIR ${CMAKE_BINARY_DIR}/js)
add_test(NAME Engine.InstallPackages
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/engine/run_if_node.sh
          bash ${CMAKE_CURRENT_SOURCE_DIR}/engine/install_packages.sh ${ENVMAP_JS_DIR})
set_tests_properties(Engine.InstallPackages PROPERTIES
  FIXTURES_SETUP engine_js SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS engine)
add_test(NAME Engine.TexturesReadByIndependentReaders
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/engine/run_if_node.sh
          bash ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_textures.sh $<TARGET_FILE:envmap> ${ENVMAP_JS_DIR})
set_tests_properties(Engine.TexturesReadByIndependentReaders PROPERTIES
  FIXTURES_REQUIRED engine_js SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS engine)
add_test(NAME Engine.ThreeJsInChromium
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/engine/run_if_node.sh
          bash ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_three.sh $<TARGET_FILE:envmap> ${ENVMAP_JS_DIR})
# Alone: chromium's SwiftShader keeps both cores busy, and the e2e tests have time bounds.
set_tests_properties(Engine.ThreeJsInChromium PROPERTIES
  FIXTURES_REQUIRED engine_js SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 600 LABELS engine)

# Another project built against the installed package (find_package(envmap)) and run. Not
# in the sanitized build: its static libraries would need the consumer built with the
# sanitizers too, and the test is about packaging, not memory.
if(NOT ENVMAP_SANITIZE)
  add_test(NAME Install.AProjectBuildsAgainstTheInstalledPackage
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(Install.AProjectBuildsAgainstTheInstalledPackage PROPERTIES
    TIMEOUT 300 LABELS install)
endif()
