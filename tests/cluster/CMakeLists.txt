# Scale-out on Slurm (issue 19): job-array folders written by core/jobarray.c,
# run on a real one-node cluster that the test starts and stops itself
# (slurm_local.sh; skipped with the reason only when the daemons cannot start).
add_executable(jobplan_tool jobplan_tool.c)
target_link_libraries(jobplan_tool PRIVATE snowride-core)
set_target_properties(jobplan_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
snowride_cli_test(slurm_jobarray COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_jobarray.sh TIMEOUT 300)
snowride_cli_test(slurm_pipeline COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_pipeline.sh TIMEOUT 900)
snowride_cli_test(slurm_doe COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_doe.sh TIMEOUT 900)
# The calibration's day: the calibrate tests' fixture (its own day otherwise).
snowride_cli_test(slurm_calibrate COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_calibrate.sh TIMEOUT 600)
set_tests_properties(cli.slurm_calibrate PROPERTIES FIXTURES_REQUIRED calibrate_days)
set_property(TEST cli.slurm_calibrate APPEND PROPERTY ENVIRONMENT
             "CAL_DAY_OUT=${CMAKE_BINARY_DIR}/tests/calibrate_work/outA")
snowride_fuzz_target(cal_memo fuzz_cal_memo.c CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/cal_memo
                     LIBS snowride-calibrate)
