# Modal analyses (seed §4.3.3-4.3.4): the 2-DOF model, impulse FRFs, sine
# transmissibility, the linearised full model, and the CLI's bad inputs.
snowride_unit_test(modal_linear test_modal_linear.c LIBS snowride-sim-modal)
snowride_unit_test(modal_pb2_dynamics test_modal_pb2_dynamics.c LIBS snowride-sim-modal)
snowride_unit_test(modal_cli test_modal_cli.c LIBS snowride-sim-modal)
add_dependencies(test_modal_cli prog-sim)
snowride_unit_test(modal_full test_modal_full.c LIBS snowride-sim-modal)
snowride_fuzz_target(modal_args fuzz_modal_args.c CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus LIBS snowride-sim-modal)
snowride_cli_test(sim_stop_warnings COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_stop_warnings.sh)
