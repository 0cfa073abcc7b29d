# One static library per layer; dependencies point one way:
#   math -> geometry -> accel -> shading -> scene -> {trace, raster} -> image -> cli
# Each library takes every .cpp in its folder, so adding a file needs no CMake edit.
function(crossray_library name dir)
  file(GLOB_RECURSE _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_library(${name} STATIC ${_sources})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC crossray_options)
endfunction()

crossray_library(crossray_math math)
target_link_libraries(crossray_math PUBLIC glm::glm)

crossray_library(crossray_geometry geometry)
target_link_libraries(crossray_geometry PUBLIC crossray_math)

crossray_library(crossray_scene scene)
target_link_libraries(crossray_scene PUBLIC crossray_geometry PRIVATE yaml-cpp)

# Debian 12's OpenImageIO config lists /usr/include/opencv4 (libopencv-dev, which OIIO does
# not need for reading and writing files) among its include folders, and OpenColorIO's,
# installed straight into /usr/share/cmake, computes its prefix wrongly and lists /include.
# CMake refuses missing include folders: keep the ones that exist (the headers themselves
# are in /usr/include).
foreach(_target OpenImageIO::OpenImageIO OpenColorIO::OpenColorIO)
  foreach(_property INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
    get_target_property(_dirs ${_target} ${_property})
    if(_dirs)
      set(_existing)
      foreach(_dir IN LISTS _dirs)
        if(EXISTS ${_dir})
          list(APPEND _existing ${_dir})
        endif()
      endforeach()
      set_target_properties(${_target} PROPERTIES ${_property} "${_existing}")
    endif()
  endforeach()
endforeach()
crossray_library(crossray_image image)
target_link_libraries(crossray_image PUBLIC crossray_math PRIVATE OpenImageIO::OpenImageIO OpenColorIO::OpenColorIO)
# The shipped OCIO config is compiled in (a binary then needs no file beside it; $OCIO still
# overrides it); editing ocio/config.ocio re-runs CMake.
set(_ocio_config ${PROJECT_SOURCE_DIR}/ocio/config.ocio)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_ocio_config})
file(READ ${_ocio_config} CROSSRAY_OCIO_CONFIG)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/image/shipped_ocio_config.hpp
  CONTENT "#pragma once\n// Generated from ocio/config.ocio by src/CMakeLists.txt.\nnamespace crossray {\ninline constexpr char kShippedOcioConfig[] = R\"ocio(@CROSSRAY_OCIO_CONFIG@)ocio\";\n}\n"
  @ONLY)
target_include_directories(crossray_image PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(crossray_image PRIVATE CROSSRAY_VERSION="${PROJECT_VERSION}")
