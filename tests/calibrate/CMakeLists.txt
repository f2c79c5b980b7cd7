# snowride-calibrate on days written by snowride-testday (docs/calibrate.md): one setup
# writes two days and runs the pipeline over them; the tests share it (ctest fixture).
set(CAL_SH ${CMAKE_CURRENT_SOURCE_DIR}/cli_calibrate.sh)
foreach(t setup recovery truthset unident badinput)
  snowride_cli_test(calibrate_${t} COMMAND bash ${CAL_SH} ${t} TIMEOUT 300)
endforeach()
# slow: the embedded three-pass day (12 runs) made and rebuilt, then its whole default
# calibration (11 parameters; about 85 s of CPU, 1524 simulations) and the ratios: 2-4 min on the loaded
# 2-core machine
snowride_cli_test(calibrate_whole COMMAND bash ${CAL_SH} whole TIMEOUT 600)
set_tests_properties(cli.calibrate_whole PROPERTIES FIXTURES_REQUIRED calibrate_days)
set_tests_properties(cli.calibrate_setup PROPERTIES FIXTURES_SETUP calibrate_days)
foreach(t recovery truthset unident badinput)
  set_tests_properties(cli.calibrate_${t} PROPERTIES FIXTURES_REQUIRED calibrate_days)
endforeach()
snowride_unit_test(calibrate_units test_calibrate_units.c LIBS snowride-calibrate)
snowride_fuzz_target(cal_param fuzz_param.c CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/param
                     LIBS snowride-calibrate)
# Table 4.3 ratios of the calibrated vehicle against the truth's own (after recovery)
add_executable(test_calibrate_ratios test_calibrate_ratios.c cal_truth.c)
target_link_libraries(test_calibrate_ratios PRIVATE snowride-testlib snowride-calibrate)
set_target_properties(test_calibrate_ratios PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
snowride_cli_test(calibrate_ratios COMMAND $<TARGET_FILE:test_calibrate_ratios>
                  ${CMAKE_BINARY_DIR}/tests/calibrate_work TIMEOUT 300)
set_tests_properties(cli.calibrate_ratios PROPERTIES FIXTURES_REQUIRED calibrate_days
                     DEPENDS cli.calibrate_recovery)
# a diagnostic (not a test): the Gauss-Newton step from the truth split by group and run
add_executable(probe_calibrate probe_calibrate.c cal_truth.c)
target_link_libraries(probe_calibrate PRIVATE snowride-calibrate)
set_target_properties(probe_calibrate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
