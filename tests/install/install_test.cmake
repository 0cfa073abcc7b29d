# `cmake --install` into a temporary prefix, then: the layout (docs/install.md) and nothing of
# the tests or benchmarks in it; the installed command (--version, a PNG trace that opens the
# installed display module, a raster render through the installed raster module); and a
# program outside the build (consumer/) built against the install, once through
# find_package(crossray) and once through pkg-config, rendering a scene through the library
# API bit for bit as the installed `crossray trace` does. The prefix is removed at the end.
#
#   cmake -DBUILD_DIR=... -DWORK_DIR=... -DGENERATOR=... -DCXX_COMPILER=...
#         [-DLAUNCHER=...] -DPKG_CONFIG=... -P install_test.cmake
foreach(_var BUILD_DIR WORK_DIR GENERATOR CXX_COMPILER PKG_CONFIG)
  if(NOT DEFINED ${_var})
    message(FATAL_ERROR "install_test.cmake needs -D${_var}=...")
  endif()
endforeach()
set(_prefix ${WORK_DIR}/prefix)
set(_scene ${CMAKE_CURRENT_LIST_DIR}/small_three_spheres.yaml)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# Fails the test with `what`, removing the temporary folder first.
function(fail what)
  file(REMOVE_RECURSE ${WORK_DIR})
  message(FATAL_ERROR "${what}")
endfunction()

# Runs the command after `what`, failing unless it exits 0; its stdout in `out_var` (stdout
# and stderr are printed on failure).
function(run what out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    fail("${what} failed (${_rc}):\n${ARGN}\n${_out}\n${_err}")
  endif()
  set(${out_var} "${_out}" PARENT_SCOPE)
  set(${out_var}_stderr "${_err}" PARENT_SCOPE)
endfunction()

run("cmake --install" _ ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${_prefix})

# The layout. bin/ holds the command alone and lib/crossray its modules alone: no test or
# benchmark binary is installed.
file(GLOB _bin RELATIVE ${_prefix}/bin ${_prefix}/bin/*)
if(NOT _bin STREQUAL "crossray")
  fail("bin/ holds '${_bin}', expected the crossray command alone")
endif()
file(GLOB _modules RELATIVE ${_prefix}/lib/crossray ${_prefix}/lib/crossray/*)
list(SORT _modules)
if(NOT _modules STREQUAL
   "crossray_display_module.so;crossray_oiio_module.so;crossray_raster_module.so")
  fail("lib/crossray holds '${_modules}', expected the three run-time modules")
endif()
file(GLOB_RECURSE _package RELATIVE ${_prefix} ${_prefix}/*/crossrayConfig.cmake)
if(NOT _package)
  fail("no crossrayConfig.cmake installed")
endif()
get_filename_component(_libdir ${_prefix}/${_package} DIRECTORY)
get_filename_component(_libdir ${_libdir}/../.. ABSOLUTE)
foreach(_file include/crossray/trace/render.hpp include/crossray/shading/brdf_terms.glsl
              include/crossray/version.hpp share/crossray/ocio/config.ocio
              share/crossray/ocio/luts/khronos_pbr_neutral_srgb.cube
              share/doc/crossray/README.md share/doc/crossray/install.md)
  if(NOT EXISTS ${_prefix}/${_file})
    fail("${_file} is not installed")
  endif()
endforeach()
foreach(_file libcrossray_trace.a libcrossray_version.a cmake/crossray/crossrayConfigVersion.cmake
              cmake/crossray/crossrayTargets.cmake pkgconfig/crossray.pc pkgconfig/crossray-raster.pc)
  if(NOT EXISTS ${_libdir}/${_file})
    fail("${_libdir}/${_file} is not installed")
  endif()
endforeach()
foreach(_dir cli raster_module oiio_module display_module)
  if(EXISTS ${_prefix}/include/crossray/${_dir})
    fail("include/crossray/${_dir} is installed: it is no library's")
  endif()
endforeach()

# The installed command, with its modules from the install (the loader's trace names each
# library it opens).
set(_crossray ${_prefix}/bin/crossray)
run("crossray --version" _version ${_crossray} --version)
if(NOT _version MATCHES "crossray 0\\.1\\.0")
  fail("crossray --version printed '${_version}'")
endif()
run("crossray trace to EXR" _ ${_crossray} trace ${_scene} -o ${WORK_DIR}/trace.exr)
foreach(_render "trace;png;display" "raster;exr;raster")
  list(GET _render 0 _command)
  list(GET _render 1 _format)
  list(GET _render 2 _module)
  run("crossray ${_command} to ${_format}" _rendered ${CMAKE_COMMAND} -E env LD_DEBUG=files
      ${_crossray} ${_command} ${_scene} -o ${WORK_DIR}/${_command}.${_format})
  string(FIND "${_rendered_stderr}" "file=${_prefix}/lib/crossray/crossray_${_module}_module.so [0]" _at)
  if(_at EQUAL -1)
    fail("crossray ${_command} did not open ${_prefix}/lib/crossray/crossray_${_module}_module.so")
  endif()
  if(NOT EXISTS ${WORK_DIR}/${_command}.${_format})
    fail("crossray ${_command} wrote no ${_command}.${_format}")
  endif()
endforeach()

# The outside program through find_package(crossray) (consumer/CMakeLists.txt) ...
set(_launcher)
if(LAUNCHER)
  set(_launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configuring the consumer" _ ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR}/consumer
    -B ${WORK_DIR}/consumer -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${_launcher} -DCMAKE_PREFIX_PATH=${_prefix})
run("building the consumer" _ ${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run("the consumer's render" _rendered ${WORK_DIR}/consumer/render_scene ${_scene}
    ${WORK_DIR}/trace.exr)
string(STRIP "${_rendered}" _rendered)
message(STATUS "find_package(crossray): ${_rendered}")
# The comparison can fail: the raster pipeline's image of the scene is not the tracer's.
execute_process(COMMAND ${WORK_DIR}/consumer/render_scene ${_scene} ${WORK_DIR}/raster.exr
                RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_VARIABLE _err)
if(NOT _rc EQUAL 1 OR NOT _err MATCHES "^pixel \\([0-9]+, [0-9]+\\) channel [0-3]: ")
  fail("the consumer against raster.exr exited ${_rc} (expected 1, a differing pixel): ${_err}")
endif()

# ... and through pkg-config, from the compiler's command line.
set(ENV{PKG_CONFIG_PATH} ${_libdir}/pkgconfig)
run("pkg-config" _flags ${PKG_CONFIG} --cflags --libs crossray)
string(STRIP "${_flags}" _flags)
separate_arguments(_flags UNIX_COMMAND "${_flags}")
set(_headers_found FALSE)
foreach(_flag IN LISTS _flags)
  if(_flag MATCHES "^-I(.*)")
    get_filename_component(_include ${CMAKE_MATCH_1} ABSOLUTE)
    if(_include STREQUAL "${_prefix}/include/crossray")
      set(_headers_found TRUE)
    endif()
  endif()
endforeach()
if(NOT _headers_found)
  fail("pkg-config --cflags crossray gave '${_flags}', without the installed headers")
endif()
run("compiling the consumer with pkg-config's flags" _ ${LAUNCHER} ${CXX_COMPILER} -std=c++20 -O2
    ${CMAKE_CURRENT_LIST_DIR}/consumer/render_scene.cpp -o ${WORK_DIR}/render_scene_pc ${_flags})
run("the pkg-config consumer's render" _rendered ${WORK_DIR}/render_scene_pc ${_scene}
    ${WORK_DIR}/trace.exr)
string(STRIP "${_rendered}" _rendered)
message(STATUS "pkg-config crossray: ${_rendered}")

file(REMOVE_RECURSE ${WORK_DIR})
