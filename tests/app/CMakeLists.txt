symgrasp_test(test_cli SOURCES test_cli.cpp LIBS symgrasp::results symgrasp::app)
target_compile_definitions(test_cli PRIVATE SYMGRASP_BENCH_EXE="$<TARGET_FILE:bench>")
add_dependencies(test_cli bench)

# Every benchmarks/ci-*.yaml runs end to end and is checked against results/baseline/<name>.json.
file(GLOB ci_configs CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/benchmarks/ci-*.yaml")
foreach(config ${ci_configs})
  get_filename_component(name ${config} NAME_WE)
  add_test(NAME regression.${name}
           COMMAND ${CMAKE_COMMAND} -E env SYMGRASP_MESHES=${SYMGRASP_SHARED_MESHES}
                   bash ${PROJECT_SOURCE_DIR}/tests/app/run_ci_config.sh $<TARGET_FILE:bench> ${config}
                   ${PROJECT_SOURCE_DIR}/results/baseline/${name}.json ${CMAKE_BINARY_DIR}/ci-results/${name})
  set_tests_properties(regression.${name} PROPERTIES TIMEOUT 900)
endforeach()

# The HTML page of a CI run in headless Chromium: no console errors, every image loads,
# tables present. Runs after regression.ci-table2 has written its page; skipped (77) without Chromium.
if(TEST regression.ci-table2)
  add_test(NAME report.ci-table2-page
           COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/report/check_page.py ${CMAKE_BINARY_DIR}/ci-results/ci-table2/index.html)
  set_tests_properties(regression.ci-table2 PROPERTIES FIXTURES_SETUP ci_table2_page)
  set_tests_properties(report.ci-table2-page PROPERTIES FIXTURES_REQUIRED ci_table2_page SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
