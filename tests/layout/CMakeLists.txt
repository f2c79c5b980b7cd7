# The tree's shape and its install (issue 12): file call/include cycles,
# library layering and function length (check_layout.py over the sources and
# the build's object files), and a relocated install running the main job.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  snowride_cli_test(layout COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layout.py
                    ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
endif()
snowride_cli_test(install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh TIMEOUT 600)
set_property(TEST cli.install APPEND PROPERTY ENVIRONMENT "SNOWRIDE_BUILD_DIR=${CMAKE_BINARY_DIR}")
# Every program's and subcommand's --help, -V and usage errors alike (issue 12 item 5).
snowride_cli_test(programs_help COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/programs_help.sh)
