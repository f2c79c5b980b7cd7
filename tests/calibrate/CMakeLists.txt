# snowride-calibrate on days written by snowride-testday (docs/calibrate.md): one setup
# writes two days and runs the pipeline over them; the tests share it (ctest fixture).
set(CAL_SH ${CMAKE_CURRENT_SOURCE_DIR}/cli_calibrate.sh)
foreach(t setup recovery truthset unident badinput)
  snowride_cli_test(calibrate_${t} COMMAND bash ${CAL_SH} ${t} TIMEOUT 300)
endforeach()
set_tests_properties(cli.calibrate_setup PROPERTIES FIXTURES_SETUP calibrate_days)
foreach(t recovery truthset unident badinput)
  set_tests_properties(cli.calibrate_${t} PROPERTIES FIXTURES_REQUIRED calibrate_days)
endforeach()
snowride_unit_test(calibrate_units test_calibrate_units.c LIBS snowride-calibrate)
snowride_fuzz_target(cal_param fuzz_param.c CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/param
                     LIBS snowride-calibrate)
