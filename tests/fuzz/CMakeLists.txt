# The fuzz targets (docs: tests/fuzz/run-fuzzers): each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput and links the layer it exercises.
#   CROSSRAY_FUZZ=ON (clang): libFuzzer executables fuzz_<name> (cmake/CrossrayFuzz.cmake).
#   otherwise: fuzz_<name>_replay, the same source with replay_main.cpp, replaying the
#   committed regressions/fuzz_<name>/ as the CTest test fuzz/replay/fuzz_<name> (label
#   "unit", so CI's sanitizer pass replays them too).
set(_fuzz_targets
  fuzz_scene_loader crossray_scene
  fuzz_gltf crossray_scene
  fuzz_mesh_files crossray_input
  fuzz_texture crossray_texture
  fuzz_image_reader crossray_image)

while(_fuzz_targets)
  list(POP_FRONT _fuzz_targets target library)
  if(CROSSRAY_FUZZ)
    crossray_fuzz_target(${target} ${target}.cpp ${library})
  else()
    add_executable(${target}_replay replay_main.cpp ${target}.cpp)
    target_link_libraries(${target}_replay PRIVATE ${library})
    add_test(NAME fuzz/replay/${target}
      COMMAND ${target}_replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    # The replay limits each input to 5 s itself; this only backs it up.
    set_tests_properties(fuzz/replay/${target} PROPERTIES LABELS unit TIMEOUT 300)
  endif()
endwhile()

# Images other than EXR are decoded by the run-time OIIO module (math/modules.hpp): the image
# fuzzers need it built beside them.
foreach(target fuzz_texture fuzz_image_reader)
  if(CROSSRAY_FUZZ)
    add_dependencies(${target} crossray_oiio_module)
  else()
    add_dependencies(${target}_replay crossray_oiio_module)
  endif()
endforeach()
