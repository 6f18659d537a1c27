# SPDX-License-Identifier: MIT
# libFuzzer harnesses (the `fuzz` preset: clang, ASan + UBSan, GOOD_FUZZ=ON).
# ctest replays every seed and regression input, then fuzzes each harness
# briefly (tools/verify/fuzz.py); long runs: tools/verify/fuzz.py --time / --runs (docs/RELIABILITY.md).
set(GOOD_FUZZ_HARNESSES fuzz_lcm fuzz_assembly fuzz_step)
foreach(h ${GOOD_FUZZ_HARNESSES})
  add_executable(${h} ${h}.c)
  target_link_libraries(${h} PRIVATE good_fuser good_track good_lcm m)
  target_include_directories(${h} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  good_target_warnings(${h})
  target_compile_options(${h} PRIVATE -fsanitize=fuzzer -Wno-float-equal)
  target_link_options(${h} PRIVATE -fsanitize=fuzzer)
endforeach()

# The seed writer (a plain program): fuzz-seeds LOG OUTDIR
add_executable(fuzz-seeds fuzz_seeds.c)
target_link_libraries(fuzz-seeds PRIVATE good_fuser good_lcm good_lcm_types PkgConfig::LCM m)
target_include_directories(fuzz-seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_fuzz_py ${PROJECT_SOURCE_DIR}/tools/verify/fuzz.py)
# every committed seed and regression input, once (a finding fixed stays fixed)
add_test(NAME fuzz_replay COMMAND ${Python3_EXECUTABLE} ${_fuzz_py} --bin $<TARGET_FILE_DIR:fuzz_step>
         --replay-only)
# the seeds committed equal what fuzz-seeds writes from the bundled log
add_test(NAME fuzz_seeds_current COMMAND ${Python3_EXECUTABLE} ${_fuzz_py} --bin $<TARGET_FILE_DIR:fuzz_step>
         --check-seeds ${PROJECT_SOURCE_DIR}/examples/data/kitti_0001/0001_0-149.lcmlog)
# each harness fuzzed briefly from its corpus, fixed seed
add_test(NAME fuzz_brief COMMAND ${Python3_EXECUTABLE} ${_fuzz_py} --bin $<TARGET_FILE_DIR:fuzz_step>
         --runs 30000 --seed 1 --work ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(fuzz_replay fuzz_seeds_current fuzz_brief PROPERTIES LABELS fuzz)

# cppcheck (+ its MISRA C:2012 addon against tools/scripts/misra_baseline.txt) and clang-tidy over the library
# (docs/STATIC_ANALYSIS.md): this build has clang's compile_commands.json
add_test(NAME static_analysis COMMAND bash ${PROJECT_SOURCE_DIR}/tools/scripts/static_analysis.sh ${PROJECT_BINARY_DIR})
set_tests_properties(static_analysis PROPERTIES LABELS static TIMEOUT 600)
