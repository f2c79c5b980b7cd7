# Design of experiments (seed chapter 5): designs, fits, responses, the CLI.
snowride_unit_test(doe_design test_doe_design.c LIBS snowride-sim-doe)
snowride_unit_test(doe_fit test_doe_fit.c LIBS snowride-sim-doe)
snowride_unit_test(doe_response test_doe_response.c LIBS snowride-sim-doe)
snowride_unit_test(doe_study test_doe_study.c LIBS snowride-sim-doe)
snowride_cli_test(doe_bad_inputs COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/doe_cli_bad.sh)
snowride_cli_test(doe_bad_factors COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/doe_cli_bad.sh vehicle)
snowride_cli_test(doe_screening COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/doe_cli_screening.sh TIMEOUT 1200)
snowride_cli_test(doe_jobs COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/doe_cli_jobs.sh TIMEOUT 600)
snowride_unit_test(doe_descent test_doe_descent.c LIBS snowride-sim-doe)
snowride_fuzz_target(doe_design_csv fuzz_doe_design_csv.c
                     CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/design_csv LIBS snowride-sim-doe)
