# SPDX-License-Identifier: MIT
# Every external dependency is found here, once, and exposed as a target:
#   good::nlopt_arena_lib (the refine stage's own NLopt, built from source: cmake/GoodNLopt.cmake)
#   good::ccd  good::cmocka  NLopt::nlopt (tests only)  PkgConfig::LCM (+ LCM_GEN)
# Versions are Debian 12's: NLopt 2.7.1, libccd 2.1, cmocka 1.1.5, LCM 1.3.1. (Eigen is not a
# dependency: docs/DESIGN.md, "Dependencies".)
include_guard(GLOBAL)

# The static NLopt whose symbols are prefixed and whose allocator is renamed into the refine
# arena, built in this build folder from NLopt's source (GOOD_NLOPT_SOURCE_DIR).
include(GoodNLopt)

# libccd 2.1 exports a plain `ccd` target; Debian builds it with CCD_DOUBLE.
find_package(ccd REQUIRED CONFIG)
if(NOT TARGET good::ccd)
  add_library(good::ccd INTERFACE IMPORTED)
  set_target_properties(good::ccd PROPERTIES INTERFACE_LINK_LIBRARIES ccd)
endif()

if(GOOD_BUILD_TESTS)
  # Debian's shared NLopt: only the tests link it (the arena control, and the consumers that link
  # it beside the library's own prefixed copy)
  find_package(NLopt 2.6 REQUIRED)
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
  # Cross-compiling, the target's lcm.pc must be on PKG_CONFIG_LIBDIR (the presets' toolchain files
  # point it at build/sysroot-lcm-<arch>); without it, configure with -DGOOD_WITH_LCM=OFF.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LCM QUIET IMPORTED_TARGET lcm>=1.3)
  if(NOT LCM_FOUND)
    message(FATAL_ERROR "LCM >= 1.3 not found by pkg-config (lcm.pc; Debian: liblcm-dev libglib2.0-dev): "
                        "install it, or configure with -DGOOD_WITH_LCM=OFF (LCM is optional)")
  endif()
  find_program(LCM_GEN lcm-gen REQUIRED)
endif()

if(GOOD_BUILD_TOOLS)
  # Boost.Geometry is the peer of the geometry benchmark (header-only; optional).
  find_package(Boost 1.71 QUIET)
endif()
