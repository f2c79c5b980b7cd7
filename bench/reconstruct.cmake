# Trail rebuild accuracy at the datasheet errors of issue 15: --drift endpoints
# (the seed's step 7) and --drift survey on 130 m segments, 1 s rests, no
# station flags, 10 noise seeds, median and worst rms against the ground and
# the ski-bridged truth (issue 15: survey median <= 15 mm, worst <= 30 mm;
# endpoints median <= 100 mm), plus the rebuild's wall time against the
# recording's duration (the peer: real time).
add_executable(bench_reconstruct_drift ${CMAKE_CURRENT_SOURCE_DIR}/reconstruct_drift.c)
target_link_libraries(bench_reconstruct_drift PRIVATE snowride-fixtures snowride-reconstruct
                      snowride-spectral)
