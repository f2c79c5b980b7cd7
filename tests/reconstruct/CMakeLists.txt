# Tests of snowride-reconstruct. The forward model of profiling lives in
# fixtures/profiling_*.c; the files that need only core, GSL and the
# reconstruct library are compiled here into a small helper library so these
# tests do not depend on the other fixture generators' stages.
set(SR_FWD_DIR ${CMAKE_SOURCE_DIR}/fixtures)
add_library(recon-testfwd STATIC
  ${SR_FWD_DIR}/profiling_chain.c ${SR_FWD_DIR}/profiling_track.c
  ${SR_FWD_DIR}/profiling_speed.c ${SR_FWD_DIR}/profiling_sim.c
  ${SR_FWD_DIR}/profiling_survey.c ${SR_FWD_DIR}/profiling_frame.c
  recon_testutil.c)
target_include_directories(recon-testfwd PUBLIC ${SR_FWD_DIR}/include ${SR_FWD_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(recon-testfwd PUBLIC snowride-reconstruct snowride-testlib sr::gsl m)

snowride_unit_test(reconstruct_profile test_profile.c LIBS recon-testfwd)
snowride_unit_test(reconstruct_bad_input test_bad_input.c LIBS recon-testfwd)
snowride_unit_test(reconstruct_motion test_motion.c LIBS recon-testfwd)
# end to end over the test day's profiling half (needs ingest, spectral's
# synthesis and the fixtures library)
snowride_unit_test(reconstruct_day test_day.c LIBS snowride-fixtures snowride-ingest
                   snowride-reconstruct)
snowride_unit_test(reconstruct_smooth_spline test_smooth_spline.c LIBS snowride-reconstruct sr::gsl)
snowride_fuzz_target(reconstruct_survey fuzz_survey.c
                     CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus_survey LIBS snowride-reconstruct)
snowride_cli_test(reconstruct_help COMMAND sh -c
  "snowride-reconstruct profile --help | grep -q -- --drift && snowride-reconstruct motion --help | grep -q -- --final && snowride-reconstruct --help >/dev/null && ! snowride-reconstruct bogus 2>/dev/null")
snowride_unit_test(reconstruct_strapdown test_strapdown.c LIBS snowride-reconstruct)
snowride_cli_test(reconstruct_day_programs COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_day.sh)
snowride_unit_test(reconstruct_strict_files test_strict_files.c LIBS snowride-reconstruct)
