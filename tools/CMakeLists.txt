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
