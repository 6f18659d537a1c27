# SPDX-License-Identifier: MIT
add_executable(good-quickstart quickstart.c)
target_link_libraries(good-quickstart PRIVATE good::good)
good_target_warnings(good-quickstart)

# ---- LCM in and out (issue 6)
if(GOOD_WITH_LCM AND TARGET good_lcm)
  # the LCM node as firmware runs it (subscribe, fuse, track, publish; clean shutdown)
  add_executable(good-node node.c)
  target_link_libraries(good-node PRIVATE good::good good::lcm)
  good_target_warnings(good-node)
endif()
# ---- end LCM (issue 6)
