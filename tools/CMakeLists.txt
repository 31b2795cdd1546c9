add_executable(envmap envmap.cpp)
target_link_libraries(envmap PRIVATE envmap::envmap CLI11::CLI11 nlohmann_json::nlohmann_json)
