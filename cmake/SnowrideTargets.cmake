# Helpers so every stage is declared alike:
#   snowride_library(NAME sources...)          libsnowride-NAME (static), links core
#   snowride_program(NAME main.c LIBS ...)      executable bin/snowride-NAME (target prog-NAME)
#   snowride_unit_test(NAME source LIBS ...)    ctest test labelled "unit" (run again under ASan+UBSan)
#   snowride_cli_test(NAME COMMAND ...)         ctest test labelled "cli"
#   snowride_fuzz_target(NAME source CORPUS dir LIBS ...)
#        always: a replay executable run by ctest over the corpus (label "fuzz");
#        with SNOWRIDE_FUZZ (clang): also a libFuzzer executable NAME-libfuzzer.

function(snowride_library name)
  add_library(snowride-${name} STATIC ${ARGN})
  target_include_directories(snowride-${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  if(NOT name STREQUAL "core")
    target_link_libraries(snowride-${name} PUBLIC snowride-core)
  endif()
endfunction()

# The program's target is prog-NAME (the library owns the name snowride-NAME);
# the file it builds is bin/snowride-NAME.
function(snowride_program name main)
  cmake_parse_arguments(P "" "" "LIBS" ${ARGN})
  add_executable(prog-${name} ${main} ${P_UNPARSED_ARGUMENTS})
  target_link_libraries(prog-${name} PRIVATE ${P_LIBS})
  set_target_properties(prog-${name} PROPERTIES OUTPUT_NAME snowride-${name}
                        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  install(TARGETS prog-${name} RUNTIME DESTINATION bin)
endfunction()

function(snowride_unit_test name source)
  cmake_parse_arguments(T "" "TIMEOUT" "LIBS;ARGS" ${ARGN})
  add_executable(test_${name} ${source} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(test_${name} PRIVATE snowride-testlib ${T_LIBS})
  set_target_properties(test_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME unit.${name} COMMAND test_${name} ${T_ARGS}
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(unit.${name} PROPERTIES LABELS unit TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "SNOWRIDE_SOURCE_DIR=${CMAKE_SOURCE_DIR};SNOWRIDE_BIN_DIR=${CMAKE_BINARY_DIR}/bin;SNOWRIDE_SHARED_DIR=${CMAKE_SOURCE_DIR}/../shared"
    SKIP_RETURN_CODE 77)
endfunction()

function(snowride_cli_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "COMMAND" ${ARGN})
  add_test(NAME cli.${name} COMMAND ${T_COMMAND} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "SNOWRIDE_SOURCE_DIR=${CMAKE_SOURCE_DIR};SNOWRIDE_BIN_DIR=${CMAKE_BINARY_DIR}/bin;SNOWRIDE_SHARED_DIR=${CMAKE_SOURCE_DIR}/../shared;PATH=${CMAKE_BINARY_DIR}/bin:$ENV{PATH}"
    SKIP_RETURN_CODE 77)
endfunction()

function(snowride_fuzz_target name source)
  cmake_parse_arguments(F "" "CORPUS" "LIBS" ${ARGN})
  add_executable(fuzz_${name}_replay ${source} ${CMAKE_SOURCE_DIR}/tests/fuzz_replay_main.c)
  target_link_libraries(fuzz_${name}_replay PRIVATE ${F_LIBS})
  set_target_properties(fuzz_${name}_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_test(NAME fuzz.${name} COMMAND fuzz_${name}_replay ${F_CORPUS})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS "fuzz;unit" TIMEOUT 600
    ENVIRONMENT "SNOWRIDE_SHARED_DIR=${CMAKE_SOURCE_DIR}/../shared")
  if(SNOWRIDE_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
endfunction()

# A stage folder: every *.c except main.c, *_main.c and cmd_*.c forms libsnowride-NAME;
# main.c plus every cmd_*.c (subcommands) form the program snowride-NAME.
# Sources are globbed so that parallel work on one stage only adds files;
# re-run cmake after adding a file.
function(snowride_stage name)
  cmake_parse_arguments(S "NO_PROGRAM" "" "LIBS" ${ARGN})
  file(GLOB lib_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
  file(GLOB cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.c)
  file(GLOB other_mains CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_main.c)
  list(REMOVE_ITEM lib_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.c ${cmd_sources} ${other_mains})
  list(SORT lib_sources)
  list(SORT cmd_sources)
  if(lib_sources)
    snowride_library(${name} ${lib_sources})
    target_link_libraries(snowride-${name} PUBLIC ${S_LIBS})
  else()
    # No sources yet: an interface target, so dependants still configure.
    add_library(snowride-${name} INTERFACE)
    target_include_directories(snowride-${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(snowride-${name} INTERFACE snowride-core ${S_LIBS})
  endif()
  if(NOT S_NO_PROGRAM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.c)
    snowride_program(${name} main.c ${cmd_sources} LIBS snowride-${name})
  endif()
endfunction()

# A library folder inside a stage (sim/model, sim/modal, sim/doe): every *.c
# except cmd_*.c forms libsnowride-NAME; the cmd_*.c files (subcommands of the
# stage's program) are handed to the parent folder in SR_<NAME>_COMMANDS, with
# the folder itself (for the commands' private headers) in SR_<NAME>_DIR
# (global properties, read with get_property(... GLOBAL PROPERTY ...)).
function(snowride_sublibrary name)
  cmake_parse_arguments(S "" "" "LIBS" ${ARGN})
  file(GLOB lib_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
  file(GLOB cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.c)
  if(cmd_sources)
    list(REMOVE_ITEM lib_sources ${cmd_sources})
  endif()
  list(SORT lib_sources)
  list(SORT cmd_sources)
  snowride_library(${name} ${lib_sources})
  target_link_libraries(snowride-${name} PUBLIC ${S_LIBS})
  string(TOUPPER "${name}" up)
  string(REPLACE "-" "_" up "${up}")
  set_property(GLOBAL PROPERTY SR_${up}_COMMANDS ${cmd_sources})
  set_property(GLOBAL PROPERTY SR_${up}_DIR ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

# Data files the programs read at run time: copied into <build>/share/snowride/
# SUBDIR (so build/bin finds them as an install would) and installed into
# <prefix>/share/snowride/SUBDIR (core/datapath.h).
function(snowride_data_files subdir)
  foreach(f IN LISTS ARGN)
    get_filename_component(base ${f} NAME)
    configure_file(${f} ${CMAKE_BINARY_DIR}/share/snowride/${subdir}/${base} COPYONLY)
  endforeach()
  install(FILES ${ARGN} DESTINATION share/snowride/${subdir})
endfunction()
