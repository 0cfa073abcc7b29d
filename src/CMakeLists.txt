# One static library per layer (src/<layer>/); each links exactly the layers its sources
# include, so the links below are the include graph (tests/architecture/check_layers.py
# checks it) and it points one way:
#   math -> geometry -> {input, accel}          shading (GLM only: the shared C++/GLSL source)
#   math -> frame (the frame both renderers fill)
#   input (every file crossray did not write) -> {texture, scene, export, image}
#   {geometry, input, shading, texture} -> scene -> {trace, raster} -> check
#   scene -> export (other renderers' formats) -> cli
#   {accel, frame, shading, texture} -> trace       {frame, shading} -> raster
#   {frame, input} -> image -> cli
# and two run-time modules (shared libraries opened when first needed: math/modules.hpp):
#   {check, raster} -> raster_module, which the cli opens for raster and check
#   {image, input} -> oiio_module, which input and image open for OIIO
#   image -> display_module, which image opens for OCIO and libpng
# Each library takes every .cpp in its folder, so adding a file needs no CMake edit.

# Position-independent code: the layers are linked into the command and into its run-time
# modules. Without semantic interposition GCC still inlines and binds calls as it does for an
# executable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
function(crossray_library name dir)
  file(GLOB_RECURSE _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_library(${name} STATIC ${_sources})
  crossray_installable(${name})
endfunction()
# What a layer library (and crossray_version) gives the programs that link it, in the build
# and from an install (cmake/CrossrayInstall.cmake): its headers by their layer/name.hpp paths,
# C++20, and crossray::<layer> as its name in the exported package. The warning flags stay
# in the build; -ffp-contract=off goes with the headers, so the inline maths a program compiles
# from them (and may link in place of the library's copy) is rounded as crossray's is.
function(crossray_installable name)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/crossray>)
  target_link_libraries(${name} PUBLIC $<BUILD_INTERFACE:crossray_options>)
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_compile_options(${name} INTERFACE $<INSTALL_INTERFACE:-ffp-contract=off>)
  string(REPLACE "crossray_" "" _export_name ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${_export_name})
  set_property(GLOBAL APPEND PROPERTY CROSSRAY_INSTALLED_LIBRARIES ${name})
endfunction()

crossray_library(crossray_math math)
target_link_libraries(crossray_math PUBLIC glm::glm)
# Where math/modules.cpp looks for the run-time modules last: this build's folder of them, so
# test and benchmark binaries elsewhere in the build tree find them.
target_compile_definitions(crossray_math PRIVATE
                           CROSSRAY_BUILD_MODULE_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# The frame both pipelines render into (frame/frame.hpp).
crossray_library(crossray_frame frame)
target_link_libraries(crossray_frame PUBLIC crossray_math)

crossray_library(crossray_geometry geometry)
target_link_libraries(crossray_geometry PUBLIC crossray_math)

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
# Untrusted input: the one layer that reads files crossray did not write (see the top). It
# reads OpenEXR files through OpenEXR; its OIIO readers are in crossray_oiio_module (below).
crossray_library(crossray_input input)
target_link_libraries(crossray_input PUBLIC crossray_geometry PRIVATE OpenEXR::OpenEXR)

# Textures: decoding (through input), the MIP chains and cube maps both pipelines sample.
crossray_library(crossray_texture texture)
target_link_libraries(crossray_texture PUBLIC crossray_math crossray_input)

crossray_library(crossray_accel accel)
# Embree brings its own TBB; the accelerator itself uses none.
target_link_libraries(crossray_accel PUBLIC crossray_geometry PRIVATE embree)

crossray_library(crossray_shading shading)
target_link_libraries(crossray_shading PUBLIC glm::glm)
# The shared shading source's GLSL text for the raster path (shading/brdf_glsl_source.hpp).
include(${PROJECT_SOURCE_DIR}/cmake/CrossrayEmbedText.cmake)
crossray_embed_text(crossray_shading crossray
  ${CMAKE_CURRENT_BINARY_DIR}/generated/brdf_glsl_source.cpp
  kBrdfGlslPrelude ${CMAKE_CURRENT_SOURCE_DIR}/shading/brdf_prelude.glsl
  kBrdfGlslTerms ${CMAKE_CURRENT_SOURCE_DIR}/shading/brdf_terms.glsl
  kBrdfGlslLights ${CMAKE_CURRENT_SOURCE_DIR}/shading/lights.glsl
  kBrdfGlslMaterials ${CMAKE_CURRENT_SOURCE_DIR}/shading/materials.glsl
  kBrdfGlslShadingEquation ${CMAKE_CURRENT_SOURCE_DIR}/shading/shading_equation.glsl)

crossray_library(crossray_scene scene)
# tinygltf is used header-only (scene/gltf_tinygltf.cpp compiles it without its image
# decoder): Debian's libtinygltf.so is built with stb_image and is not linked.
find_package(nlohmann_json 3 CONFIG REQUIRED)
target_link_libraries(crossray_scene PUBLIC crossray_geometry crossray_shading crossray_texture
                      PRIVATE crossray_input yaml-cpp nlohmann_json::nlohmann_json)

crossray_library(crossray_trace trace)
target_link_libraries(crossray_trace PUBLIC crossray_frame crossray_scene crossray_accel crossray_shading
                      crossray_texture TBB::tbb)

crossray_library(crossray_raster raster)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET osmesa)
target_link_libraries(crossray_raster PUBLIC crossray_frame crossray_scene crossray_shading PRIVATE PkgConfig::OSMesa)

# crossray check's cross-validation of the two pipelines (check/check_scene.hpp).
crossray_library(crossray_check check)
target_link_libraries(crossray_check PUBLIC crossray_frame crossray_scene crossray_texture crossray_trace
                      crossray_raster)

# crossray export: scenes in other renderers' formats (export/export.hpp).
crossray_library(crossray_export export)
target_link_libraries(crossray_export PUBLIC crossray_scene
                      PRIVATE crossray_input nlohmann_json::nlohmann_json)

# Version and git commit, recorded in every image's metadata.
set(_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in ${_generated}/version.cpp @ONLY)
add_custom_target(crossray_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${_generated}/git_commit.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${_generated}/git_commit.cpp
  COMMENT "Recording the git commit")
add_library(crossray_version STATIC ${_generated}/version.cpp ${_generated}/git_commit.cpp)
add_dependencies(crossray_version crossray_git_commit)
crossray_installable(crossray_version)

crossray_library(crossray_image image)
# image reads files through input (the one pre-check and OIIO read of untrusted images),
# writes EXR through OpenEXR, and hashes files with OpenSSL's SHA-256. OCIO and the PNG writer
# are in crossray_display_module, OIIO's JPEG writer in crossray_oiio_module (below).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(crossray_image PUBLIC crossray_frame PRIVATE crossray_input crossray_version OpenSSL::Crypto
                      OpenEXR::OpenEXR nlohmann_json::nlohmann_json)
# The shipped OCIO config is compiled in (a binary then needs no file beside it; $OCIO still
# overrides it).
crossray_embed_text(crossray_image crossray
  ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_ocio_config.cpp
  kShippedOcioConfig ${PROJECT_SOURCE_DIR}/ocio/config.ocio)

# The crossray command.
file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(crossray ${_cli_sources})
# report entries (cli/report_command.cpp) and check --json; found above for crossray_scene
target_link_libraries(crossray PRIVATE crossray_accel crossray_export crossray_image crossray_input
                      crossray_scene crossray_trace crossray_version
                      nlohmann_json::nlohmann_json)

# A run-time module (math/modules.hpp): a shared library built from src/<dir>/ into the
# command's folder, which the command opens when it needs it. It keeps its copies of the
# static layers to itself (--exclude-libs) and exports only its entry; the command depends on
# it (add_dependencies, which check_layers.py reads as a run-time link).
function(crossray_module name dir)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_library(${name} MODULE ${_sources})
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
                        ${CMAKE_CURRENT_BINARY_DIR})
  set_target_properties(${name} PROPERTIES CXX_VISIBILITY_PRESET hidden)
  target_link_options(${name} PRIVATE -Wl,--exclude-libs,ALL)
  # Every symbol resolved at link time, except under clang's sanitizers (the fuzz build): their
  # runtime is linked into executables only, and the module binds to the executable's copy
  # when it is opened.
  if(NOT CROSSRAY_FUZZ)
    target_link_options(${name} PRIVATE -Wl,--no-undefined)
  endif()
  target_link_libraries(${name} PRIVATE crossray_options)
endfunction()

# The raster pipeline and check: OSMesa loads LLVM, which only raster and check need.
crossray_module(crossray_raster_module raster_module)
target_link_libraries(crossray_raster_module PRIVATE crossray_check crossray_raster)
add_dependencies(crossray crossray_raster_module)

# OpenImageIO (which loads some 260 libraries): input's readers of formats other than
# crossray's own EXR, image's JPEG writer.
crossray_module(crossray_oiio_module oiio_module)
target_link_libraries(crossray_oiio_module PRIVATE crossray_image crossray_input
                      OpenImageIO::OpenImageIO)
add_dependencies(crossray crossray_oiio_module)

# OpenColorIO and libpng (a dozen libraries): image's display transforms and PNG writer, so a
# PNG render never loads OIIO.
find_package(PNG REQUIRED)
crossray_module(crossray_display_module display_module)
target_link_libraries(crossray_display_module PRIVATE crossray_image OpenColorIO::OpenColorIO
                      PNG::PNG)
add_dependencies(crossray crossray_display_module)
# The LUT files of the shipped OCIO config, compiled in beside it (display_module/ocio_luts.cpp).
crossray_embed_text(crossray_display_module crossray
  ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_ocio_luts.cpp
  kShippedPbrNeutralLut ${PROJECT_SOURCE_DIR}/ocio/luts/khronos_pbr_neutral_srgb.cube)

# cmake --install: the command, its modules, the libraries as a CMake and pkg-config package.
include(${PROJECT_SOURCE_DIR}/cmake/CrossrayInstall.cmake)
