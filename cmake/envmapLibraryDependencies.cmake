# Finds the envmap library's dependencies from Debian 12's packages and works around two
# packaging defects there without touching system files. Used by the build
# (EnvmapDependencies.cmake) and by the installed package (envmapConfig.cmake), whose static
# libraries link these:
#  - OpenImageIO's exported target lists /usr/include/opencv4 among its include
#    directories; that folder exists only with libopencv-dev, and CMake rejects an
#    imported target with a missing include directory. We drop missing folders.
#  - OpenColorIO's CMake config computes its prefix as "/" (include dir "/include");
#    its pkg-config file is correct, so we use that.
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

find_package(OpenImageIO CONFIG REQUIRED)
foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${prop})
  if(dirs)
    set(kept "")
    foreach(d IN LISTS dirs)
      if(d MATCHES "^\\$<" OR EXISTS "${d}")
        list(APPEND kept "${d}")
      endif()
    endforeach()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${prop} "${kept}")
  endif()
endforeach()

find_package(OpenEXR CONFIG REQUIRED)
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
# libpng directly, only to vet PNG files with handlers of our own (io/image_io.cpp).
find_package(PNG REQUIRED)
