# The embedded test day and the pipeline (docs/pipeline.md).
snowride_unit_test(truth_directions test_truth_directions.c
                   LIBS snowride-fixtures snowride-validate)

# The main job end to end: a cli test (it runs every stage program; not a
# unit test, so the sanitizer pass does not repeat it).
add_executable(test_pipeline_testday test_pipeline_testday.c ../validate/chromium_check.c)
target_link_libraries(test_pipeline_testday PRIVATE snowride-testlib)
set_target_properties(test_pipeline_testday PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
foreach(p dispatch ingest reconstruct spectral sim validate pipeline testday)
  if(TARGET prog-${p})
    add_dependencies(test_pipeline_testday prog-${p})
  endif()
endforeach()
# Two pipeline runs, a damaged day and 13 report pages in Chromium: 3-4 min on
# a loaded 2-core machine (9 min seen with ~7 builds running), hence 1200 s.
snowride_cli_test(pipeline_testday COMMAND $<TARGET_FILE:test_pipeline_testday> TIMEOUT 1200)
snowride_unit_test(pipeline_engine test_pipeline_engine.c LIBS snowride-pipeline)
# The null test (issue 13): the truth vehicle replaying its own logged torque
# reproduces every truth pass over the validation window.
snowride_unit_test(null_truth test_null_truth.c LIBS snowride-fixtures snowride-sim-model)
snowride_cli_test(pipeline_vehicle COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/pipeline_vehicle.sh)
# pipeline --calibrate (issue 14 item 4): the calibrate unit, Sim_cal units and
# the report's link, on a one-pass day with one run and one parameter
snowride_cli_test(pipeline_calibrate COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/pipeline_calibrate.sh
                  TIMEOUT 300)
