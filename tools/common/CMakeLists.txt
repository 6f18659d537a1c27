# SPDX-License-Identifier: MIT
# tools/common: the tool-side libraries that more than one binary (or a test) links. Nothing here is
# a program; nothing here is part of the library a user ships (docs/tools.md).

# The process-wide heap-call counter (interposes the allocator): the no-heap tests, good-soak and
# good-replay --check link it. C++ for operator new / delete.
add_library(good_heap_guard STATIC heap_guard.c heap_guard_new.cpp)
target_include_directories(good_heap_guard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
good_target_cxx_island(good_heap_guard)

# KITTI adapters: calibration, labels, detections, scans, result lines (label_02 <-> LiDAR frame)
add_library(good_kitti_io STATIC kitti_io.c)
target_include_directories(good_kitti_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(good_kitti_io PUBLIC good::core m)
good_target_warnings(good_kitti_io)

# The stage switches and extensions every fusion tool takes (good-kitti, good-replay, good-soak)
add_library(good_fuse_cli STATIC fuse_cli.c)
target_include_directories(good_fuse_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(good_fuse_cli PUBLIC good::good good_kitti_io)
good_target_warnings(good_fuse_cli)

# --can-log FILE / --can IFACE for the fusion tools (good-kitti, good-replay)
add_library(good_can_out STATIC can_out.c)
target_include_directories(good_can_out PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(good_can_out PUBLIC good::can)
if(TARGET good_can_socket)
  target_link_libraries(good_can_out PUBLIC good::can_socket)
  target_compile_definitions(good_can_out PRIVATE GOOD_CAN_OUT_SOCKET=1)
endif()
good_target_warnings(good_can_out)

if(GOOD_WITH_LCM AND TARGET good_lcm)
  # good-replay --fault: rewrites of the LCM event stream (the generated codec decodes and re-encodes)
  add_library(good_lcm_fault STATIC lcm_fault.c)
  target_include_directories(good_lcm_fault PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(good_lcm_fault PUBLIC good::good PRIVATE good_lcm_types)
  good_target_warnings(good_lcm_fault)
endif()
