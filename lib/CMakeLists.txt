# SPDX-License-Identifier: MIT
add_subdirectory(core)

# The umbrella: everything a user links.
add_library(good INTERFACE)
add_library(good::good ALIAS good)
target_link_libraries(good INTERFACE good_core)
