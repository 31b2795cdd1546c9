file(GLOB ENVMAP_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp src/layouts/*.cpp src/render/*.cpp)
add_library(envmap_lib STATIC ${ENVMAP_LIB_SOURCES})
add_library(envmap::envmap ALIAS envmap_lib)
set_target_properties(envmap_lib PROPERTIES OUTPUT_NAME envmap POSITION_INDEPENDENT_CODE ON)
target_include_directories(envmap_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(envmap_lib
  PUBLIC Threads::Threads
  PRIVATE OpenImageIO::OpenImageIO OpenEXR::OpenEXR OpenEXR::OpenEXRCore PkgConfig::OCIO PNG::PNG nlohmann_json::nlohmann_json
          tinyobjloader::tinyobjloader)
