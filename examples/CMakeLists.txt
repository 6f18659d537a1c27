# SPDX-License-Identifier: MIT
add_executable(good-quickstart quickstart.c)
target_link_libraries(good-quickstart PRIVATE good::good)
good_target_warnings(good-quickstart)
