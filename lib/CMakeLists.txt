# One static library per layer; a layer links only the layers under it and the third-party
# libraries it needs, so the dependency graph is the architecture (README "Where things are"):
#
#   frontend  the option vocabulary shared by the CLI and batch manifests
#   tasks     file-in/file-out operations: convert, render, compare, analyze, info, generate, batch
#   analysis  layout analysis, map comparison, heatmaps, reports, analytic environments
#   render    preview scenes traced against a filtered environment lookup
#   io        image files (OpenImageIO, OpenEXR, libpng), colour (OpenColorIO), layout detection
#   core      geometry and sampling: layouts, filters, footprints, pyramid, resampler (no
#             third-party dependency)
#
# Headers and sources sit side by side under lib/envmap/<layer>/ and are included as
# <envmap/<layer>/name.h>. Headers in a layer's rooms (core/layouts/, core/resample/) and in
# detail/ folders are internal: they are not installed, and no installed header includes
# one.
function(envmap_layer layer)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/envmap/${layer}/*.cpp)
  add_library(envmap_${layer} STATIC ${sources})
  add_library(envmap::${layer} ALIAS envmap_${layer})
  set_target_properties(envmap_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(envmap_${layer} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(envmap_${layer} PROPERTIES EXPORT_NAME ${layer})
endfunction()

envmap_layer(core)
target_link_libraries(envmap_core PUBLIC Threads::Threads)

envmap_layer(io)
target_link_libraries(envmap_io PUBLIC envmap_core
  PRIVATE OpenImageIO::OpenImageIO OpenEXR::OpenEXR OpenEXR::OpenEXRCore PkgConfig::OCIO PNG::PNG
          nlohmann_json::nlohmann_json)

envmap_layer(render)
target_link_libraries(envmap_render PUBLIC envmap_core PRIVATE tinyobjloader::tinyobjloader)

envmap_layer(analysis)
target_link_libraries(envmap_analysis PUBLIC envmap_io
  PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)

envmap_layer(tasks)
target_link_libraries(envmap_tasks PUBLIC envmap_analysis envmap_render
  PRIVATE nlohmann_json::nlohmann_json)

envmap_layer(frontend)
target_link_libraries(envmap_frontend PUBLIC envmap_tasks PRIVATE nlohmann_json::nlohmann_json)

# Everything, for the tests, the fuzzer and other projects.
add_library(envmap_all INTERFACE)
target_link_libraries(envmap_all INTERFACE envmap_frontend)
set_target_properties(envmap_all PROPERTIES EXPORT_NAME envmap)
add_library(envmap::envmap ALIAS envmap_all)

# The installed package: `find_package(envmap)` gives envmap::envmap (every layer) and
# envmap::core ... envmap::frontend; the static libraries' own dependencies are found again
# by envmapConfig.cmake (cmake/envmapLibraryDependencies.cmake).
include(CMakePackageConfigHelpers)
install(TARGETS envmap_core envmap_io envmap_render envmap_analysis envmap_tasks envmap_frontend
                envmap_all
  EXPORT envmapTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY envmap DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h"
  PATTERN "detail" EXCLUDE PATTERN "layouts" EXCLUDE PATTERN "resample" EXCLUDE)
set(ENVMAP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/envmap)
install(EXPORT envmapTargets NAMESPACE envmap:: DESTINATION ${ENVMAP_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/envmapConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/envmapConfig.cmake INSTALL_DESTINATION ${ENVMAP_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/envmapConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/envmapConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/envmapConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/envmapLibraryDependencies.cmake
  DESTINATION ${ENVMAP_CMAKE_DIR})
