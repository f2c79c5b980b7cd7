# The main job (issue 13 target: the whole pipeline over the embedded test day,
# fixture generation included, <= 10 s wall on the 2-core machine; issue 8's
# was 30 s): wall time per stage, the total against the target, -j 1 against
# -j 2 in the same run, and the report's main page size and load time.
add_executable(bench_pipeline_testday ${CMAKE_CURRENT_SOURCE_DIR}/pipeline_testday.c)
target_link_libraries(bench_pipeline_testday PRIVATE snowride-core)
target_compile_definitions(bench_pipeline_testday PRIVATE SR_BENCH_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
