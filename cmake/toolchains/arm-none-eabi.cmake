# SPDX-License-Identifier: MIT
# Bare-metal Cortex-M4F / Cortex-R5 with Debian's gcc-arm-none-eabi + newlib.
# Only the `minimal` build (the C99 core, no external library) uses it.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(GOOD_BARE_CPU "cortex-m4" CACHE STRING "-mcpu for the bare-metal build")
set(CMAKE_C_FLAGS_INIT "-mcpu=${GOOD_BARE_CPU} -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffunction-sections -fdata-sections")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
find_program(CMAKE_SIZE arm-none-eabi-size)
