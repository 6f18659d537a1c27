# SPDX-License-Identifier: MIT
# Every external dependency is found here, once, and exposed as a target:
#   Eigen3::Eigen  NLopt::nlopt  good::ccd  good::cmocka  PkgConfig::LCM (+ LCM_GEN)
# Versions are Debian 12's: Eigen 3.4.0, NLopt 2.7.1, libccd 2.1, cmocka 1.1.5, LCM 1.3.1.
include_guard(GLOBAL)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt 2.6 REQUIRED)
# The static NLopt whose allocator symbols are renamed into the refine arena
# (tools/scripts/build-nlopt.sh): good::nlopt_arena_lib.
include(GoodNLopt)

# libccd 2.1 exports a plain `ccd` target; Debian builds it with CCD_DOUBLE.
find_package(ccd REQUIRED CONFIG)
if(NOT TARGET good::ccd)
  add_library(good::ccd INTERFACE IMPORTED)
  set_target_properties(good::ccd PROPERTIES INTERFACE_LINK_LIBRARIES ccd)
endif()

if(GOOD_BUILD_TESTS)
  # cmocka 1.1.5's package config only sets variables: wrap them in a target.
  find_package(cmocka 1.1 REQUIRED CONFIG)
  if(NOT TARGET good::cmocka)
    add_library(good::cmocka INTERFACE IMPORTED)
    set_target_properties(good::cmocka PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${CMOCKA_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "${CMOCKA_LIBRARIES}")
  endif()
endif()

if(GOOD_WITH_LCM)
  # LCM 1.3.1 ships only lcm.pc (which needs glib's .pc files); lcm-gen runs on the host.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm>=1.3)
  find_program(LCM_GEN lcm-gen REQUIRED)
endif()

if(GOOD_BUILD_TOOLS)
  # Boost.Geometry is the peer of the geometry benchmark (header-only; optional).
  find_package(Boost 1.71 QUIET)
endif()
