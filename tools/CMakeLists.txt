# SPDX-License-Identifier: MIT
# tools/: everything that is not the library, its tests or its examples, sorted by role (docs/tools.md):
#   common/  libraries the tools (and tests) link    cli/     one file per command-line program
#   bench/   benchmarks that print figures           eval/    accuracy: evaluators, ladder, plots (Python)
#   verify/  checks of the library's own properties  scripts/ install, build, test, analysis (shell)
# Every program lands in <build>/tools/ whatever its folder, so the paths in the docs stay put.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

add_subdirectory(common)
if(GOOD_BUILD_TOOLS)
  add_subdirectory(cli)
  add_subdirectory(bench)
  add_subdirectory(verify)
endif()
