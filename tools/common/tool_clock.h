/* SPDX-License-Identifier: MIT */
#ifndef GOOD_TOOLS_TOOL_CLOCK_H
#define GOOD_TOOLS_TOOL_CLOCK_H
/* The tools' monotonic clock in microseconds, with the signature of good_fuser_config_t::clock_us and
 * good_lcm_io_t::clock_us (the includer defines _POSIX_C_SOURCE >= 199309L for clock_gettime). */
#include <stdint.h>
#include <time.h>

static inline int64_t tool_clock_us(void *ctx)
{
    struct timespec ts;
    (void)ctx;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

#endif
