# SPDX-License-Identifier: MIT
# One executable per stage; ctest runs them (under qemu when cross-compiling:
# only add_test(NAME ... COMMAND ...) picks up CMAKE_CROSSCOMPILING_EMULATOR).

add_library(good_test_support STATIC support/heap_guard.c support/heap_guard_new.cpp)
target_include_directories(good_test_support PUBLIC support)
target_link_libraries(good_test_support PUBLIC good::cmocka)
good_target_cxx_island(good_test_support)

# The core built with UNIT_TESTING: GOOD_ASSERT is cmocka's mock_assert.
add_library(good_core_ut STATIC ${GOOD_CORE_SOURCES})
target_include_directories(good_core_ut PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(good_core_ut PRIVATE UNIT_TESTING)
target_link_libraries(good_core_ut PUBLIC good::cmocka m)
good_target_warnings(good_core_ut)

# good_add_test(NAME SOURCES... LIBS ... LABELS ...)
function(good_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} good_test_support good::cmocka m)
  good_target_warnings(${name})
  # tests compare exact values on purpose (IoU(a, a) == 1, ...)
  target_compile_options(${name} PRIVATE -Wno-float-equal)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
endfunction()

good_add_test(test_core SOURCES test_core.c LIBS good_core_ut LABELS unit)
good_add_test(test_geometry SOURCES test_geometry.c LIBS good::core LABELS unit)
good_add_test(test_nomalloc SOURCES test_nomalloc.c LIBS good::core LABELS "unit;nomalloc")
