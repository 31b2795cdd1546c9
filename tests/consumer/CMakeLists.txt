# A project of its own that uses the installed envmap package, as another project would:
# built by tests/consumer/run.sh against a `cmake --install` of the build.
cmake_minimum_required(VERSION 3.18)
project(envmap_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(envmap 0.1 REQUIRED)
add_executable(lat_long_to_cube lat_long_to_cube.cpp)
target_link_libraries(lat_long_to_cube PRIVATE envmap::envmap)
