# Every tests/<layer>/test_*.cpp is one GoogleTest executable linked against crossray_<layer>,
# and each of its TESTs is one CTest test named <layer>/<Suite>.<Test> (discovered when ctest
# runs), labelled "unit" (CI runs the "unit" label again under the sanitizers).
include(GoogleTest)
# Imported targets are local to the folder that finds them.
find_package(nlohmann_json 3 CONFIG REQUIRED)

# The external test corpora (README, "Test data"; tests/test_data.hpp): the environment
# variable CROSSRAY_TEST_DATA overrides this default when the tests run. Tests that need a
# missing corpus are skipped with a line naming the setting (CTest reports them as skipped),
# or fail when CROSSRAY_REQUIRE_TEST_DATA=1 (as in CI).
get_filename_component(_default_test_data "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(CROSSRAY_TEST_DATA "${_default_test_data}" CACHE PATH
    "The external test-data folder (glTF validator files, corrupt images, OpenEXR test images)")

file(GLOB _layers LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(layer IN LISTS _layers)
  # tests/cli runs the crossray executable and reads what it writes back with the image layer
  # (and with OpenEXR, for the header attributes the image layer does not report).
  if(layer STREQUAL "cli")
    set(_link crossray_image crossray_scene OpenEXR::OpenEXR)
  elseif(layer STREQUAL "raster")
    # The raster tests compare with the ray tracer and read the EXRs back.
    set(_link crossray_raster crossray_trace crossray_image)
  elseif(layer STREQUAL "accel")
    # The accelerator tests trace from several threads with TBB, as the tracer does.
    set(_link crossray_accel TBB::tbb)
  elseif(layer STREQUAL "texture" OR layer STREQUAL "image")
    # The texture and image tests write fixture images (TIFF, BMP, TGA ...) with OIIO.
    set(_link crossray_${layer} OpenImageIO::OpenImageIO)
  elseif(TARGET crossray_${layer})
    set(_link crossray_${layer})
  else()
    continue()
  endif()
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${layer})
    continue()
  endif()
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/test_*.cpp)
  foreach(source IN LISTS _tests)
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    # nlohmann-json reads the JSON the CLI writes and the glTF validator's reports.
    target_link_libraries(${name} PRIVATE ${_link} GTest::gtest_main nlohmann_json::nlohmann_json)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE
      CROSSRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      CROSSRAY_TEST_DATA_DEFAULT="${CROSSRAY_TEST_DATA}"
      CROSSRAY_BINARY_DIR="${PROJECT_BINARY_DIR}"
      CROSSRAY_EXECUTABLE="$<TARGET_FILE:crossray>")
    if(layer STREQUAL "cli")
      add_dependencies(${name} crossray)
    endif()
    # One label only: CMake 3.25's gtest_discover_tests cannot pass a list of labels.
    # The layer is the test-name prefix instead (ctest -R '^shading/').
    gtest_discover_tests(${name}
      DISCOVERY_MODE PRE_TEST
      TEST_PREFIX "${layer}/"
      PROPERTIES LABELS unit SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  endforeach()
endforeach()

# OpenEXR answers a few damaged headers (e.g. a 16777216-pixel-wide data window) by attempting a
# huge allocation and throwing std::bad_alloc, which readImage turns into an InputError; under
# AddressSanitizer the image reader's tests need that allocation to fail as it does without it,
# not to abort (the sanitizer defaults: cmake/sanitizer_defaults.cpp).
target_compile_definitions(test_image_reader PRIVATE
                           CROSSRAY_EXTRA_ASAN_OPTIONS=":allocator_may_return_null=1")

# The layer links in src/CMakeLists.txt against the includes (docs/architecture.md).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture/layers
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture/layers PROPERTIES LABELS unit)
# Every C++ source in the style of .clang-format (clang-format-14, tools/install-deps).
find_program(CROSSRAY_CLANG_FORMAT NAMES clang-format-14)
if(CROSSRAY_CLANG_FORMAT)
  add_test(NAME architecture/format
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_format.sh ${PROJECT_SOURCE_DIR}
                   ${CROSSRAY_CLANG_FORMAT})
  set_tests_properties(architecture/format PROPERTIES LABELS unit)
else()
  message(STATUS "clang-format-14 not found (tools/install-deps installs it): no architecture/format test")
endif()

# The shipped OCIO config's LUT is what tools/make-ocio-luts writes from the tone mapper's formula.
add_test(NAME image/ocio_luts_reproducible
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/make-ocio-luts --check)
set_tests_properties(image/ocio_luts_reproducible PROPERTIES LABELS unit)

# The EXR regression suite against reference/ (label "regression"; docs/references.md).
add_subdirectory(regression)

# Where tools/install-peers put the peers that are not Debian packages (tools/quickstart passes
# the build folder's peers/ to it).
set(CROSSRAY_PEERS_DIR ${CMAKE_BINARY_DIR}/peers CACHE PATH
    "folder of the Mitsuba 3 virtual environment and the glTF validator (tools/install-peers)")

# The POV-Ray benchmark's two scene files cover the same pixels (bench/peers/): its coverage
# check at a small size (label "peers": tools/quickstart test installs the peers through
# tools/install-peers; skipped without POV-Ray).
add_test(NAME peers/analytic_coverage
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/bench/peers/analytic_vs_povray.py
                 --crossray $<TARGET_FILE:crossray> --coverage-only --width 320 --height 240)
set_tests_properties(peers/analytic_coverage PROPERTIES LABELS peers SKIP_RETURN_CODE 77)

# POV-Ray 3.7 against crossray (label "peers", tests/peers/; docs/export.md, "Checking against
# the peers"): the geometry of every scene (ids and depth), the direct lighting of a scene both
# model alike, and --strict refusing what POV-Ray only approximates.
add_test(NAME peers/povray_geometry
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/peers/povray_geometry.py
                 --crossray $<TARGET_FILE:crossray>)
set_tests_properties(peers/povray_geometry PROPERTIES LABELS peers SKIP_RETURN_CODE 77)
add_test(NAME peers/povray_direct
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/peers/povray_direct.py
                 --crossray $<TARGET_FILE:crossray>)
set_tests_properties(peers/povray_direct PROPERTIES LABELS peers SKIP_RETURN_CODE 77)

# crossray against Mitsuba 3 (tests/peers/, label "peers"; Mitsuba runs in the virtual
# environment tools/install-peers makes under CROSSRAY_PEERS_DIR, skipped without it).
add_test(NAME peers/mitsuba_geometry
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/peers/mitsuba_geometry.py
                 --crossray $<TARGET_FILE:crossray>)
add_test(NAME peers/mitsuba_direct
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/peers/mitsuba_direct.py
                 --crossray $<TARGET_FILE:crossray>)
set_tests_properties(peers/mitsuba_geometry peers/mitsuba_direct
                     PROPERTIES LABELS peers SKIP_RETURN_CODE 77
                     ENVIRONMENT CROSSRAY_PEERS_DIR=${CROSSRAY_PEERS_DIR})

# glTF exports: every scene's .gltf and .glb pass the Khronos validator (skipped without it),
# and exports re-imported into crossray render as their scenes (docs/export.md).
add_test(NAME peers/gltf_validator
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/peers/gltf_exports.sh $<TARGET_FILE:crossray>
                 ${CROSSRAY_PEERS_DIR} ${PROJECT_SOURCE_DIR}/scenes
                 ${CMAKE_BINARY_DIR}/test-output/peers/gltf_exports)
set_tests_properties(peers/gltf_validator PROPERTIES LABELS peers SKIP_RETURN_CODE 77)
add_test(NAME peers/gltf_reimport
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/peers/gltf_reimport.sh $<TARGET_FILE:crossray>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-output/peers/gltf_reimport)
set_tests_properties(peers/gltf_reimport PROPERTIES LABELS peers)

# tools/compare-peer writes its report page with each peer (label "peers", skipped without one).
add_test(NAME peers/compare_peer
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/peers/compare_peer.py
                 --crossray $<TARGET_FILE:crossray>
                 --output-dir ${CMAKE_BINARY_DIR}/test-output/peers/compare_peer)
set_tests_properties(peers/compare_peer PROPERTIES LABELS peers SKIP_RETURN_CODE 77
                     ENVIRONMENT CROSSRAY_PEERS_DIR=${CROSSRAY_PEERS_DIR})

# crossray merge against full renders of several scenes (label "farm"; docs/farm.md, "Merging
# tiles"): one GoogleTest executable, outside the unit glob, run as one CTest test.
add_executable(merge_farm_test ${CMAKE_CURRENT_SOURCE_DIR}/merge/merge_farm_test.cpp)
target_link_libraries(merge_farm_test PRIVATE crossray_image OpenEXR::OpenEXR GTest::gtest_main)
target_include_directories(merge_farm_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(merge_farm_test PRIVATE
  CROSSRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CROSSRAY_BINARY_DIR="${PROJECT_BINARY_DIR}"
  CROSSRAY_EXECUTABLE="$<TARGET_FILE:crossray>")
add_dependencies(merge_farm_test crossray)
add_test(NAME farm/merge COMMAND merge_farm_test)
set_tests_properties(farm/merge PROPERTIES LABELS farm)
# crossray farm on a one-node Slurm cluster the test starts and stops itself (label "farm":
# tools/quickstart test installs Slurm and MUNGE through tools/install-farm; skipped when not
# root or without them, except with CI=true). docs/farm.md.
add_test(NAME farm/slurm_cluster
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/farm/test_farm.sh $<TARGET_FILE:crossray>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test-output/farm/slurm_cluster)
set_tests_properties(farm/slurm_cluster PROPERTIES LABELS farm SKIP_RETURN_CODE 77 TIMEOUT 600)

# The Python module under pytest (label "python"; docs/python.md): one CTest test per
# tests/python/test_*.py, run with the interpreter the module is built for (python/). Skipped
# (exit 77) without pybind11, NumPy or pytest, except with CI=true.
file(GLOB _python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
set(_python_module_dir "")
if(TARGET crossray_python)
  set(_python_module_dir $<TARGET_FILE_DIR:crossray_python>)
endif()
foreach(source IN LISTS _python_tests)
  get_filename_component(name ${source} NAME_WE)
  add_test(NAME python/${name}
           COMMAND ${CROSSRAY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.py
                   --module-dir=${_python_module_dir} ${source})
  set_tests_properties(python/${name} PROPERTIES LABELS python SKIP_RETURN_CODE 77
    ENVIRONMENT "CROSSRAY_EXECUTABLE=$<TARGET_FILE:crossray>;CROSSRAY_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
# cmake --install into a temporary prefix, the installed command, and a program outside the
# build linked against the install through find_package(crossray) and pkg-config (label
# "install", tests/install/install_test.cmake; docs/install.md).
find_program(CROSSRAY_PKG_CONFIG NAMES pkg-config REQUIRED)
add_test(NAME install/package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/test-output/install/package
                 -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DPKG_CONFIG=${CROSSRAY_PKG_CONFIG}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install/package PROPERTIES LABELS install TIMEOUT 300)
