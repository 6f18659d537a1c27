# SPDX-License-Identifier: MIT
# good::nlopt_arena_lib: the static NLopt 2.7.1 whose malloc / calloc / realloc /
# free are renamed to good_nlopt_* (tools/scripts/build-nlopt.sh makes it), so that its
# heap calls land in the caller's fixed arena (lib/refine/nlopt_arena.c, which
# defines good_nlopt_*: whatever links this target must also link that file).
# Use it instead of NLopt::nlopt (Debian's shared libnlopt), never together.
#
# The library is per target, from CMAKE_SYSTEM_PROCESSOR:
#   x86_64 -> build/nlopt-host   aarch64 -> build/nlopt-aarch64   arm* -> build/nlopt-armhf
include_guard(GLOBAL)

if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  message(FATAL_ERROR "GoodNLopt: libnlopt_good.a is built for Linux targets only "
                      "(CMAKE_SYSTEM_NAME is ${CMAKE_SYSTEM_NAME})")
endif()

if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|amd64|AMD64)$")
  set(GOOD_NLOPT_TARGET host)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(GOOD_NLOPT_TARGET aarch64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(GOOD_NLOPT_TARGET armhf)
else()
  message(FATAL_ERROR "GoodNLopt: no libnlopt_good.a for CMAKE_SYSTEM_PROCESSOR "
                      "'${CMAKE_SYSTEM_PROCESSOR}' (x86_64, aarch64 and arm* are built)")
endif()

set(GOOD_NLOPT_PREFIX "${PROJECT_SOURCE_DIR}/build/nlopt-${GOOD_NLOPT_TARGET}")
set(GOOD_NLOPT_LIBRARY "${GOOD_NLOPT_PREFIX}/lib/libnlopt_good.a")
if(NOT EXISTS "${GOOD_NLOPT_LIBRARY}" OR NOT EXISTS "${GOOD_NLOPT_PREFIX}/include/nlopt.h")
  message(FATAL_ERROR "GoodNLopt: ${GOOD_NLOPT_LIBRARY} (or its nlopt.h) is missing: run\n"
                      "  bash ${PROJECT_SOURCE_DIR}/tools/scripts/build-nlopt.sh ${GOOD_NLOPT_TARGET}\n"
                      "(tools/scripts/install-deps.sh runs it for every target)")
endif()

if(NOT TARGET good::nlopt_arena_lib)
  add_library(good::nlopt_arena_lib STATIC IMPORTED GLOBAL)
  set_target_properties(good::nlopt_arena_lib PROPERTIES
    IMPORTED_LOCATION "${GOOD_NLOPT_LIBRARY}"
    IMPORTED_LINK_INTERFACE_LANGUAGES C
    INTERFACE_INCLUDE_DIRECTORIES "${GOOD_NLOPT_PREFIX}/include"
    INTERFACE_LINK_LIBRARIES m)
endif()
