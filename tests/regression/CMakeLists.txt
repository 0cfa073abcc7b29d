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
