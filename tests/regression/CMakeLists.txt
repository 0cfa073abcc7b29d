# The EXR regression suite (docs/references.md): for every scene and pipeline one test
# regression/<scene>/<pipeline> that renders at the reference settings and compares with
# reference/<scene>-<pipeline>.exr (or a tagged alternate) through tools/regression-test.
# Label "regression" (not "unit"): CI runs these in the Release pass only, not under the
# sanitizers. A failing test leaves render.exr, diff.exr and diff.png in
# <build>/regression/<scene>/<pipeline>/ and prints their paths.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

file(GLOB _scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.yaml)
foreach(scene_file IN LISTS _scenes)
  get_filename_component(scene ${scene_file} NAME_WE)
  foreach(pipeline trace raster)
    add_test(NAME regression/${scene}/${pipeline}
      COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/regression-test
        --crossray $<TARGET_FILE:crossray> --scene ${scene} --pipeline ${pipeline}
        --out-dir ${PROJECT_BINARY_DIR}/regression/${scene}/${pipeline})
    set_tests_properties(regression/${scene}/${pipeline} PROPERTIES LABELS regression
      FIXTURES_REQUIRED regression_report)
  endforeach()
  # Cross-validation (docs/comparison.md): both stages of `crossray check`, at 160 x 120 (the
  # size the reference settings use) so the whole set stays within a few seconds.
  add_test(NAME check/${scene}
    COMMAND $<TARGET_FILE:crossray> check scenes/${scene}.yaml --width 160 --height 120
      -o ${PROJECT_BINARY_DIR}/check/${scene}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(check/${scene} PROPERTIES LABELS regression)
endforeach()

# Machine dependence (docs/references.md): the regression suite again as other CPUs would run
# it, one test portability/<config>/<scene>/<pipeline> per configuration of
# tools/refs_settings.py (every Embree ISA, glibc's SSE2 libm, both at once) and pipeline it
# can change. Each render must record the configuration in its metadata; a configuration this
# CPU cannot run (an ISA it lacks) is skipped. Label "portability" (.ci/run runs it).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import refs_settings; [print(n + ' ' + ','.join(c['pipelines'])) for n, c in refs_settings.portability_configs().items()]"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tools
  OUTPUT_VARIABLE _configs OUTPUT_STRIP_TRAILING_WHITESPACE
  COMMAND_ERROR_IS_FATAL ANY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/refs_settings.py)
string(REPLACE "\n" ";" _configs "${_configs}")
foreach(line IN LISTS _configs)
  string(REPLACE " " ";" line "${line}")
  list(GET line 0 config)
  list(GET line 1 pipelines)
  string(REPLACE "," ";" pipelines "${pipelines}")
  foreach(scene_file IN LISTS _scenes)
    get_filename_component(scene ${scene_file} NAME_WE)
    foreach(pipeline IN LISTS pipelines)
      set(name portability/${config}/${scene}/${pipeline})
      add_test(NAME ${name}
        COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/regression-test
          --crossray $<TARGET_FILE:crossray> --scene ${scene} --pipeline ${pipeline}
          --config ${config} --out-dir ${PROJECT_BINARY_DIR}/${name})
      set_tests_properties(${name} PROPERTIES LABELS portability SKIP_RETURN_CODE 77)
    endforeach()
  endforeach()
endforeach()

# Negative controls (docs/references.md): deliberate small changes that the regression
# comparison must fail (a light 1 % brighter, a normal map's sign flipped, the camera moved by
# 1e-4), so the thresholds above can never grow loose enough to let a real change through.
add_test(NAME regression/tools/negative_controls
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_negative_controls.py
    $<TARGET_FILE:crossray> ${PROJECT_BINARY_DIR}/test-output/regression/negative_controls)
set_tests_properties(regression/tools/negative_controls PROPERTIES LABELS "regression;portability")

# The regression run's HTML page (docs/references.md, "The report"): a fixture cleanup, so
# CTest runs it after the regression tests it runs, failing or not, and it gathers every
# report-entry.json they left into <build>/regression/report.html.
add_test(NAME regression/report
  COMMAND $<TARGET_FILE:crossray> report ${PROJECT_BINARY_DIR}/regression
    -o ${PROJECT_BINARY_DIR}/regression/report.html)
set_tests_properties(regression/report PROPERTIES LABELS regression FIXTURES_CLEANUP regression_report)

# The tools themselves: tools/refs leaves an existing reference alone without --update, and
# tools/regression-test fails with its artefacts on a wrong reference and accepts a tagged
# alternate. Each works in its own scratch folder under the build tree.
# The committed test textures and glTF model are what tools/make-assets makes, byte for byte.
add_test(NAME regression/tools/make_assets
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/make-assets --check)
set_tests_properties(regression/tools/make_assets PROPERTIES LABELS regression)

# report_page opens the report pages in headless Chromium.
foreach(script refs_untouched regression_tool report_page)
  add_test(NAME regression/tools/${script}
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_${script}.py
      $<TARGET_FILE:crossray> ${PROJECT_BINARY_DIR}/test-output/regression/${script})
  set_tests_properties(regression/tools/${script} PROPERTIES LABELS regression)
endforeach()
# Without Chromium the report page test is skipped (a failure where CI=true).
set_tests_properties(regression/tools/report_page PROPERTIES SKIP_RETURN_CODE 77)
