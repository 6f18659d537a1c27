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

# The core and match built with a user capacity header.
add_library(good_core_usercfg STATIC ${GOOD_CORE_SOURCES} ${PROJECT_SOURCE_DIR}/lib/match/match.c)
target_include_directories(good_core_usercfg PUBLIC ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/data
                           PRIVATE ${PROJECT_SOURCE_DIR}/lib/core)
target_compile_definitions(good_core_usercfg PUBLIC GOOD_USER_CONFIG=user_cfg.h)
target_link_libraries(good_core_usercfg PUBLIC m)
good_target_warnings(good_core_usercfg)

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

good_add_test(test_match SOURCES test_match.c LIBS good::match LABELS unit)
good_add_test(test_refine SOURCES test_refine.c LIBS good::refine LABELS "unit;nomalloc")
good_add_test(test_pipeline SOURCES test_pipeline.c LIBS good::pipeline LABELS "unit;nomalloc")

good_add_test(test_ground SOURCES test_ground.c LIBS good::ground LABELS "unit;nomalloc")
good_add_test(test_user_config SOURCES test_user_config.c LIBS good_core_usercfg LABELS unit)
good_add_test(test_kitti_io SOURCES test_kitti_io.c LIBS good_kitti_io LABELS unit)

# real data (../shared/data): skipped with a message where it is absent, failing in CI (CI=true)
set(GOOD_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "The shared real data")
add_executable(test_kitti_nomalloc test_kitti_nomalloc.c)
target_link_libraries(test_kitti_nomalloc PRIVATE good::pipeline good_kitti_io good_test_support good::cmocka m)
good_target_warnings(test_kitti_nomalloc)
add_test(NAME test_kitti_nomalloc COMMAND test_kitti_nomalloc ${GOOD_SHARED_DATA})
set_tests_properties(test_kitti_nomalloc PROPERTIES SKIP_RETURN_CODE 77 LABELS "integration;nomalloc")

# the quick start runs (under qemu too when cross-compiling)
add_test(NAME example_quickstart COMMAND good-quickstart)
set_tests_properties(example_quickstart PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "matched 1, deleted 1")

# Host-only checks that run Python (the project's venv, made by tools/install-deps.sh).
if(NOT CMAKE_CROSSCOMPILING)
  set(GOOD_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python with the tools' requirements")
  if(NOT EXISTS "${GOOD_PYTHON}")
    message(FATAL_ERROR "${GOOD_PYTHON} not found: run tools/install-deps.sh first")
  endif()
  # 10^6 random pairs and the edge-case table against Shapely (skipped in
  # sanitizer builds, where it would only be slower).
  if(NOT GOOD_SANITIZE)
    add_test(NAME iou_vs_shapely
             COMMAND ${GOOD_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_iou_shapely.py
                     $<TARGET_FILE:good-iou> --pairs 1000000)
    set_tests_properties(iou_vs_shapely PROPERTIES LABELS integration TIMEOUT 600)
  endif()
  add_test(NAME readme_quickstart
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_readme.py
                   ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/examples/quickstart.c)
  set_tests_properties(readme_quickstart PROPERTIES LABELS unit)
  add_test(NAME kitti_eval_pytest COMMAND ${GOOD_PYTHON} -m pytest -q ${PROJECT_SOURCE_DIR}/tools/test_kitti_eval.py)
  set_tests_properties(kitti_eval_pytest PROPERTIES LABELS integration)
  if(NOT GOOD_SANITIZE)
    add_test(NAME kitti_fusion_vs_baseline
             COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_kitti_fusion.py $<TARGET_FILE:good-kitti>
                     ${GOOD_SHARED_DATA})
    set_tests_properties(kitti_fusion_vs_baseline PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 600)
  endif()
  add_test(NAME multicam_nuscenes
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_multicam.py $<TARGET_FILE:good-multicam>
                   ${GOOD_SHARED_DATA})
  set_tests_properties(multicam_nuscenes PROPERTIES SKIP_RETURN_CODE 77 LABELS integration)
  if(NOT GOOD_SANITIZE) # the consumer is built without the sanitizer runtime
    add_test(NAME install_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh
             ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(install_consumer PROPERTIES LABELS integration PASS_REGULAR_EXPRESSION "matched 1, deleted 1")
  endif()
  add_test(NAME ground_vs_gt
           COMMAND ${GOOD_PYTHON} ${PROJECT_SOURCE_DIR}/tools/eval_ground.py $<TARGET_FILE:good-ground>
                   --data ${GOOD_SHARED_DATA} --check)
  set_tests_properties(ground_vs_gt PROPERTIES SKIP_RETURN_CODE 77 LABELS integration)
  add_test(NAME memory_doc
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_memory_doc.py
                   $<TARGET_FILE:good-memreport> ${PROJECT_SOURCE_DIR}/docs/MEMORY.md)
  set_tests_properties(memory_doc PROPERTIES LABELS unit)
  if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
    # worst-case stack of every public entry point; fails on recursion or
    # an unbounded frame, or above the budget
    add_test(NAME stack_report
             COMMAND ${GOOD_PYTHON} ${PROJECT_SOURCE_DIR}/tools/stack_report.py ${PROJECT_BINARY_DIR}
                     --max-bytes 4096)
    set_tests_properties(stack_report PROPERTIES LABELS unit)
  endif()
endif()

# NLopt's BOBYQA served by the fixed arena (libnlopt_good.a, allocator renamed):
# zero heap calls per optimize; the control links Debian's shared libnlopt and
# must show heap calls, so that the zero is a measured one.
add_executable(test_nlopt_arena test_nlopt_arena.c ${PROJECT_SOURCE_DIR}/lib/refine/nlopt_arena.c)
target_include_directories(test_nlopt_arena PRIVATE ${PROJECT_SOURCE_DIR}/lib/refine)
target_link_libraries(test_nlopt_arena PRIVATE good::nlopt_arena_lib good_test_support good::cmocka m)
good_target_warnings(test_nlopt_arena)
add_test(NAME test_nlopt_arena COMMAND test_nlopt_arena)
set_tests_properties(test_nlopt_arena PROPERTIES LABELS "unit;nomalloc")

add_executable(test_nlopt_arena_control test_nlopt_arena.c)
target_compile_definitions(test_nlopt_arena_control PRIVATE GOOD_TEST_NLOPT_CONTROL)
target_link_libraries(test_nlopt_arena_control PRIVATE NLopt::nlopt good_test_support good::cmocka m)
good_target_warnings(test_nlopt_arena_control)
add_test(NAME test_nlopt_arena_control COMMAND test_nlopt_arena_control)
set_tests_properties(test_nlopt_arena_control PROPERTIES LABELS "unit;nomalloc")
