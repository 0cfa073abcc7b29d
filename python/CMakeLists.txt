# The Python module `crossray` (docs/python.md): a consumer of the layers, as the command is.
# It links the layers the command links for trace, diff and the loaders, and opens the raster
# pipeline's run-time module as the command does (math/modules.hpp), so OSMesa and LLVM are
# loaded only by raster().
#
# Built for Debian's python3 (whose python3-numpy and python3-pytest tools/install-deps
# installs), not for whichever python3 comes first in PATH.
set(CROSSRAY_PYTHON /usr/bin/python3 CACHE FILEPATH
    "the Python interpreter the crossray module is built for and its tests run with")
set(Python_EXECUTABLE ${CROSSRAY_PYTHON})
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found (tools/install-deps installs pybind11-dev): no Python module")
  return()
endif()

# NO_EXTRAS: no link-time optimisation, as the layers it links are built without it.
pybind11_add_module(crossray_python MODULE NO_EXTRAS ${CMAKE_CURRENT_SOURCE_DIR}/crossray_module.cpp)
set_target_properties(crossray_python PROPERTIES OUTPUT_NAME crossray
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Its copies of the static layers stay its own, as in the run-time modules.
target_link_options(crossray_python PRIVATE -Wl,--exclude-libs,ALL)
target_link_libraries(crossray_python PRIVATE crossray_options crossray_accel crossray_image
                      crossray_scene crossray_trace)
# raster() opens the raster module; read_image() and compare() open the OIIO module for
# files other than EXR.
add_dependencies(crossray_python crossray_raster_module crossray_oiio_module)
# `cmake --install` puts it where Debian's python3 looks for modules under the prefix:
# <prefix>/lib/python3.X/dist-packages, on its path for /usr/local (the default) and /usr.
install(TARGETS crossray_python LIBRARY
        DESTINATION lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
