# SIE decode throughput (issue 3 target: >= 50 % of `cat FILE >/dev/null` on the
# same >= 200 MB int16 file, written by the SIE writer in /tmp, timed in the same run).
add_executable(bench_ingest_throughput ${CMAKE_CURRENT_SOURCE_DIR}/ingest_throughput.c)
target_link_libraries(bench_ingest_throughput PRIVATE snowride-ingest Threads::Threads)

# Convert against the decode alone and the I/O bound, with peak memory (issue 18:
# convert <= 4x the I/O bound, <= 64 MiB + 1 MiB per channel), on the 208 MB file
# and a 2 h x 32 ch x 2.5 kHz day.
add_executable(bench_ingest_convert ${CMAKE_CURRENT_SOURCE_DIR}/ingest_convert.c)
target_link_libraries(bench_ingest_convert PRIVATE snowride-ingest m)
add_dependencies(bench_ingest_convert prog-ingest)
