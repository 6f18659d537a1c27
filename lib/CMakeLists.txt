# SPDX-License-Identifier: MIT
add_subdirectory(core)

# good_stage(NAME SOURCES... [DEPS ...]): a static stage library on top of core.
function(good_stage name)
  cmake_parse_arguments(S "" "" "SOURCES;DEPS" ${ARGN})
  add_library(good_${name} STATIC ${S_SOURCES})
  add_library(good::${name} ALIAS good_${name})
  target_include_directories(good_${name} PRIVATE ${PROJECT_SOURCE_DIR}/lib/core ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(good_${name} PUBLIC good_core PRIVATE ${S_DEPS})
  good_library_defaults(good_${name})
  target_compile_options(good_${name} PRIVATE -fno-math-errno)
endfunction()

# match is plain C99 with no external library: part of the bare-metal build too
good_stage(match SOURCES match/match.c)
good_stage(ground SOURCES ground/ground.c)
if(NOT GOOD_MINIMAL)
  good_stage(refine SOURCES refine/refine.c refine/nlopt_arena.c DEPS good::nlopt_arena_lib)
  target_include_directories(good_refine PRIVATE ${PROJECT_SOURCE_DIR}/lib/refine)
  good_stage(pipeline SOURCES pipeline/pipeline.c DEPS good_match good_refine)
  target_link_libraries(good_pipeline PUBLIC good_match good_refine)
endif()

# The umbrella: everything a user links.
add_library(good INTERFACE)
add_library(good::good ALIAS good)
target_link_libraries(good INTERFACE good_core good_ground)
if(NOT GOOD_MINIMAL)
  target_link_libraries(good INTERFACE good_pipeline)
endif()
