# `cmake --install`: the crossray command and its run-time modules, the shipped OCIO config,
# the docs, and the layer libraries with their headers as a CMake package
# (find_package(crossray): crossray::<layer>) and pkg-config files (docs/install.md).
# Included at the end of src/CMakeLists.txt, where every target it names is defined.
include(CMakePackageConfigHelpers)

set(_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/crossray)
# The command finds its modules in <its folder>/../lib/crossray (math/modules.cpp), whatever
# CMAKE_INSTALL_LIBDIR is (lib/x86_64-linux-gnu for /usr on Debian).
install(TARGETS crossray RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS crossray_raster_module crossray_oiio_module crossray_display_module
        LIBRARY DESTINATION lib/crossray)

# The layers (crossray_library and crossray_version in src/CMakeLists.txt) and their headers,
# layer/name.hpp under include/crossray as in src/ (shading's .glsl files are C++ headers too).
# The command's and the modules' own headers are not a library's.
get_property(_libraries GLOBAL PROPERTY CROSSRAY_INSTALLED_LIBRARIES)
install(TARGETS ${_libraries} EXPORT crossrayTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/crossray
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.glsl"
        PATTERN cli EXCLUDE PATTERN "*_module" EXCLUDE)
install(EXPORT crossrayTargets NAMESPACE crossray:: DESTINATION ${_package_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/crossrayConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/crossrayConfig.cmake
                              INSTALL_DESTINATION ${_package_dir})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/crossrayConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/crossrayConfig.cmake
              ${PROJECT_BINARY_DIR}/crossrayConfigVersion.cmake DESTINATION ${_package_dir})

# pkg-config: crossray (every layer but raster and check) and crossray-raster (those two, which
# bring OSMesa and LLVM). The prefix is found from the .pc file's own folder, so an install
# moved or made with `cmake --install --prefix` still resolves.
file(RELATIVE_PATH _pc_to_prefix /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
foreach(_pc crossray crossray-raster)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/${_pc}.pc.in ${PROJECT_BINARY_DIR}/${_pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${_pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()

# OCIO's config for other tools ($OCIO); the command has it compiled in (image/display.hpp).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/ocio/ DESTINATION ${CMAKE_INSTALL_DATADIR}/crossray/ocio)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
