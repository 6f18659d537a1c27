# SPDX-License-Identifier: MIT
set(GOOD_CORE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/status.c
  ${CMAKE_CURRENT_SOURCE_DIR}/box.c
  ${CMAKE_CURRENT_SOURCE_DIR}/camera.c
  ${CMAKE_CURRENT_SOURCE_DIR}/polygon.c
  ${CMAKE_CURRENT_SOURCE_DIR}/select.c
  CACHE INTERNAL "")

add_library(good_core STATIC ${GOOD_CORE_SOURCES})
add_library(good::core ALIAS good_core)
target_include_directories(good_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
good_library_defaults(good_core)
# errno is never read: let sqrtf compile to one instruction
target_compile_options(good_core PRIVATE -fno-math-errno)
target_link_libraries(good_core PUBLIC m)
