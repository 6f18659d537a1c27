# SPDX-License-Identifier: MIT
# good::nlopt_arena_lib: the refine stage's own copy of NLopt 2.7.1, built inside this build
# folder for the target the toolchain compiles for, and made private to the library:
#
#   1. ExternalProject builds NLopt static from its source tree (GOOD_NLOPT_SOURCE_DIR; by
#      default Debian's source package, which tools/scripts/install-deps.sh unpacks into
#      /usr/local/src/nlopt-2.7.1) with this project's compilers and toolchain file:
#      Release, -ffunction-sections -fdata-sections, PIC, no bindings, no C++ algorithms.
#   2. cmake/GoodNLoptPrefix.cmake, with the toolchain's own nm and objcopy (CMAKE_NM,
#      CMAKE_OBJCOPY), renames in that archive every defined global symbol S to
#      good_nl_S (nlopt_optimize -> good_nl_nlopt_optimize, bobyqa -> good_nl_bobyqa) and
#      malloc / calloc / realloc / free to good_nlopt_malloc / ... (lib/refine/nlopt_arena.c,
#      which whatever links this target must also link), checks the result with nm, and
#      writes good_nlopt_prefix.h: `#define nlopt_X good_nl_nlopt_X` for the API, included
#      before <nlopt.h> (lib/refine/refine.c). A program that also links the system's
#      NLopt (NLopt::nlopt) keeps its own nlopt_* and the library keeps its own.
#
# Output: <build>/nlopt/lib/libgood_nlopt.a, <build>/nlopt/include/{nlopt.h,good_nlopt_prefix.h};
# installed as <libdir>/libgood_nlopt.a (the exported target good::nlopt_arena_lib links it).
include_guard(GLOBAL)
include(ExternalProject)
include(GNUInstallDirs)

set(GOOD_NLOPT_VERSION 2.7.1)
# the prefix of every renamed NLopt symbol; it is not a prefix of the arena's good_nlopt_* names
# (they differ at "good_nl_" vs "good_nlo"), so no renamed symbol can equal one of them
set(GOOD_NLOPT_SYMBOL_PREFIX good_nl_)
set(GOOD_NLOPT_DEFAULT_SOURCE_DIRS /usr/local/src/nlopt-${GOOD_NLOPT_VERSION} /usr/src/nlopt-${GOOD_NLOPT_VERSION})
set(GOOD_NLOPT_SOURCE_DIR "" CACHE PATH
    "NLopt ${GOOD_NLOPT_VERSION} source tree for the refine stage (empty: /usr/local/src/nlopt-${GOOD_NLOPT_VERSION}, /usr/src/nlopt-${GOOD_NLOPT_VERSION})")

if(GOOD_NLOPT_SOURCE_DIR)
  set(_good_nl_src "${GOOD_NLOPT_SOURCE_DIR}")
  set(_good_nl_where "GOOD_NLOPT_SOURCE_DIR=${GOOD_NLOPT_SOURCE_DIR}")
else()
  set(_good_nl_src "")
  foreach(_d IN LISTS GOOD_NLOPT_DEFAULT_SOURCE_DIRS)
    if(EXISTS "${_d}/CMakeLists.txt" AND EXISTS "${_d}/src/api/nlopt.h")
      set(_good_nl_src "${_d}")
      break()
    endif()
  endforeach()
  string(REPLACE ";" ", " _good_nl_where "${GOOD_NLOPT_DEFAULT_SOURCE_DIRS}")
endif()
if(NOT _good_nl_src OR NOT EXISTS "${_good_nl_src}/CMakeLists.txt" OR NOT EXISTS "${_good_nl_src}/src/api/nlopt.h")
  message(FATAL_ERROR
    "GoodNLopt: no NLopt ${GOOD_NLOPT_VERSION} source tree (looked in: ${_good_nl_where}).\n"
    "The refine stage builds its own copy of NLopt from source. On Debian 12 run\n"
    "  bash ${PROJECT_SOURCE_DIR}/tools/scripts/install-deps.sh\n"
    "(it runs `apt-get source nlopt` and unpacks Debian's source package into "
    "/usr/local/src/nlopt-${GOOD_NLOPT_VERSION}), or pass -DGOOD_NLOPT_SOURCE_DIR=<an NLopt "
    "${GOOD_NLOPT_VERSION} source tree> (for instance the upstream release nlopt-${GOOD_NLOPT_VERSION}.tar.gz, "
    "unpacked).")
endif()
get_filename_component(_good_nl_src "${_good_nl_src}" ABSOLUTE)
# the version the arena's sizes were measured with (lib/refine/nlopt_arena.h)
file(STRINGS "${_good_nl_src}/CMakeLists.txt" _good_nl_ver REGEX "set *\\(NLOPT_(MAJOR|MINOR|BUGFIX)_VERSION")
string(REGEX REPLACE ".*MAJOR_VERSION \"([0-9]+)\".*MINOR_VERSION \"([0-9]+)\".*BUGFIX_VERSION \"([0-9]+)\".*"
       "\\1.\\2.\\3" _good_nl_ver "${_good_nl_ver}")
if(NOT _good_nl_ver STREQUAL GOOD_NLOPT_VERSION)
  message(WARNING "GoodNLopt: ${_good_nl_src} is NLopt '${_good_nl_ver}', not ${GOOD_NLOPT_VERSION}: the refine "
                  "arena's sizes (lib/refine/nlopt_arena.h) were measured on ${GOOD_NLOPT_VERSION}")
endif()
message(STATUS "GoodNLopt: NLopt ${_good_nl_ver} from ${_good_nl_src} (symbols prefixed ${GOOD_NLOPT_SYMBOL_PREFIX})")

foreach(_tool CMAKE_NM CMAKE_OBJCOPY CMAKE_AR)
  if(NOT ${_tool})
    message(FATAL_ERROR "GoodNLopt: ${_tool} is not set: the toolchain's binutils are needed to rename the "
                        "symbols of the refine stage's NLopt (set ${_tool} in the toolchain file)")
  endif()
endforeach()

# ---------------------------------------------------------------- the build (NLopt's own CMake project)
set(_good_nl_dir "${PROJECT_BINARY_DIR}/nlopt")
set(_good_nl_stock "${_good_nl_dir}/stock/lib/libnlopt.a")
set(_good_nl_lib "${_good_nl_dir}/lib/libgood_nlopt.a")
set(_good_nl_inc "${_good_nl_dir}/include")
set(_good_nl_hdr "${_good_nl_inc}/good_nlopt_prefix.h")
file(MAKE_DIRECTORY "${_good_nl_inc}" "${_good_nl_dir}/lib")

# the same compilers, toolchain file and sysroot as this project; NLopt's own flags: the ones the
# former tools/scripts/build-nlopt.sh used (the same objects, so refine's results stay bit-identical)
string(STRIP "${CMAKE_C_FLAGS} -ffunction-sections -fdata-sections" _good_nl_cflags)
string(STRIP "${CMAKE_CXX_FLAGS} -ffunction-sections -fdata-sections" _good_nl_cxxflags)
set(_good_nl_args
  -DCMAKE_BUILD_TYPE=Release
  -DCMAKE_INSTALL_PREFIX=${_good_nl_dir}/stock
  -DCMAKE_INSTALL_LIBDIR=lib
  -DCMAKE_POSITION_INDEPENDENT_CODE=ON
  -DCMAKE_C_FLAGS=${_good_nl_cflags}
  -DCMAKE_CXX_FLAGS=${_good_nl_cxxflags}
  -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER}
  -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
  -DCMAKE_AR=${CMAKE_AR}
  -DBUILD_SHARED_LIBS=OFF
  -DNLOPT_PYTHON=OFF -DNLOPT_OCTAVE=OFF -DNLOPT_MATLAB=OFF -DNLOPT_GUILE=OFF
  -DNLOPT_SWIG=OFF -DNLOPT_CXX=OFF -DNLOPT_FORTRAN=OFF -DNLOPT_TESTS=OFF)
if(CMAKE_RANLIB)
  list(APPEND _good_nl_args -DCMAKE_RANLIB=${CMAKE_RANLIB})
endif()
if(CMAKE_TOOLCHAIN_FILE)
  set(_tc "${CMAKE_TOOLCHAIN_FILE}")
  if(NOT IS_ABSOLUTE "${_tc}")
    # (CMake looks for a relative toolchain file in the build folder, then in the source folder)
    if(EXISTS "${CMAKE_BINARY_DIR}/${_tc}")
      set(_tc "${CMAKE_BINARY_DIR}/${_tc}")
    else()
      set(_tc "${CMAKE_SOURCE_DIR}/${_tc}")
    endif()
  endif()
  list(APPEND _good_nl_args -DCMAKE_TOOLCHAIN_FILE=${_tc})
endif()
if(CMAKE_CROSSCOMPILING)
  # what a command line may give instead of (or on top of) a toolchain file
  list(APPEND _good_nl_args -DCMAKE_SYSTEM_NAME=${CMAKE_SYSTEM_NAME})
  if(CMAKE_SYSTEM_PROCESSOR)
    list(APPEND _good_nl_args -DCMAKE_SYSTEM_PROCESSOR=${CMAKE_SYSTEM_PROCESSOR})
  endif()
endif()
foreach(_v CMAKE_SYSROOT CMAKE_C_COMPILER_TARGET CMAKE_CXX_COMPILER_TARGET CMAKE_C_COMPILER_LAUNCHER)
  if(${_v})
    string(REPLACE ";" "|" _val "${${_v}}")
    list(APPEND _good_nl_args -D${_v}=${_val})
  endif()
endforeach()
# what a toolchain file asks to be passed on to its try_compile projects (its own settings from the
# command line, say), passed on to NLopt's project too
foreach(_v IN LISTS CMAKE_TRY_COMPILE_PLATFORM_VARIABLES)
  if(DEFINED ${_v})
    string(REPLACE ";" "|" _val "${${_v}}") # (a list: LIST_SEPARATOR below)
    list(APPEND _good_nl_args -D${_v}=${_val})
  endif()
endforeach()
if(CMAKE_FIND_ROOT_PATH)
  string(REPLACE ";" "|" _frp "${CMAKE_FIND_ROOT_PATH}")
  list(APPEND _good_nl_args -DCMAKE_FIND_ROOT_PATH=${_frp})
endif()

ExternalProject_Add(good_nlopt_build
  SOURCE_DIR "${_good_nl_src}"
  PREFIX "${_good_nl_dir}/ep"
  BINARY_DIR "${_good_nl_dir}/ep/build"
  INSTALL_DIR "${_good_nl_dir}/stock"
  DOWNLOAD_COMMAND ""
  UPDATE_COMMAND ""
  LIST_SEPARATOR |
  CMAKE_ARGS ${_good_nl_args}
  BUILD_BYPRODUCTS "${_good_nl_stock}"
  LOG_CONFIGURE ON LOG_BUILD ON LOG_INSTALL ON LOG_OUTPUT_ON_FAILURE ON)

# ---------------------------------------------------------------- the rename and its check
add_custom_command(
  OUTPUT "${_good_nl_lib}" "${_good_nl_hdr}" "${_good_nl_inc}/nlopt.h"
  COMMAND ${CMAKE_COMMAND} -E copy_if_different "${_good_nl_dir}/stock/include/nlopt.h" "${_good_nl_inc}/nlopt.h"
  COMMAND ${CMAKE_COMMAND} "-DNM=${CMAKE_NM}" "-DOBJCOPY=${CMAKE_OBJCOPY}" "-DARCHIVE_IN=${_good_nl_stock}"
          "-DARCHIVE_OUT=${_good_nl_lib}" "-DHEADER=${_good_nl_hdr}" "-DPREFIX=${GOOD_NLOPT_SYMBOL_PREFIX}"
          -DALLOC_PREFIX=good_nlopt_ -P "${PROJECT_SOURCE_DIR}/cmake/GoodNLoptPrefix.cmake"
  DEPENDS good_nlopt_build "${_good_nl_stock}" "${PROJECT_SOURCE_DIR}/cmake/GoodNLoptPrefix.cmake"
  COMMENT "NLopt ${_good_nl_ver}: symbols prefixed ${GOOD_NLOPT_SYMBOL_PREFIX}, allocator renamed to the refine arena"
  VERBATIM)
add_custom_target(good_nlopt_prefixed DEPENDS "${_good_nl_lib}" "${_good_nl_hdr}")

set(GOOD_NLOPT_LIBRARY "${_good_nl_lib}")
add_library(good_nlopt_arena INTERFACE)
add_library(good::nlopt_arena_lib ALIAS good_nlopt_arena)
add_dependencies(good_nlopt_arena good_nlopt_prefixed)
set_target_properties(good_nlopt_arena PROPERTIES EXPORT_NAME nlopt_arena_lib)
target_include_directories(good_nlopt_arena INTERFACE $<BUILD_INTERFACE:${_good_nl_inc}>)
target_link_libraries(good_nlopt_arena INTERFACE
  "$<BUILD_INTERFACE:${_good_nl_lib}>"
  "$<INSTALL_INTERFACE:$<INSTALL_PREFIX>/${CMAKE_INSTALL_LIBDIR}/libgood_nlopt.a>"
  m)
