# Compiler flags every crossray target gets through the crossray_options interface target.
add_library(crossray_options INTERFACE)
target_compile_options(crossray_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # Portable floating point: no fused multiply-add contraction, so references made on one
  # machine match another (no -march=native in the default build either).
  -ffp-contract=off)
if(CROSSRAY_WERROR)
  target_compile_options(crossray_options INTERFACE -Werror)
endif()
if(CROSSRAY_SANITIZE)
  target_compile_options(crossray_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(crossray_options INTERFACE -fsanitize=address,undefined)
endif()
# The sanitizer runtime's default options, in every executable of a sanitized build (the
# command, the tests, the fuzz targets): cmake/sanitizer_defaults.cpp says which and why.
if(CROSSRAY_SANITIZE OR CROSSRAY_FUZZ)
  target_sources(crossray_options INTERFACE
    $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:${CMAKE_CURRENT_LIST_DIR}/sanitizer_defaults.cpp>)
endif()
