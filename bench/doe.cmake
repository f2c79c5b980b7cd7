# Design of experiments: the seed's 64-run 2^(9-3) screening over the section
# 5.2 protocol (issue 9 target: <= 3 s wall on 2 cores), runs per second, and
# the ratio to the seed's ADAMS protocol (about 260 s per run, section 5.2).
add_executable(bench_doe_screening ${CMAKE_CURRENT_SOURCE_DIR}/doe_screening.c)
target_link_libraries(bench_doe_screening PRIVATE snowride-sim-doe)
