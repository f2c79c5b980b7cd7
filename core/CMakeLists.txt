# libsnowride-core and the `snowride` dispatcher.
set(core_sources status.c log.c cli.c fsutil.c datapath.c json.c units.c channels.c
    runstore.c runstore_export.c runstore_stream.c profile.c profile_read.c profile_erd.c profile_text.c integrate.c
    resample.c filter.c stats.c cli_subcommand.c lazylib.c lazy_libs.c lazy_cjson.c jobarray.c proc.c grow.c text.c)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plot.c)
  list(APPEND core_sources plot.c)
endif()
snowride_library(core ${core_sources})
target_link_libraries(snowride-core PUBLIC sr::gsl Threads::Threads m ${CMAKE_DL_LIBS})
# cJSON: its header for every stage (public), the library itself opened on
# first use by lazy_cjson.c (no program is linked against libcjson).
target_include_directories(snowride-core PUBLIC
  $<TARGET_PROPERTY:PkgConfig::libcjson,INTERFACE_INCLUDE_DIRECTORIES>)
# libsndfile, matio and PLplot: headers only at build time; the libraries are
# opened on first use (lazylib.h), so a program maps them only when it reads
# or writes sample files, exports to MATLAB or draws.
foreach(lazy sndfile matio plplot)
  target_include_directories(snowride-core PRIVATE
    $<TARGET_PROPERTY:PkgConfig::${lazy},INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_options(snowride-core PRIVATE
    $<TARGET_PROPERTY:PkgConfig::${lazy},INTERFACE_COMPILE_OPTIONS>)
endforeach()

snowride_program(dispatch snowride_main.c snowride_tools.c LIBS snowride-core)
set_target_properties(prog-dispatch PROPERTIES OUTPUT_NAME snowride)
