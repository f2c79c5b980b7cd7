# Vehicle model: the section 5.2 protocol against the seed's ADAMS figure
# (about 260 s per run; issue 6 target <= 25 ms, ratio 1e4) and the 130 m
# segment (simulated/wall >= 100); the stepper measurement behind the default.
add_executable(bench_sim_protocol ${CMAKE_CURRENT_SOURCE_DIR}/sim_protocol.c)
target_link_libraries(bench_sim_protocol PRIVATE snowride-sim-model)
add_executable(bench_sim_steppers ${CMAKE_CURRENT_SOURCE_DIR}/sim_steppers.c)
target_link_libraries(bench_sim_steppers PRIVATE snowride-sim-model)
# One calibration simulation (issue 14): CPU per simulation of the day's runs,
# and a dump of the simulated channels to compare two builds sample by sample.
add_executable(bench_sim_calrun ${CMAKE_CURRENT_SOURCE_DIR}/sim_calrun.c)
target_link_libraries(bench_sim_calrun PRIVATE snowride-calibrate)
