# SPDX-License-Identifier: MIT
# A user's project: finds the installed good package and builds the quick start against it.
cmake_minimum_required(VERSION 3.20)
project(good_consumer LANGUAGES C)
find_package(good 0.1 REQUIRED CONFIG)
add_executable(consumer ${QUICKSTART})
set_target_properties(consumer PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(consumer PRIVATE good::good)
