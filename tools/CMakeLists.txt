# SPDX-License-Identifier: MIT
add_executable(good-iou good_iou.c)
target_link_libraries(good-iou PRIVATE good::core)
good_target_warnings(good-iou)

# Geometry benchmark: this kernel against Boost.Geometry on the same pairs
# (Shapely is timed by tools/bench_iou.py in the same run).
add_executable(good-bench-iou bench_iou.cpp)
target_link_libraries(good-bench-iou PRIVATE good::core)
if(Boost_FOUND)
  target_link_libraries(good-bench-iou PRIVATE Boost::headers)
  target_compile_definitions(good-bench-iou PRIVATE GOOD_HAVE_BOOST_GEOMETRY=1)
endif()
# -Wno-psabi: the ABI notes that 32-bit ARM builds print for std::vector in Boost
target_compile_options(good-bench-iou PRIVATE -O2 -Wno-psabi -DBOOST_ALLOW_DEPRECATED_HEADERS)

# Memory report: capacities and the bytes of every public state struct.
add_executable(good-memreport memreport.c)
target_link_libraries(good-memreport PRIVATE good::good)
good_target_warnings(good-memreport)

# KITTI adapters and the fusion harness
add_library(good_kitti_io STATIC kitti_io.c)
target_include_directories(good_kitti_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(good_kitti_io PUBLIC good::core m)
good_target_warnings(good_kitti_io)

# The stage switches and extensions every fusion tool takes (good-kitti, good-replay)
add_library(good_fuse_cli STATIC fuse_cli.c)
target_include_directories(good_fuse_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(good_fuse_cli PUBLIC good::good good_kitti_io)
good_target_warnings(good_fuse_cli)

add_executable(good-kitti good_kitti.c)
target_link_libraries(good-kitti PRIVATE good::good good_kitti_io good_fuse_cli)
good_target_warnings(good-kitti)

add_executable(good-bench-fusion bench_fusion.c)
target_link_libraries(good-bench-fusion PRIVATE good::good good_kitti_io)
good_target_warnings(good-bench-fusion)

add_executable(good-multicam multicam.c)
target_link_libraries(good-multicam PRIVATE good::good m)
good_target_warnings(good-multicam)

add_executable(good-ground good_ground.c)
target_link_libraries(good-ground PRIVATE good::ground)
good_target_warnings(good-ground)

# ---- LCM in and out (issue 6)
if(GOOD_WITH_LCM AND TARGET good_io_lcm)
  # KITTI -> LCM log, the fusion over an LCM log, LCM log -> KITTI results
  add_executable(kitti2lcm kitti2lcm.c)
  target_link_libraries(kitti2lcm PRIVATE good::io_lcm good_kitti_io)
  good_target_warnings(kitti2lcm)
  add_executable(good-replay good_replay.c lcm_fault.c)
  # good_lcm_types: the generated codec, for the fault injection's rewrites; the heap guard for --check
  target_link_libraries(good-replay PRIVATE good::good good::io_lcm good_fuse_cli good_lcm_types good_test_support)
  good_target_warnings(good-replay)
  add_executable(lcm2kitti lcm2kitti.c)
  target_link_libraries(lcm2kitti PRIVATE good::good good::io_lcm good_kitti_io)
  good_target_warnings(lcm2kitti)
endif()
# ---- end LCM (issue 6)

# Tracker benchmark (issue 5): us per frame at 16 / 64 / GOOD_MAX_TRACKS tracks, a KITTI sequence, and the
# Python AB3DMOT-equivalent timed in the same run (--ref-cmd)
add_executable(good-bench-track bench_track.c)
target_link_libraries(good-bench-track PRIVATE good::track good_kitti_io)
good_target_warnings(good-bench-track)

# ---- CAN output (issue 7): --can-log FILE / --can IFACE for the fusion tools (good-kitti, good-replay)
add_library(good_can_out STATIC can_out.c)
target_include_directories(good_can_out PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(good_can_out PUBLIC good::can)
if(TARGET good_can_socket)
  target_link_libraries(good_can_out PUBLIC good::can_socket)
  target_compile_definitions(good_can_out PRIVATE GOOD_CAN_OUT_SOCKET=1)
endif()
good_target_warnings(good_can_out)
target_link_libraries(good-kitti PRIVATE good_can_out)
if(TARGET good-replay)
  target_link_libraries(good-replay PRIVATE good_can_out)
endif()
# CAN encode benchmark (us per frame at the maximum object count) and the bus load from the layout
add_executable(good-bench-can bench_can.c)
target_link_libraries(good-bench-can PRIVATE good::can)
good_target_warnings(good-bench-can)

# Ground grid and add stage benchmark (issue 4)
add_executable(good-bench-add bench_add.c)
target_link_libraries(good-bench-add PRIVATE good::good good_kitti_io)
good_target_warnings(good-bench-add)

# Soak (issue 8): every development sequence replayed N times in one process through the fuser and the
# tracker; heap calls per frame (the tests' heap guard), resident memory and the output hash per pass
if(GOOD_BUILD_TESTS)
  add_executable(good-soak soak.c)
  target_link_libraries(good-soak PRIVATE good::good good_kitti_io good_fuse_cli good_test_support)
  # --callgrind: valgrind's client requests (header from Debian's valgrind, for the target if it has one)
  include(CheckIncludeFile)
  check_include_file(valgrind/callgrind.h GOOD_HAVE_CALLGRIND_H)
  if(GOOD_HAVE_CALLGRIND_H)
    target_compile_definitions(good-soak PRIVATE GOOD_HAVE_CALLGRIND)
  endif()
  good_target_warnings(good-soak)
endif()
