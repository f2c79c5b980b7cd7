# snowride — a snowmobile ride-dynamics toolkit (C11).
# Layout and conventions: docs/ and ../shared/design/ARCHITECTURE.md.
cmake_minimum_required(VERSION 3.18)
project(snowride VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SNOWRIDE_WERROR "Treat warnings as errors (-Werror); on in CI builds" OFF)
option(SNOWRIDE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SNOWRIDE_FUZZ "Build libFuzzer targets (needs clang)" OFF)
include(CTest)   # provides BUILD_TESTING (default ON)

include(cmake/SnowrideDeps.cmake)
include(cmake/SnowrideTargets.cmake)

# POSIX interfaces (fsync, mkdtemp, clock_gettime, getopt_long) under strict C11.
add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)
if(SNOWRIDE_WERROR)
  add_compile_options(-Werror)
endif()
if(SNOWRIDE_FUZZ)
  # Instrument every library for coverage; the fuzz executables add the driver.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Position-dependent executables: a PIE program relocates its image at every
# start (about 0.5 ms for snowride-sim on the reference VM, a sixth of the
# 3 ms start budget of issue 12: bench/process_start.c). ON restores PIE
# (ASLR of the executable image); the sanitizer and fuzz builds keep the
# compiler's default.
option(SNOWRIDE_PIE "Link the programs as position-independent executables" OFF)
if(NOT SNOWRIDE_PIE AND NOT SNOWRIDE_SANITIZE AND NOT SNOWRIDE_FUZZ)
  string(APPEND CMAKE_EXE_LINKER_FLAGS " -no-pie")
endif()
if(SNOWRIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Stages in dependency order; a stage folder is built when it has a CMakeLists.txt.
set(SNOWRIDE_STAGES core ingest spectral reconstruct sim fixtures validate calibrate pipeline)
foreach(stage IN LISTS SNOWRIDE_STAGES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
