# libsnowride-core and the `snowride` dispatcher.
set(core_sources status.c log.c cli.c fsutil.c datapath.c json.c units.c channels.c
    runstore.c runstore_export.c profile.c profile_read.c profile_erd.c integrate.c resample.c filter.c stats.c
    cli_subcommand.c)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plot.c)
  list(APPEND core_sources plot.c)
endif()
snowride_library(core ${core_sources})
target_link_libraries(snowride-core PUBLIC sr::libcjson sr::sndfile sr::matio sr::plplot sr::gsl m)

snowride_program(dispatch snowride_main.c snowride_tools.c LIBS snowride-core)
set_target_properties(prog-dispatch PROPERTIES OUTPUT_NAME snowride)
