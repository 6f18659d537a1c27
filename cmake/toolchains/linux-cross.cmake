# SPDX-License-Identifier: MIT
# Shared body of the Linux cross toolchains: the including file sets
# GOOD_TRIPLE, GOOD_PROCESSOR, GOOD_QEMU and GOOD_DEB_ARCH. Debian's cross gcc;
# target libraries from Debian multiarch and, for LCM (not multi-arch), from
# the private sysroot that tools/scripts/install-deps.sh unpacks; ctest runs the tests
# through qemu-user.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${GOOD_PROCESSOR})
set(CMAKE_C_COMPILER ${GOOD_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${GOOD_TRIPLE}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${GOOD_TRIPLE})
get_filename_component(GOOD_SRC_ROOT "${CMAKE_CURRENT_LIST_DIR}/../.." ABSOLUTE)
set(GOOD_LCM_SYSROOT "${GOOD_SRC_ROOT}/build/sysroot-lcm-${GOOD_DEB_ARCH}")
set(CMAKE_FIND_ROOT_PATH /usr/${GOOD_TRIPLE} /usr "${GOOD_LCM_SYSROOT}/usr")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(ENV{PKG_CONFIG_LIBDIR}
    "${GOOD_LCM_SYSROOT}/usr/lib/${GOOD_TRIPLE}/pkgconfig:/usr/lib/${GOOD_TRIPLE}/pkgconfig:/usr/share/pkgconfig")
# The loader and libc of the multiarch packages (-L /), not the cross toolchain's
# (/usr/TRIPLE): the multiarch libraries (NLopt, ccd, cmocka, glib) are built
# against that libc, and mixing the cross loader with the multiarch libc made
# pthread_create spin forever (LCM's file:// reader starts a thread). The cross
# toolchain's folder stays on the path for libstdc++, which has no multiarch package here.
set(CMAKE_CROSSCOMPILING_EMULATOR
    "${GOOD_QEMU};-L;/;-E;LD_LIBRARY_PATH=/lib/${GOOD_TRIPLE}:/usr/lib/${GOOD_TRIPLE}:/usr/${GOOD_TRIPLE}/lib:${GOOD_LCM_SYSROOT}/usr/lib/${GOOD_TRIPLE}")
