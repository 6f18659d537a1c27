# SPDX-License-Identifier: MIT
# good_target_warnings(tgt): the project's warning set (littlefs / PX4 lists).
# GOOD_WERROR turns warnings into errors (on in CI via the presets).
function(good_target_warnings tgt)
  set(c_flags -Wall -Wextra -pedantic -Wmissing-prototypes -Wstrict-prototypes -Wshadow
      -Wconversion -Wdouble-promotion -Wfloat-equal -Wcast-qual -Wundef -Wvla)
  set(cxx_flags -Wall -Wextra -pedantic -Wshadow -Wconversion -Wdouble-promotion
      -Wfloat-equal -Wcast-qual -Wundef -Wvla -Wold-style-cast)
  target_compile_options(${tgt} PRIVATE
    $<$<COMPILE_LANGUAGE:C>:${c_flags}>
    $<$<COMPILE_LANGUAGE:CXX>:${cxx_flags}>)
  if(GOOD_WERROR)
    target_compile_options(${tgt} PRIVATE -Werror)
  endif()
endfunction()

# good_target_stack_usage(tgt): per-function stack sizes and call graphs
# (.su / .ci next to the objects), read by tools/verify/stack_report.py.
function(good_target_stack_usage tgt)
  if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${tgt} PRIVATE -fstack-usage -fcallgraph-info=su)
  endif()
endfunction()

# The C++ islands: no exceptions, no RTTI.
function(good_target_cxx_island tgt)
  target_compile_options(${tgt} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
endfunction()
