# Calibration (issue 14 target: the whole default calibration of the embedded day,
# default parameter set and every run, <= 60 s wall on the 2-core machine): wall time,
# number of simulations and time per simulation, the ratio to the target.
add_executable(bench_calibrate_day ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_day.c)
target_link_libraries(bench_calibrate_day PRIVATE snowride-core)
target_compile_definitions(bench_calibrate_day PRIVATE SR_BENCH_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
