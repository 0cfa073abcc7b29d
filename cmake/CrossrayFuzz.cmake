# CROSSRAY_FUZZ=ON: every crossray target is instrumented for libFuzzer (coverage feedback)
# and built with AddressSanitizer + UndefinedBehaviorSanitizer, through crossray_options
# (cmake/CrossrayWarnings.cmake); tests/fuzz links its fuzz_* targets with libFuzzer's main
# (crossray_fuzz_target). Clang only: GCC has no libFuzzer. tests/fuzz/run-fuzzers runs them.
if(NOT CROSSRAY_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR
    "CROSSRAY_FUZZ=ON needs clang (libFuzzer), but the C++ compiler is "
    "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}. Configure a fresh build folder with "
    "CC=clang-14 CXX=clang++-14 (Debian packages clang-14 libclang-rt-14-dev, "
    "tools/install-deps).")
endif()

# -O1 after the build type's -O2 wins: fast enough to fuzz, stacks still readable.
target_compile_options(crossray_options INTERFACE
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -g -O1)
# Executables other than the fuzz targets (the crossray command) link the sanitizer runtimes
# only; the coverage hooks have no-op defaults there.
target_link_options(crossray_options INTERFACE -fsanitize=address,undefined)

# crossray_fuzz_target(<name> <source> <libraries>...): a libFuzzer executable.
function(crossray_fuzz_target name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()
