cmake_minimum_required(VERSION 3.25)
project(crossray VERSION 0.1.0 LANGUAGES CXX)

# Release by default: references and benchmarks are made with optimized code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CROSSRAY_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(CROSSRAY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CROSSRAY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CROSSRAY_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(CROSSRAY_FUZZ "Build the libFuzzer targets (clang only)" OFF)

include(cmake/CrossrayWarnings.cmake)
include(cmake/CrossrayFuzz.cmake)
include(cmake/CrossrayDependencies.cmake)
# Install folders (bin, lib, include, share/doc/crossray): cmake/CrossrayInstall.cmake.
include(GNUInstallDirs)

add_subdirectory(src)
add_subdirectory(python)  # the Python module crossray (docs/python.md)

if(CROSSRAY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CROSSRAY_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# tests/fuzz: the libFuzzer targets (CROSSRAY_FUZZ=ON), else the replay of their regression
# corpus as "unit" tests (fuzz/replay/<target>).
if(CROSSRAY_FUZZ OR CROSSRAY_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
