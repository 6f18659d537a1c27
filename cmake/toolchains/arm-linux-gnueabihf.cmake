# SPDX-License-Identifier: MIT
# 32-bit ARM Linux, hard float (Debian's gcc-arm-linux-gnueabihf, :armhf libraries, qemu-arm).
set(GOOD_TRIPLE arm-linux-gnueabihf)
set(GOOD_PROCESSOR armv7)
set(GOOD_QEMU qemu-arm-static)
set(GOOD_DEB_ARCH armhf)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)
