# The CLI: main.cpp dispatches, commands/<name>.cpp registers and runs one subcommand (or a
# family: to-*, render/to-perspective, compare/roundtrip), cli.cpp holds what they share.
file(GLOB ENVMAP_COMMANDS CONFIGURE_DEPENDS commands/*.cpp)
add_executable(envmap main.cpp cli.cpp ${ENVMAP_COMMANDS})
target_link_libraries(envmap PRIVATE envmap::frontend CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS envmap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
