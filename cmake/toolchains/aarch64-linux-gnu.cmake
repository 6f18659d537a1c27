# SPDX-License-Identifier: MIT
# aarch64 Linux (Debian's gcc-aarch64-linux-gnu, :arm64 libraries, qemu-aarch64).
set(GOOD_TRIPLE aarch64-linux-gnu)
set(GOOD_PROCESSOR aarch64)
set(GOOD_QEMU qemu-aarch64-static)
set(GOOD_DEB_ARCH arm64)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)
