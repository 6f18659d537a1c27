# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(good VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "GOOD: learning-free LiDAR-camera late fusion for embedded ECUs")

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")

set(GOOD_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(GOOD_TOP_LEVEL ON)
endif()

option(GOOD_MINIMAL "Only the C99 core that needs no external library (bare metal)" OFF)
option(GOOD_WITH_LCM "LCM transport (Linux)" ON)
option(GOOD_WITH_SOCKETCAN "SocketCAN output (Linux)" ON)
option(GOOD_BUILD_TESTS "Build the tests" ${GOOD_TOP_LEVEL})
option(GOOD_BUILD_TOOLS "Build the tools" ${GOOD_TOP_LEVEL})
option(GOOD_BUILD_EXAMPLES "Build the examples" ${GOOD_TOP_LEVEL})
option(GOOD_WERROR "Treat warnings as errors" OFF)
set(GOOD_SANITIZE "" CACHE STRING "Sanitizers, e.g. address;undefined")
set(GOOD_USER_CONFIG "" CACHE STRING "User capacity header (GOOD_USER_CONFIG)")
option(GOOD_FUZZ "libFuzzer harnesses (clang; tests/fuzz)" OFF)

if(GOOD_MINIMAL)
  set(GOOD_WITH_LCM OFF)
  set(GOOD_WITH_SOCKETCAN OFF)
  set(GOOD_BUILD_TESTS OFF)
  set(GOOD_BUILD_TOOLS OFF)
  set(GOOD_BUILD_EXAMPLES OFF)
endif()
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(GOOD_WITH_LCM OFF)
  set(GOOD_WITH_SOCKETCAN OFF)
endif()

include(GoodWarnings)
if(NOT GOOD_MINIMAL)
  include(GoodDependencies)
endif()

if(GOOD_SANITIZE)
  string(REPLACE ";" "," _san "${GOOD_SANITIZE}")
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_san})
endif()
if(GOOD_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GOOD_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  # coverage instrumentation everywhere; the harnesses link libFuzzer's main
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Flags every good target gets (user config header, warnings, stack usage).
function(good_library_defaults tgt)
  good_target_warnings(${tgt})
  good_target_stack_usage(${tgt})
  if(GOOD_USER_CONFIG)
    target_compile_definitions(${tgt} PUBLIC GOOD_USER_CONFIG=${GOOD_USER_CONFIG})
  endif()
endfunction()

add_subdirectory(lib)

if(GOOD_BUILD_TOOLS OR GOOD_BUILD_TESTS)
  # (tools/common is built for the tests too: the heap guard, the KITTI adapters)
  add_subdirectory(tools)
endif()
if(GOOD_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GOOD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GOOD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# Code size of the core (the bare-metal figure the README quotes).
if(NOT CMAKE_SIZE)
  set(_size_names size)
  if(CMAKE_C_COMPILER MATCHES "-gcc$")
    string(REGEX REPLACE "gcc$" "size" _size_guess "${CMAKE_C_COMPILER}")
    set(_size_names ${_size_guess} size)
  endif()
  find_program(CMAKE_SIZE NAMES ${_size_names} REQUIRED)
endif()
add_custom_target(good_size ALL
  COMMAND ${CMAKE_SIZE} -t $<TARGET_FILE:good_core> $<TARGET_FILE:good_match> $<TARGET_FILE:good_ground>
  DEPENDS good_core good_match good_ground
  COMMENT "Code size of the C99 stages without external libraries: core, match, ground (text/data/bss, bytes)")

if(GOOD_TOP_LEVEL AND NOT GOOD_MINIMAL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY include/good DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # The static libraries, and the static NLopt whose allocator is routed to
  # the refine arena (installed as libgood_nlopt.a; goodConfig.cmake imports it).
  # (io_lcm is not installed: it needs LCM's pkg-config target in the consumer; use it from the tree)
  set(GOOD_INSTALL_TARGETS good_core good_match good_ground good_track good_refine good_add good_pipeline good_can
      good)
  if(TARGET good_can_socket)
    list(APPEND GOOD_INSTALL_TARGETS good_can_socket)
  endif()
  install(TARGETS ${GOOD_INSTALL_TARGETS} EXPORT goodTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ${GOOD_NLOPT_LIBRARY} DESTINATION ${CMAKE_INSTALL_LIBDIR} RENAME libgood_nlopt.a)
  install(EXPORT goodTargets NAMESPACE good:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/good)
  configure_package_config_file(cmake/goodConfig.cmake.in
    ${PROJECT_BINARY_DIR}/goodConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/good)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/goodConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/goodConfig.cmake ${PROJECT_BINARY_DIR}/goodConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/good)
endif()
