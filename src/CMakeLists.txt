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

crossray_library(crossray_accel accel)
target_link_libraries(crossray_accel PUBLIC crossray_geometry TBB::tbb PRIVATE embree)
