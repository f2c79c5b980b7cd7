# Unit tests of libsnowride-core, one file per module.
foreach(t status runstore runstore_bad filter numerics units profile json cli_subcommand stats_select runstore_stream)
  snowride_unit_test(core_${t} test_${t}.c LIBS snowride-core sr::matio sr::sndfile m)
endforeach()

# The dispatcher: --help lists every stage, an unknown stage exits 2.
snowride_cli_test(dispatch COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/dispatch_test.sh)

# Fuzz targets of the core parsers, replayed over their seed corpora.
snowride_unit_test(core_profile_formats test_profile_formats.c LIBS snowride-core)
snowride_fuzz_target(profile_csv fuzz_profile_csv.c CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/profile LIBS snowride-core snowride-testlib)
snowride_fuzz_target(run_json fuzz_run_json.c CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/runjson LIBS snowride-core)
snowride_unit_test(core_grow test_grow.c LIBS snowride-core)
snowride_unit_test(core_text test_text.c LIBS snowride-core)
