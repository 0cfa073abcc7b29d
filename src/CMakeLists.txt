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

crossray_library(crossray_shading shading)
target_link_libraries(crossray_shading PUBLIC crossray_geometry)
# The shared BRDF's GLSL text for the raster path (shading/brdf_glsl_source.hpp).
include(${PROJECT_SOURCE_DIR}/cmake/CrossrayEmbedText.cmake)
crossray_embed_text(crossray_shading crossray
  ${CMAKE_CURRENT_BINARY_DIR}/generated/brdf_glsl_source.cpp
  kBrdfGlslPrelude ${CMAKE_CURRENT_SOURCE_DIR}/shading/brdf_prelude.glsl
  kBrdfGlslSource ${CMAKE_CURRENT_SOURCE_DIR}/shading/brdf.glsl)

crossray_library(crossray_scene scene)
target_link_libraries(crossray_scene PUBLIC crossray_shading PRIVATE yaml-cpp)
