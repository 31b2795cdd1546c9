# What the build needs: the library's dependencies (envmapLibraryDependencies.cmake, which
# the installed package uses too) and the CLI's.
include(${CMAKE_CURRENT_LIST_DIR}/envmapLibraryDependencies.cmake)
find_package(CLI11 CONFIG REQUIRED)
