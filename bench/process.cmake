# Process start (issue 12): `snowride-sim --version` and the §5.2 protocol as
# a whole `snowride-sim run` process, beside the in-process run.
add_executable(bench_process_start ${CMAKE_CURRENT_SOURCE_DIR}/process_start.c)
target_link_libraries(bench_process_start PRIVATE snowride-sim-model)
add_dependencies(bench_process_start prog-sim)
