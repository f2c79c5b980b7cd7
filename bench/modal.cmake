# Modal analyses: the full sine sweep of seed §4.3.4 (issue 7 target: 40
# frequencies x 2 amplitudes in <= 10 s wall on 2 cores).
add_executable(bench_modal_sine ${CMAKE_CURRENT_SOURCE_DIR}/modal_sine.c)
target_link_libraries(bench_modal_sine PRIVATE snowride-sim-modal)
