# SPDX-License-Identifier: MIT
# One executable per stage; ctest runs them (under qemu when cross-compiling:
# only add_test(NAME ... COMMAND ...) picks up CMAKE_CROSSCOMPILING_EMULATOR).

# cmocka, the shared helpers (support/good_test.h) and the heap guard (tools/common)
add_library(good_test_support INTERFACE)
target_include_directories(good_test_support INTERFACE support)
target_link_libraries(good_test_support INTERFACE good_heap_guard good::cmocka)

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
good_add_test(test_fuser SOURCES test_fuser.c LIBS good::fuser LABELS "unit;nomalloc")

good_add_test(test_ground SOURCES test_ground.c LIBS good::ground LABELS "unit;nomalloc")
good_add_test(test_add SOURCES test_add.c LIBS good::add good::fuser LABELS "unit;nomalloc")
# the tracker built with UNIT_TESTING (GOOD_ASSERT is mock_assert), its private header visible
add_library(good_track_ut STATIC ${GOOD_TRACK_SOURCES})
target_include_directories(good_track_ut PUBLIC ${PROJECT_SOURCE_DIR}/lib/track PRIVATE ${PROJECT_SOURCE_DIR}/lib/core)
target_compile_definitions(good_track_ut PRIVATE UNIT_TESTING)
target_link_libraries(good_track_ut PUBLIC good_core_ut)
good_target_warnings(good_track_ut)
good_add_test(test_track SOURCES test_track.c LIBS good_track_ut LABELS "unit;nomalloc")
good_add_test(test_user_config SOURCES test_user_config.c LIBS good_core_usercfg LABELS unit)
good_add_test(test_kitti_io SOURCES test_kitti_io.c LIBS good_kitti_io LABELS unit)
good_add_test(test_cli_args SOURCES test_cli_args.c LIBS good_cli_args LABELS unit)
# the configuration text (lib/config): every key round-trips to the same bytes, errors name line and key, no heap
good_add_test(test_conf SOURCES test_conf.c LIBS good::conf good::fuser good::can LABELS "unit;nomalloc")
# CAN output: encoder + the SocketCAN write / read code over a socketpair (Linux)
if(TARGET good_can_socket)
  good_add_test(test_can SOURCES test_can.c LIBS good::can_socket LABELS "unit;nomalloc")
endif()

# The layout check (test_abi.c): the same program built with other capacity macros than the library it links
# (the defaults), as a consumer that passes -DGOOD_MAX_BOXES_3D=32 to the default install would be; each
# variant names the stages whose _init / _config_default must refuse (GOOD_ERR_ABI, not a byte written) --
# bits of test_abi.c: 1 match, 2 ground, 4 refine, 8 track, 16 add, 32 fuser (holds add, refine, track),
# 64 can, 128 lcm (includes the fuser). A plain C program: it runs under qemu in the cross builds too.
set(_abi_variants
  "same||0"                                         # the matching build: every _init GOOD_OK
  "boxes3d|GOOD_MAX_BOXES_3D=32|255"                # the integrator's case: every stage (GOOD_ABI_FP_CORE)
  "classes|GOOD_MAX_CLASSES=4|255"
  "can|GOOD_CAN_MAX_OBJECTS=16|64"                  # one stage's own capacity: only that stage
  "track|GOOD_TRACK_MAX_DETS=64|168"
  "add|GOOD_ADD_MAX_CANDIDATES=8|176"
  "refine|GOOD_REFINE_ARENA_BYTES=16384u|164")
if(TARGET good_lcm)
  list(APPEND _abi_variants "lcm|GOOD_LCM_MAX_SLOTS=2|128")
endif()
foreach(_v IN LISTS _abi_variants)
  string(REPLACE "|" ";" _v "${_v}")
  list(GET _v 0 _name)
  list(GET _v 1 _def)
  list(GET _v 2 _mask)
  set(_mask_here ${_mask})
  if(NOT TARGET good_lcm)
    math(EXPR _mask_here "${_mask} & 127") # no LCM stage in this build
  endif()
  add_executable(test_abi_${_name} test_abi.c)
  target_link_libraries(test_abi_${_name} PRIVATE good::fuser good::can good::conf m)
  target_compile_definitions(test_abi_${_name} PRIVATE GOOD_ABI_TEST_REFUSE=${_mask_here}u ${_def})
  if(TARGET good_lcm)
    target_link_libraries(test_abi_${_name} PRIVATE good_lcm)
    target_compile_definitions(test_abi_${_name} PRIVATE GOOD_ABI_TEST_LCM)
  endif()
  good_target_warnings(test_abi_${_name})
  add_test(NAME test_abi_${_name} COMMAND test_abi_${_name})
  set_tests_properties(test_abi_${_name} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "test_abi: ok")
endforeach()

# real data (../shared/data): skipped with a message where it is absent, failing where GOOD_NO_SKIP is set (.ci/run)
set(GOOD_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "The shared real data")
add_executable(test_kitti_nomalloc test_kitti_nomalloc.c)
target_link_libraries(test_kitti_nomalloc PRIVATE good::fuser good_kitti_io good_test_support good::cmocka m)
good_target_warnings(test_kitti_nomalloc)
add_test(NAME test_kitti_nomalloc COMMAND test_kitti_nomalloc ${GOOD_SHARED_DATA})
set_tests_properties(test_kitti_nomalloc PROPERTIES SKIP_RETURN_CODE 77 LABELS "integration;nomalloc")

# the tracker over real sequence 0001 (every PointRCNN box), zero heap calls
add_executable(test_track_kitti test_track_kitti.c)
target_link_libraries(test_track_kitti PRIVATE good::track good_kitti_io good_test_support good::cmocka m)
good_target_warnings(test_track_kitti)
add_test(NAME test_track_kitti COMMAND test_track_kitti ${GOOD_SHARED_DATA})
set_tests_properties(test_track_kitti PROPERTIES SKIP_RETURN_CODE 77 LABELS "integration;nomalloc")

# the quick start runs (under qemu too when cross-compiling)
add_test(NAME example_quickstart COMMAND good-quickstart)
set_tests_properties(example_quickstart PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "matched 1, deleted 1")

# Host-only checks that run Python (the project's venv, made by tools/scripts/install-deps.sh).
if(NOT CMAKE_CROSSCOMPILING)
  set(GOOD_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python with the tools' requirements")
  if(NOT EXISTS "${GOOD_PYTHON}")
    message(FATAL_ERROR "${GOOD_PYTHON} not found: run tools/scripts/install-deps.sh first")
  endif()
  # 10^6 random pairs and the edge-case table against Shapely (skipped in
  # sanitizer builds, where it would only be slower).
  if(NOT GOOD_SANITIZE)
    add_test(NAME iou_vs_shapely
             COMMAND ${GOOD_PYTHON} ${PROJECT_SOURCE_DIR}/tools/verify/check_iou_shapely.py
                     $<TARGET_FILE:good-iou> --pairs 1000000)
    set_tests_properties(iou_vs_shapely PROPERTIES LABELS integration TIMEOUT 600)
  endif()
  add_test(NAME readme_quickstart
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_readme.py
                   ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/examples/quickstart.c)
  set_tests_properties(readme_quickstart PROPERTIES LABELS unit)
  # the house rules of tools/ (docs/tools.md): where a CLI, benchmark, evaluator goes; no tool reaching into tests/
  add_test(NAME house_layout COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_house.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(house_layout PROPERTIES LABELS unit)
  # every tool: --help / --version on stdout (exit 0), unknown flags and bad numbers (exit 2), empty,
  # truncated and random input files (exit 1, the message says how much was read); good-kitti without
  # seqmaps/ on one real sequence (docs/tools.md, exit codes)
  add_test(NAME tool_exits
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_tool_exits.py ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${GOOD_SHARED_DATA})
  set_tests_properties(tool_exits PROPERTIES LABELS integration TIMEOUT 300)
  add_test(NAME kitti_eval_pytest COMMAND ${GOOD_PYTHON} -m pytest -q ${PROJECT_SOURCE_DIR}/tests/test_kitti_eval.py)
  set_tests_properties(kitti_eval_pytest PROPERTIES LABELS integration SKIP_RETURN_CODE 77)
  # the fold selection of ladder.py --crossval and crossval.py, on synthetic per-sequence numbers (no data)
  add_test(NAME ladder_cv_pytest COMMAND ${GOOD_PYTHON} -m pytest -q ${PROJECT_SOURCE_DIR}/tests/test_ladder_cv.py)
  set_tests_properties(ladder_cv_pytest PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
  add_test(NAME eval_velocity_pytest COMMAND ${GOOD_PYTHON} -m pytest -q ${PROJECT_SOURCE_DIR}/tests/test_eval_velocity.py)
  set_tests_properties(eval_velocity_pytest PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
  add_test(NAME track_eval_pytest COMMAND ${GOOD_PYTHON} -m pytest -q ${PROJECT_SOURCE_DIR}/tests/test_track_eval.py)
  set_tests_properties(track_eval_pytest PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
  if(NOT GOOD_SANITIZE)
    add_test(NAME kitti_fusion_vs_baseline
             COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_kitti_fusion.py $<TARGET_FILE:good-kitti>
                     ${GOOD_SHARED_DATA})
    set_tests_properties(kitti_fusion_vs_baseline PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 600)
  endif()
  if(NOT GOOD_SANITIZE)
    # the tracker on real data: ids, HOTA against the AB3DMOT-equivalent (TrackEval), AP not below no-tracker
    add_test(NAME kitti_track_vs_ab3dmot
             COMMAND ${GOOD_PYTHON} ${PROJECT_SOURCE_DIR}/tools/eval/kitti_track_eval.py --check
                     --good-kitti $<TARGET_FILE:good-kitti> --data ${GOOD_SHARED_DATA})
    set_tests_properties(kitti_track_vs_ab3dmot PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 300)
  endif()
  add_test(NAME multicam_nuscenes
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_multicam.py $<TARGET_FILE:good-multicam>
                   ${GOOD_SHARED_DATA})
  set_tests_properties(multicam_nuscenes PROPERTIES SKIP_RETURN_CODE 77 LABELS integration)
  if(NOT GOOD_SANITIZE) # the consumer is built without the sanitizer runtime
    add_test(NAME install_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh
             ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(install_consumer PROPERTIES LABELS "integration;package"
                         PASS_REGULAR_EXPRESSION "matched 1, deleted 1.*install: ok")
  endif()
  add_test(NAME ground_vs_gt
           COMMAND ${GOOD_PYTHON} ${PROJECT_SOURCE_DIR}/tools/eval/eval_ground.py $<TARGET_FILE:good-ground>
                   --data ${GOOD_SHARED_DATA} --check)
  set_tests_properties(ground_vs_gt PROPERTIES SKIP_RETURN_CODE 77 LABELS integration)
  if(TARGET good-kitti)
    # the add stage on the frames with LiDAR: recall up, AP not down, depth error of the hits
    add_test(NAME add_vs_gt
             COMMAND ${GOOD_PYTHON} ${PROJECT_SOURCE_DIR}/tools/eval/eval_add.py $<TARGET_FILE:good-kitti>
                     --data ${GOOD_SHARED_DATA} --check)
    set_tests_properties(add_vs_gt PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 300)
    # good-kitti --layout object on the KITTI object frames: files per frame, per-frame accounting, add only
    # from the frame's own 2D boxes, independent frames, image sizes, refused inputs
    add_test(NAME kitti_object_layout
             COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_kitti_object.py $<TARGET_FILE:good-kitti>
                     ${GOOD_SHARED_DATA})
    set_tests_properties(kitti_object_layout PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 300)
  endif()
  add_test(NAME memory_doc
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_memory_doc.py
                   $<TARGET_FILE:good-memreport> ${PROJECT_SOURCE_DIR}/docs/MEMORY.md)
  set_tests_properties(memory_doc PROPERTIES LABELS unit)
  if(TARGET good-memreport-nusc)
    # the same at good-nusc's capacities (tools/common/nusc_config.h): MEMORY.md's memreport-nusc block
    add_test(NAME memory_doc_nusc
             COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_memory_doc.py
                     $<TARGET_FILE:good-memreport-nusc> ${PROJECT_SOURCE_DIR}/docs/MEMORY.md --block nusc)
    set_tests_properties(memory_doc_nusc PROPERTIES LABELS unit)
  endif()
  if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
    # worst-case stack of every public entry point; fails on recursion or
    # an unbounded frame, or above the budget
    add_test(NAME stack_report
             COMMAND ${GOOD_PYTHON} ${PROJECT_SOURCE_DIR}/tools/verify/stack_report.py ${PROJECT_BINARY_DIR}
                     --max-bytes 4096)
    set_tests_properties(stack_report PROPERTIES LABELS unit)
  endif()
endif()

# NLopt's BOBYQA served by the fixed arena (libgood_nlopt.a, symbols prefixed, allocator renamed):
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

# ---- LCM in and out (issue 6)
if(GOOD_WITH_LCM AND TARGET good_lcm)
  # (good_lcm_types: the generated headers, for the .lcm constants against the C enums)
  good_add_test(test_lcm SOURCES test_lcm.c LIBS good::lcm good_lcm_types LABELS unit)
  set_tests_properties(test_lcm PROPERTIES TIMEOUT 60) # its file:// case starts a thread in LCM
  good_add_test(test_lcm_nomalloc SOURCES test_lcm_nomalloc.c LIBS good::lcm LABELS "unit;nomalloc")
  # the earlier names (good_pipeline.h, good_collector_*) still compile and work
  good_add_test(test_compat SOURCES test_compat.c LIBS good::lcm LABELS unit)
  # the node with the heap counter around each loop iteration (LCM's own calls included)
  add_executable(good-node-heapcheck ${PROJECT_SOURCE_DIR}/examples/node.c ${PROJECT_SOURCE_DIR}/tools/common/cli_args.c)
  target_include_directories(good-node-heapcheck PRIVATE ${PROJECT_SOURCE_DIR}/tools/common)
  target_compile_definitions(good-node-heapcheck PRIVATE GOOD_NODE_HEAP_GUARD)
  target_link_libraries(good-node-heapcheck PRIVATE good::good good::lcm good_test_support)
  good_target_warnings(good-node-heapcheck)
  if(NOT CMAKE_CROSSCOMPILING)
    # kitti2lcm + good-replay + lcm2kitti == good-kitti on sequence 0001 (with its 31 scans), and
    # replay is deterministic
    add_test(NAME lcm_replay_vs_kitti
             COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_lcm_replay.py ${PROJECT_BINARY_DIR}
                     ${GOOD_SHARED_DATA})
    set_tests_properties(lcm_replay_vs_kitti PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 120)
    # the configuration (lib/config, docs/CONFIG.md): every struct field a key, print -> load -> print,
    # a loaded file gives the bytes of the run it was printed from, the shipped kitti_pointrcnn.conf the
    # default's bytes (the bundled log; good-kitti on dev sequences with ../shared/data), a third detector as
    # a config section, the errors and exit codes, the doc table
    if(TARGET good-kitti AND TARGET good-node)
      foreach(_what keys roundtrip doc)
        add_test(NAME config_${_what}
                 COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_config.py ${_what} ${PROJECT_BINARY_DIR}
                         ${PROJECT_SOURCE_DIR})
        set_tests_properties(config_${_what} PROPERTIES LABELS integration TIMEOUT 120)
      endforeach()
      add_test(NAME config_shipped
               COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_config.py data ${PROJECT_BINARY_DIR}
                       ${PROJECT_SOURCE_DIR} ${GOOD_SHARED_DATA})
      set_tests_properties(config_shipped PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 300)
    endif()
    # the node over udpm:// in its own network namespace (root)
    add_test(NAME lcm_node_udpm
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_lcm_node.sh ${PROJECT_BINARY_DIR} ${GOOD_SHARED_DATA})
    set_tests_properties(lcm_node_udpm PROPERTIES SKIP_RETURN_CODE 77 LABELS "integration;nomalloc" TIMEOUT 120
                         RUN_SERIAL TRUE)
    if(GOOD_SANITIZE)
      # the sanitizer build fuses a full-scan frame several times slower: at half speed it lost
      # packets in the kernel's socket buffer (reported as incomplete scans); play at a quarter
      set_tests_properties(lcm_node_udpm PROPERTIES ENVIRONMENT "GOOD_PLAY_SPEED=0.25")
    endif()
    # the Python side (examples/python: publisher -> good-node -> subscriber, the generated good_msg
    # package) in its own network namespace, on the bundled log; and the node's --bus-warmup switch
    if(TARGET good-node AND TARGET good-replay AND TARGET good_lcm_python)
      add_test(NAME lcm_python_udpm
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_lcm_python.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                       ${GOOD_PYTHON})
      set_tests_properties(lcm_python_udpm PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 180
                           RUN_SERIAL TRUE)
      if(GOOD_SANITIZE)
        set_tests_properties(lcm_python_udpm PROPERTIES ENVIRONMENT "GOOD_PLAY_SPEED=0.25")
      endif()
    endif()
  elseif(EXISTS "${PROJECT_SOURCE_DIR}/.venv/bin/python")
    # the cross-built tools under the emulator, on a short sequence (0003, 144 frames)
    string(REPLACE ";" "|" _emu "${CMAKE_CROSSCOMPILING_EMULATOR}")
    add_test(NAME lcm_replay_vs_kitti
             COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/check_lcm_replay.py
                     ${PROJECT_BINARY_DIR} ${GOOD_SHARED_DATA} --seq 0003)
    set_tests_properties(lcm_replay_vs_kitti PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 300
                         ENVIRONMENT "GOOD_EMULATOR=${_emu}")
  endif()
  # ---- fault injection in replay (issue 8): camera / LiDAR dropout, late and out-of-order 2D, clock jumps,
  # a calibration change, an all-NaN sweep, on the bundled log (docs/RELIABILITY.md)
  if(TARGET good-replay AND TARGET lcm2kitti AND EXISTS "${PROJECT_SOURCE_DIR}/.venv/bin/python")
    add_test(NAME replay_faults
             COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/check_faults.py
                     ${PROJECT_BINARY_DIR}
                     ${PROJECT_SOURCE_DIR}/examples/data/kitti_0001/0001_0-149.lcmlog)
    set_tests_properties(replay_faults PROPERTIES LABELS "integration;nomalloc" TIMEOUT 600)
    if(CMAKE_CROSSCOMPILING)
      string(REPLACE ";" "|" _emu "${CMAKE_CROSSCOMPILING_EMULATOR}")
      set_tests_properties(replay_faults PROPERTIES ENVIRONMENT "GOOD_EMULATOR=${_emu}")
    endif()
  endif()
  # ---- pictures and export (issue 15): the README's main command on this build (its PNGs, the timing CSV,
  # the MCAP), and the MCAP read back with the mcap package against the LCM logs (docs/tools.md)
  if(TARGET good-replay AND TARGET lcm2kitti AND NOT CMAKE_CROSSCOMPILING)
    add_test(NAME replay_demo
             COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_demo.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
    set_tests_properties(replay_demo PROPERTIES LABELS integration TIMEOUT 180)
    add_test(NAME lcm2mcap_readback
             COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_mcap.py ${PROJECT_BINARY_DIR}
                     ${PROJECT_SOURCE_DIR}/examples/data/kitti_0001/0001_0-149.lcmlog
                     ${PROJECT_SOURCE_DIR}/examples/data/kitti_0001/training/image_02/0001/000010.jpg)
    set_tests_properties(lcm2mcap_readback PROPERTIES LABELS integration TIMEOUT 120)
  endif()
endif()
# ---- end LCM (issue 6)

# ---- CAN output (issue 7): the DBC files, the bus load, cantools + python-can, the VM round trip
if(TARGET good_can AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME can_dbc_generated COMMAND ${GOOD_PYTHON} ${PROJECT_SOURCE_DIR}/lib/io_can/gen_dbc.py --check)
  set_tests_properties(can_dbc_generated PROPERTIES LABELS unit)
endif()
if(TARGET good-bench-can AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME can_busload_from_dbc
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_can_busload.py $<TARGET_FILE:good-bench-can>)
  set_tests_properties(can_busload_from_dbc PROPERTIES LABELS unit)
endif()
if(TARGET good-kitti AND NOT CMAKE_CROSSCOMPILING)
  # every decoded value of a whole sequence equals the fused object within its scaling step
  add_test(NAME can_dbc_cantools
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_can_dbc.py $<TARGET_FILE:good-kitti>
                   ${GOOD_SHARED_DATA})
  set_tests_properties(can_dbc_cantools PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 300)
  add_test(NAME can_dbc_cantools_truncated
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_can_dbc.py $<TARGET_FILE:good-kitti>
                   ${GOOD_SHARED_DATA} --max-objects 5)
  set_tests_properties(can_dbc_cantools_truncated PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 300)
endif()
if(TARGET good-replay AND NOT CMAKE_CROSSCOMPILING)
  # issue 15: every message of good-replay's CAN output over the bundled log passes the AUTOSAR E2E
  # profile checks of an independent implementation (autosar-e2e), which also catches the injected faults
  add_test(NAME can_e2e_autosar
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_can_e2e.py $<TARGET_FILE:good-replay>)
  set_tests_properties(can_e2e_autosar PROPERTIES LABELS integration TIMEOUT 120)
endif()
if(TARGET good_can_socket AND NOT CMAKE_CROSSCOMPILING AND NOT GOOD_SANITIZE)
  # the sender inside the VM: statically linked (hence not in the sanitizer build), the library's SocketCAN writer
  add_executable(can_vm_node can_vm/node.c)
  target_link_libraries(can_vm_node PRIVATE good::can_socket m)
  target_link_options(can_vm_node PRIVATE -static)
  good_target_warnings(can_vm_node)
  add_test(NAME can_vm_roundtrip
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can_vm/run.sh ${PROJECT_BINARY_DIR} $<TARGET_FILE:can_vm_node>
                   ${GOOD_PYTHON})
  set_tests_properties(can_vm_roundtrip PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 180 RUN_SERIAL TRUE)
endif()
# ---- end CAN (issue 7)

# ---- soak (issue 8): a short version of good-soak (docs/PERFORMANCE.md): 3 passes over 0001 (with its 31
# scans) and 0003 in one process; fails on a heap call per frame, output drift between passes or RSS growth.
# The soak_fault_* runs inject one fault each in pass 2 and must report it (the checks can fail).
if(TARGET good-soak AND NOT CMAKE_CROSSCOMPILING AND NOT GOOD_SANITIZE)
  add_test(NAME soak_short
           COMMAND good-soak --root ${GOOD_SHARED_DATA}/kitti_tracking --seqs 0001,0003 --passes 3 --every 1)
  set_tests_properties(soak_short PROPERTIES SKIP_RETURN_CODE 77 LABELS "integration;nomalloc" TIMEOUT 60)
  foreach(_fault heap drift leak)
    add_test(NAME soak_fault_${_fault}
             COMMAND good-soak --root ${GOOD_SHARED_DATA}/kitti_tracking --seqs 0003 --passes 2 --fault ${_fault})
    set_tests_properties(soak_fault_${_fault} PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 60)
  endforeach()
  # (no ';' in these: PASS_REGULAR_EXPRESSION is a list, and any one item matching passes: "FAILED \\(heap calls;\\)"
  # was the two regexes "FAILED \\(heap calls" and "\\)", so any output with a ')' passed)
  set_tests_properties(soak_fault_heap PROPERTIES PASS_REGULAR_EXPRESSION "FAILED \\(heap calls")
  set_tests_properties(soak_fault_drift PROPERTIES PASS_REGULAR_EXPRESSION "FAILED \\(output drift")
  set_tests_properties(soak_fault_leak PROPERTIES PASS_REGULAR_EXPRESSION "FAILED \\(RSS growth")
endif()
# ---- end soak (issue 8)

# ---- build and package (issue 18): the library beside the system's NLopt, libgood.so, a fresh copy
# A program that links the library and Debian's shared NLopt (NLopt::nlopt) and calls both: the
# refine stage keeps its prefixed copy; 0 heap calls over 20 frames of good_fuser_step, refine ran.
if(NOT GOOD_MINIMAL)
  add_executable(test_consumer_nlopt test_consumer_nlopt.c)
  target_link_libraries(test_consumer_nlopt PRIVATE good::good NLopt::nlopt good_heap_guard ${CMAKE_DL_LIBS} m)
  good_target_warnings(test_consumer_nlopt)
  add_test(NAME test_consumer_nlopt COMMAND test_consumer_nlopt)
  set_tests_properties(test_consumer_nlopt PROPERTIES LABELS "integration;nomalloc;package")
endif()
if(TARGET good_shared)
  # the same program linked with libgood.so (GOOD_SHARED) in place of the static libraries
  add_executable(test_consumer_shared test_consumer_nlopt.c)
  target_compile_definitions(test_consumer_shared PRIVATE GOOD_TEST_SHARED)
  target_link_libraries(test_consumer_shared PRIVATE good::shared NLopt::nlopt good_heap_guard ${CMAKE_DL_LIBS} m)
  good_target_warnings(test_consumer_shared)
  add_test(NAME test_consumer_shared COMMAND test_consumer_shared)
  set_tests_properties(test_consumer_shared PROPERTIES LABELS "integration;nomalloc;package;shared")
endif()
if(NOT CMAKE_CROSSCOMPILING AND NOT GOOD_SANITIZE)
  # a fresh copy of the sources, no preset: host (no toolchain file) and aarch64 (a plain toolchain file
  # that names the compilers and a sysroot) configure and build the library; NLopt is built and
  # prefixed by CMake (tests/check_fresh_build.sh; about a minute on 2 cores)
  add_test(NAME fresh_build COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_fresh_build.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(fresh_build PROPERTIES LABELS "integration;package" TIMEOUT 600 PROCESSORS 2
                       SKIP_RETURN_CODE 77)
endif()
# ---- end build and package (issue 18)
# nuScenes adapters (good-nusc): frames round trip, corner projection, class map, JSON reader
if(TARGET good_nusc_io)
  good_add_test(test_nusc_io SOURCES test_nusc_io.c LIBS good_nusc_io LABELS unit)
endif()
if(TARGET good-nusc AND GOOD_PYTHON)
  # good-nusc on the nuScenes pack and the keyframe: frames, accounting, the submission, the devkit's
  # figures, bad input (docs/NUSCENES.md)
  add_test(NAME nusc_harness
           COMMAND ${GOOD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_nusc.py $<TARGET_FILE:good-nusc> ${GOOD_SHARED_DATA})
  set_tests_properties(nusc_harness PROPERTIES SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 120)
endif()
