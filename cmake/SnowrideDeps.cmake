# Every dependency through pkg-config; a missing one stops configuration with
# the Debian package that provides it (scripts/deps.sh installs them all).
find_package(PkgConfig)
if(NOT PKG_CONFIG_FOUND)
  message(FATAL_ERROR "pkg-config not found: apt-get install pkg-config (or run scripts/deps.sh)")
endif()
find_package(Threads REQUIRED)

# snowride_require(MODULE DEBIAN_PKG [STATIC lib...]): sr::MODULE, static
# from the archives lib<lib>.a when STATIC is given and they exist.
function(snowride_require module debian_pkg)
  cmake_parse_arguments(R "" "" "STATIC" ${ARGN})
  pkg_check_modules(${module} QUIET IMPORTED_TARGET ${module})
  if(NOT ${module}_FOUND)
    message(FATAL_ERROR "Missing dependency '${module}': apt-get install ${debian_pkg} (or run scripts/deps.sh)")
  endif()
  if(SNOWRIDE_STATIC_NUMERICS AND R_STATIC)
    snowride_static_variant(${module} ${R_STATIC})
  endif()
  if(TARGET sr_static_${module})
    add_library(sr::${module} ALIAS sr_static_${module})
  else()
    add_library(sr::${module} ALIAS PkgConfig::${module})
  endif()
endfunction()

# GSL and FFTW are linked statically when Debian's -dev packages ship the
# archives (they do): only the routines used are pulled in, and the programs
# start without two more shared objects to map and relocate (issue 12:
# `snowride-sim --version` <= 3 ms). Off: the shared libraries as found.
option(SNOWRIDE_STATIC_NUMERICS "Link GSL and FFTW statically when the archives exist" ON)
function(snowride_static_variant module)
  set(archives)
  foreach(lib IN LISTS ARGN)
    find_library(SR_${lib}_ARCHIVE NAMES lib${lib}.a HINTS ${${module}_LIBRARY_DIRS})
    if(NOT SR_${lib}_ARCHIVE)
      return()
    endif()
    list(APPEND archives ${SR_${lib}_ARCHIVE})
  endforeach()
  add_library(sr_static_${module} INTERFACE)
  target_include_directories(sr_static_${module} INTERFACE ${${module}_INCLUDE_DIRS})
  target_link_libraries(sr_static_${module} INTERFACE ${archives} m)
endfunction()

snowride_require(fftw3    libfftw3-dev STATIC fftw3)
snowride_require(sndfile  libsndfile1-dev)
snowride_require(gsl      libgsl-dev STATIC gsl gslcblas)
snowride_require(libcjson libcjson-dev)
snowride_require(expat    libexpat1-dev)
snowride_require(plplot   libplplot-dev)
snowride_require(matio    libmatio-dev)
