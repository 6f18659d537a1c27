/* SPDX-License-Identifier: MIT */
#ifndef GOOD_TEST_H
#define GOOD_TEST_H
/* Shared test helpers: cmocka includes, double tolerances, a deterministic RNG. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

/* cmocka 1.1.5's assert_float_equal casts to float: use this for doubles. */
#define good_assert_near_d(a, b, eps) good_assert_near_d_((double)(a), (double)(b), (double)(eps), __FILE__, __LINE__)
static inline void good_assert_near_d_(double a, double b, double eps, const char *file, int line)
{
    if (!(fabs(a - b) <= eps)) {
        print_error("%s:%d: %.17g != %.17g (tolerance %.3g)\n", file, line, a, b, eps);
        _fail(file, line);
    }
}

/* xorshift64*: the same sequence on every machine */
typedef struct good_rng {
    uint64_t s;
} good_rng_t;
static inline double good_rng_uniform(good_rng_t *r, double lo, double hi)
{
    uint64_t x = r->s;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    r->s = x;
    return lo + (hi - lo) * (double)((x * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}
#endif /* GOOD_TEST_H */
