/* SPDX-License-Identifier: MIT */
/*
 * NLopt's BOBYQA served by the fixed arena (lib/refine/nlopt_arena.c) through
 * libgood_nlopt.a, whose malloc / calloc / realloc / free are renamed: zero
 * heap calls per optimize, measured by the process-wide heap guard.
 *
 * Two executables from this file:
 *   test_nlopt_arena          linked with libgood_nlopt.a + nlopt_arena.c
 *   test_nlopt_arena_control  built with -DGOOD_TEST_NLOPT_CONTROL, linked with
 *                             Debian's shared libnlopt (-lnlopt, not renamed):
 *                             the same loop must show heap calls, so that the
 *                             zero above is a measured zero.
 */
#define _POSIX_C_SOURCE 200112L /* clock_gettime */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef GOOD_TEST_NLOPT_CONTROL
#include "good_nlopt_prefix.h" /* the library's NLopt: its symbols are prefixed good_nl_ */
#endif
#include <nlopt.h>

#include "heap_guard.h"
#ifndef GOOD_TEST_NLOPT_CONTROL
#include "nlopt_arena.h"
#endif

#define N 7u
#define LOOPS 1000u

/* ---------------------------------------------------------------- problem */

typedef struct problem {
    double c[N]; /* the minimum */
    unsigned evals;
} problem_t;

/* a shifted, weighted quadratic with one coupling term; minimum 0 at c */
static double objective(unsigned n, const double *x, double *grad, void *data)
{
    problem_t *p = (problem_t *)data;
    double f = 0.0;
    unsigned i;
    (void)grad; /* derivative-free */
    for (i = 0; i < n; ++i) {
        double d = x[i] - p->c[i];
        f += (1.0 + (double)i) * d * d;
    }
    f += 0.5 * (x[0] - p->c[0]) * (x[1] - p->c[1]);
    p->evals++;
    return f;
}

/* deterministic pseudo-random numbers in [-1, 1) */
static uint32_t g_rng = 12345u;
static double rnd(void)
{
    g_rng = g_rng * 1664525u + 1013904223u;
    return (double)(g_rng >> 8) / 8388608.0 - 1.0;
}

static double g_lb[N], g_ub[N], g_dx[N];

static void set_frame(problem_t *p, double *x)
{
    unsigned i;
    for (i = 0; i < N; ++i) {
        p->c[i] = rnd();
        x[i] = 1.5 * rnd();
        g_lb[i] = -2.0;
        g_ub[i] = 2.0;
        g_dx[i] = 0.5;
    }
}

static double now_s(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* nlopt_create + the setup refine does once at init */
static nlopt_opt make_opt(problem_t *p, int with_step, int maxeval)
{
    nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, N);
    unsigned i;
    if (opt == NULL) {
        return NULL;
    }
    for (i = 0; i < N; ++i) {
        g_lb[i] = -2.0;
        g_ub[i] = 2.0;
        g_dx[i] = 0.5;
    }
    if (nlopt_set_lower_bounds(opt, g_lb) != NLOPT_SUCCESS || nlopt_set_upper_bounds(opt, g_ub) != NLOPT_SUCCESS
        || (with_step && nlopt_set_initial_step(opt, g_dx) != NLOPT_SUCCESS)
        || nlopt_set_maxeval(opt, maxeval) != NLOPT_SUCCESS || nlopt_set_xtol_rel(opt, 1e-8) != NLOPT_SUCCESS
        || nlopt_set_min_objective(opt, objective, p) != NLOPT_SUCCESS) {
        nlopt_destroy(opt);
        return NULL;
    }
    return opt;
}

/* the per-box calls: bounds and step overwrite NLopt's arrays in place */
static nlopt_result run_once(nlopt_opt opt, double *x, double *f)
{
    if (nlopt_set_lower_bounds(opt, g_lb) != NLOPT_SUCCESS || nlopt_set_upper_bounds(opt, g_ub) != NLOPT_SUCCESS
        || nlopt_set_initial_step(opt, g_dx) != NLOPT_SUCCESS) {
        return NLOPT_FAILURE;
    }
    return nlopt_optimize(opt, x, f);
}

static double max_err(const problem_t *p, const double *x)
{
    double e = 0.0;
    unsigned i;
    for (i = 0; i < N; ++i) {
        double d = fabs(x[i] - p->c[i]);
        e = d > e ? d : e;
    }
    return e;
}

#ifndef GOOD_TEST_NLOPT_CONTROL
/* ------------------------------------------------------- with the arena */

static unsigned char g_buf[GOOD_NLOPT_ARENA_BYTES(N)];

/* the heap guard is live in this executable: a direct malloc is counted */
static void test_guard_counts(void **state)
{
    good_heap_counts_t c;
    void *volatile q;
    (void)state;
    good_heap_guard_begin();
    q = malloc(32);
    free(q);
    c = good_heap_guard_end();
    assert_int_equal(good_heap_calls(&c), 2);
}

static void test_allocator(void **state)
{
    good_nlopt_arena_t a;
    unsigned char *p, *q, *r;
    unsigned i;
    (void)state;
    assert_int_equal(good_nlopt_arena_init(&a, g_buf + 3, 4096), 0); /* unaligned buffer */
    assert_int_equal(good_nlopt_arena_init(&a, g_buf, GOOD_NLOPT_ARENA_MIN_BYTES - 1u), -1);
    assert_int_equal(good_nlopt_arena_init(&a, g_buf + 3, 4096), 0);
    assert_null(good_nlopt_malloc(8)); /* nothing bound */
    assert_null(good_nlopt_arena_bind(&a));
    p = good_nlopt_malloc(10);
    assert_non_null(p);
    assert_int_equal((uintptr_t)p % GOOD_NLOPT_ARENA_ALIGN, 0);
    memset(p, 0xAB, 10);
    q = good_nlopt_calloc(5, 8);
    for (i = 0; i < 40; ++i) {
        assert_int_equal(q[i], 0);
    }
    memset(q, 0xCD, 40);
    r = good_nlopt_realloc(q, 200); /* the newest block grows in place */
    assert_ptr_equal(r, q);
    r = good_nlopt_realloc(p, 100); /* an older one moves, with its bytes */
    assert_ptr_not_equal(r, p);
    for (i = 0; i < 10; ++i) {
        assert_int_equal(r[i], 0xAB);
    }
    good_nlopt_free(r);
    assert_int_equal(a.n_alloc, 3);
    assert_int_equal(a.n_free, 1);
    assert_null(good_nlopt_malloc(a.cap)); /* exhausted */
    assert_int_equal(a.n_fail, 1);
    assert_null(good_nlopt_calloc(SIZE_MAX / 2u, 4)); /* overflow */
    assert_int_equal(a.n_fail, 2);
    good_nlopt_arena_keep(&a);
    p = good_nlopt_malloc(16);
    assert_int_equal(good_nlopt_arena_call_bytes(&a), 32);
    good_nlopt_arena_reset(&a);
    assert_int_equal(good_nlopt_arena_call_bytes(&a), 0);
    assert_ptr_equal(good_nlopt_malloc(16), p); /* the same bytes again */
    /* exhausted main region: only realloc may use the message reserve */
    assert_non_null(good_nlopt_malloc(a.cap - a.used - 16u));
    assert_null(good_nlopt_malloc(1));
    p = good_nlopt_realloc(NULL, 100); /* a new message */
    assert_non_null(p);
    assert_true(p >= a.rsv && p < a.rsv + a.rsv_cap);
    q = good_nlopt_realloc(p, 300); /* the reserve's newest block grows in place */
    assert_ptr_equal(q, p);
    q = good_nlopt_realloc(r, 150); /* an older block moves (into the reserve) */
    assert_non_null(q);
    assert_true(q >= a.rsv && q < a.rsv + a.rsv_cap);
    assert_int_equal(q[0], 0xAB);
    assert_int_equal(a.n_reserve, 2);
    assert_null(good_nlopt_realloc(NULL, 200)); /* the reserve is full too */
    good_nlopt_arena_unbind();
    assert_null(good_nlopt_arena_bound());
}

/* create + setup in the arena; returns the bytes they took */
static nlopt_opt setup_in(good_nlopt_arena_t *a, unsigned char *buf, size_t cap, problem_t *p, int with_step,
                          int maxeval, size_t *bytes, size_t *n_alloc)
{
    nlopt_opt opt;
    good_heap_counts_t c;
    assert_int_equal(good_nlopt_arena_init(a, buf, cap), 0);
    good_nlopt_arena_bind(a);
    good_heap_guard_begin();
    opt = make_opt(p, with_step, maxeval);
    c = good_heap_guard_end();
    good_nlopt_arena_keep(a);
    good_nlopt_arena_unbind();
    assert_non_null(opt);
    assert_int_equal(good_heap_calls(&c), 0);
    *bytes = a->used;
    *n_alloc = a->n_alloc;
    return opt;
}

static void test_setup(void **state)
{
    good_nlopt_arena_t a;
    problem_t p;
    size_t bytes, n;
    nlopt_opt opt;
    size_t opt_struct;
    (void)state;
    memset(&p, 0, sizeof p);
    opt = setup_in(&a, g_buf, sizeof g_buf, &p, 1, 100, &bytes, &n);
    /* the first block is the opt object: its header holds sizeof(struct nlopt_opt_s) */
    memcpy(&opt_struct, a.buf, sizeof opt_struct);
    print_message("setup (create + bounds + step + maxeval + xtol + objective): %zu blocks, %zu bytes "
                  "(sizeof(struct nlopt_opt_s) = %zu); GOOD_NLOPT_ARENA_SETUP_BYTES(7) = %zu\n",
                  n, bytes, opt_struct, (size_t)GOOD_NLOPT_ARENA_SETUP_BYTES(N));
    assert_int_equal(n, 4); /* opt, lb, ub, dx */
    assert_true(bytes <= GOOD_NLOPT_ARENA_SETUP_BYTES(N));
    assert_true(opt_struct <= GOOD_NLOPT_OPT_STRUCT_BYTES);
    nlopt_destroy(opt); /* frees are no-ops: nothing to bind */
}

/* run LOOPS optimizations; the figures of the loop */
typedef struct loop_figures {
    size_t heap_calls, n_alloc, n_fail, call_peak;
    double worst_err, worst_f, s_per_call, evals_per_call;
    int all_ok;
} loop_figures_t;

static loop_figures_t run_loop(good_nlopt_arena_t *a, nlopt_opt opt, problem_t *p, unsigned loops)
{
    loop_figures_t r;
    good_heap_counts_t c;
    size_t alloc0 = a->n_alloc, fail0 = a->n_fail;
    double x[N], f, t0;
    unsigned k;
    memset(&r, 0, sizeof r);
    r.all_ok = 1;
    p->evals = 0;
    t0 = now_s();
    good_heap_guard_begin();
    for (k = 0; k < loops; ++k) {
        nlopt_result res;
        double e;
        set_frame(p, x);
        good_nlopt_arena_reset(a);
        good_nlopt_arena_bind(a);
        res = run_once(opt, x, &f);
        good_nlopt_arena_unbind();
        if (good_nlopt_arena_call_bytes(a) > r.call_peak) {
            r.call_peak = good_nlopt_arena_call_bytes(a);
        }
        if (res < 0) {
            r.all_ok = 0;
        }
        e = max_err(p, x);
        r.worst_err = e > r.worst_err ? e : r.worst_err;
        r.worst_f = f > r.worst_f ? f : r.worst_f;
    }
    c = good_heap_guard_end();
    r.s_per_call = (now_s() - t0) / (double)loops;
    r.evals_per_call = (double)p->evals / (double)loops;
    r.heap_calls = good_heap_calls(&c);
    r.n_alloc = a->n_alloc - alloc0;
    r.n_fail = a->n_fail - fail0;
    return r;
}

static void test_loop_zero_heap(void **state)
{
    good_nlopt_arena_t a;
    problem_t p;
    size_t bytes, n;
    nlopt_opt opt;
    loop_figures_t r;
    (void)state;
    memset(&p, 0, sizeof p);
    opt = setup_in(&a, g_buf, sizeof g_buf, &p, 1, 100, &bytes, &n);
    r = run_loop(&a, opt, &p, LOOPS);
    print_message("renamed NLopt, %u x BOBYQA n=7 maxeval=100: heap calls %zu, arena blocks/optimize %.2f, "
                  "fails %zu, peak bytes/optimize %zu (arena peak %zu of %zu incl. setup %zu), worst |x-c| %.2e, "
                  "worst f %.2e, %.1f evals, %.1f us/optimize\n",
                  LOOPS, r.heap_calls, (double)r.n_alloc / (double)LOOPS, r.n_fail, r.call_peak, a.peak, a.cap,
                  bytes, r.worst_err, r.worst_f, r.evals_per_call, 1e6 * r.s_per_call);
    assert_true(r.all_ok);
    assert_int_equal(r.heap_calls, 0);
    assert_int_equal(r.n_alloc, 5u * LOOPS); /* s, xs, sxl, sxu, workspace */
    assert_int_equal(r.n_fail, 0);
    assert_true(r.call_peak <= GOOD_NLOPT_ARENA_CALL_BYTES(N));
    assert_true(r.worst_err < 1e-4);
    assert_true(r.worst_f < 1e-8);
    nlopt_destroy(opt);
}

static void test_timing(void **state)
{
    static const int maxevals[2] = {50, 100};
    unsigned i;
    (void)state;
    for (i = 0; i < 2u; ++i) {
        good_nlopt_arena_t a;
        problem_t p;
        size_t bytes, n;
        nlopt_opt opt;
        loop_figures_t r;
        memset(&p, 0, sizeof p);
        opt = setup_in(&a, g_buf, sizeof g_buf, &p, 1, maxevals[i], &bytes, &n);
        assert_int_equal(nlopt_set_xtol_rel(opt, 1e-14), NLOPT_SUCCESS); /* run to maxeval */
        r = run_loop(&a, opt, &p, LOOPS / 2u);
        print_message("timing n=7 maxeval=%d: %.1f evals, %.1f us/optimize, heap calls %zu\n", maxevals[i],
                      r.evals_per_call, 1e6 * r.s_per_call, r.heap_calls);
        assert_int_equal(r.heap_calls, 0);
        nlopt_destroy(opt);
    }
}

/* no initial step: NLopt allocates a default one per call (a 6th block) */
static void test_default_step(void **state)
{
    good_nlopt_arena_t a;
    problem_t p;
    size_t bytes, n;
    nlopt_opt opt;
    (void)state;
    memset(&p, 0, sizeof p);
    opt = setup_in(&a, g_buf, sizeof g_buf, &p, 0, 100, &bytes, &n);
    assert_int_equal(n, 3); /* opt, lb, ub */
    /* (run_once would set a step: call nlopt_optimize directly) */
    {
        good_heap_counts_t c;
        double x[N], f;
        unsigned k;
        size_t alloc0 = a.n_alloc, peak = 0;
        good_heap_guard_begin();
        for (k = 0; k < 100u; ++k) {
            set_frame(&p, x);
            good_nlopt_arena_reset(&a);
            good_nlopt_arena_bind(&a);
            assert_true(nlopt_optimize(opt, x, &f) > 0);
            good_nlopt_arena_unbind();
            peak = good_nlopt_arena_call_bytes(&a) > peak ? good_nlopt_arena_call_bytes(&a) : peak;
        }
        c = good_heap_guard_end();
        print_message("no initial step: %.2f blocks/optimize, peak %zu bytes, heap calls %zu\n",
                      (double)(a.n_alloc - alloc0) / 100.0, peak, good_heap_calls(&c));
        assert_int_equal(a.n_alloc - alloc0, 6u * 100u);
        assert_int_equal(good_heap_calls(&c), 0);
        assert_true(peak <= GOOD_NLOPT_ARENA_CALL_BYTES(N));
    }
    nlopt_destroy(opt);
}

/* lb[i] == ub[i]: NLopt optimizes a reduced copy of the problem */
static void test_equal_bounds(void **state)
{
    good_nlopt_arena_t a;
    problem_t p;
    size_t bytes, n, alloc0, peak = 0;
    nlopt_opt opt;
    good_heap_counts_t c;
    double x[N], f;
    unsigned k;
    (void)state;
    memset(&p, 0, sizeof p);
    opt = setup_in(&a, g_buf, sizeof g_buf, &p, 1, 200, &bytes, &n);
    alloc0 = a.n_alloc;
    good_heap_guard_begin();
    for (k = 0; k < 100u; ++k) {
        nlopt_result res;
        set_frame(&p, x);
        g_lb[3] = g_ub[3] = p.c[3];
        x[3] = p.c[3];
        good_nlopt_arena_reset(&a);
        good_nlopt_arena_bind(&a);
        res = run_once(opt, x, &f);
        good_nlopt_arena_unbind();
        assert_true(res > 0);
        assert_true(max_err(&p, x) < 1e-4);
        peak = good_nlopt_arena_call_bytes(&a) > peak ? good_nlopt_arena_call_bytes(&a) : peak;
    }
    c = good_heap_guard_end();
    print_message("lb[3] == ub[3]: %.2f blocks/optimize, peak %zu bytes (GOOD_NLOPT_ARENA_CALL_BYTES(7) = %zu), "
                  "heap calls %zu\n",
                  (double)(a.n_alloc - alloc0) / 100.0, peak, (size_t)GOOD_NLOPT_ARENA_CALL_BYTES(N),
                  good_heap_calls(&c));
    assert_int_equal(good_heap_calls(&c), 0);
    assert_true(peak <= GOOD_NLOPT_ARENA_CALL_BYTES(N));
    nlopt_destroy(opt);
}

/* Too small an arena: NLOPT_OUT_OF_MEMORY, no crash, no heap. The opt lives
 * in a setup arena; the call gets a second, small arena of `cap` bytes. */
static nlopt_result call_with_cap(nlopt_opt opt, problem_t *p, size_t cap, int pin5, good_nlopt_arena_t *small,
                                  good_heap_counts_t *c)
{
    static unsigned char small_buf[GOOD_NLOPT_ARENA_BYTES(N)];
    double x[N], f;
    nlopt_result res;
    set_frame(p, x);
    if (pin5) {
        x[5] = 0.0; /* lb[5] == ub[5] == 0 */
    }
    assert_int_equal(good_nlopt_arena_init(small, small_buf, cap), 0);
    good_heap_guard_begin();
    good_nlopt_arena_bind(small);
    res = nlopt_optimize(opt, x, &f);
    good_nlopt_arena_unbind();
    *c = good_heap_guard_end();
    return res;
}

static void test_out_of_memory(void **state)
{
    static unsigned char buf2[GOOD_NLOPT_ARENA_BYTES(N)];
    good_nlopt_arena_t a, a2, small;
    problem_t p;
    size_t bytes, n, cap;
    nlopt_opt opt, opt_nostep;
    good_heap_counts_t c;
    nlopt_result res;
    unsigned n_oom = 0, n_ok = 0, mode;
    (void)state;
    memset(&p, 0, sizeof p);
    opt = setup_in(&a, g_buf, sizeof g_buf, &p, 1, 100, &bytes, &n);
    opt_nostep = setup_in(&a2, buf2, sizeof buf2, &p, 0, 100, &bytes, &n);

    /* 1 KiB: s, xs, sxl, sxu fit, the workspace does not */
    res = call_with_cap(opt, &p, 1024, 0, &small, &c);
    print_message("1 KiB call arena: result %d, message \"%s\", blocks %zu, fails %zu, heap calls %zu\n", (int)res,
                  nlopt_get_errmsg(opt) ? nlopt_get_errmsg(opt) : "", small.n_alloc, small.n_fail,
                  good_heap_calls(&c));
    assert_int_equal(res, NLOPT_OUT_OF_MEMORY);
    assert_int_equal(small.n_alloc, 4);
    assert_int_equal(small.n_fail, 1);
    assert_int_equal(good_heap_calls(&c), 0);

    /* no arena bound at all (initial step set: BOBYQA fails without a message) */
    {
        double x[N], f;
        set_frame(&p, x);
        good_heap_guard_begin();
        res = nlopt_optimize(opt, x, &f);
        c = good_heap_guard_end();
        print_message("no arena bound: result %d, heap calls %zu\n", (int)res, good_heap_calls(&c));
        assert_int_equal(res, NLOPT_OUT_OF_MEMORY);
        assert_int_equal(good_heap_calls(&c), 0);
    }

    /* Every failure point: with an initial step, without, and with lb == ub.
     * With lb == ub, NLopt 2.7.1 first copies the opt (nlopt_copy), which does
     * not survive a failing malloc: it writes through the NULL it got for the
     * object (no check) or for lb / ub (it checks the source's pointers
     * instead), so that sweep starts where the object, lb and ub fit (an arena
     * sized by GOOD_NLOPT_ARENA_BYTES always has room for them). */
    for (mode = 0; mode < 3u; ++mode) {
        nlopt_opt o = mode == 1u ? opt_nostep : opt;
        double lb[N], ub[N];
        unsigned i;
        for (i = 0; i < N; ++i) {
            lb[i] = -2.0;
            ub[i] = 2.0;
        }
        if (mode == 2u) {
            lb[5] = ub[5] = 0.0;
        }
        good_nlopt_arena_bind(&a); /* setters: bound, in case of an error message */
        assert_int_equal(nlopt_set_lower_bounds(o, lb), NLOPT_SUCCESS);
        assert_int_equal(nlopt_set_upper_bounds(o, ub), NLOPT_SUCCESS);
        good_nlopt_arena_unbind();
        cap = GOOD_NLOPT_ARENA_MIN_BYTES;
        if (mode == 2u) {
            cap += GOOD_NLOPT_ARENA_BLOCK(GOOD_NLOPT_OPT_STRUCT_BYTES) + 2u * GOOD_NLOPT_ARENA_VEC(N);
        }
        for (; cap <= GOOD_NLOPT_ARENA_BYTES(N); cap += 16u) {
            res = call_with_cap(o, &p, cap, mode == 2u, &small, &c);
            assert_int_equal(good_heap_calls(&c), 0);
            assert_true(res > 0 || res == NLOPT_OUT_OF_MEMORY);
            if (res == NLOPT_OUT_OF_MEMORY) {
                n_oom++;
            } else {
                n_ok++;
            }
        }
    }
    print_message("cap sweeps ..%u step 16 x {step, no step, lb[5] == ub[5]}: %u OUT_OF_MEMORY, %u success, "
                  "no crash, 0 heap calls\n",
                  (unsigned)GOOD_NLOPT_ARENA_BYTES(N), n_oom, n_ok);
    assert_true(n_oom > 0 && n_ok > 0);

    /* exhausted arena and no initial step: NLopt's message comes from the reserve */
    {
        static unsigned char ex_buf[2048];
        double x[N], f;
        assert_int_equal(good_nlopt_arena_init(&small, ex_buf, sizeof ex_buf), 0);
        set_frame(&p, x);
        good_heap_guard_begin();
        good_nlopt_arena_bind(&small);
        assert_non_null(good_nlopt_malloc(small.cap - 16u)); /* exhaust the main region */
        res = nlopt_optimize(opt_nostep, x, &f);
        good_nlopt_arena_unbind();
        c = good_heap_guard_end();
        print_message("exhausted arena, no initial step: result %d, message \"%s\" (%zu from the reserve), "
                      "heap calls %zu\n",
                      (int)res, nlopt_get_errmsg(opt_nostep) ? nlopt_get_errmsg(opt_nostep) : "", small.n_reserve,
                      good_heap_calls(&c));
        assert_int_equal(res, NLOPT_OUT_OF_MEMORY);
        assert_int_equal(small.n_reserve, 1);
        assert_non_null(nlopt_get_errmsg(opt_nostep));
        assert_int_equal(good_heap_calls(&c), 0);
    }
    nlopt_destroy(opt);
    nlopt_destroy(opt_nostep);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_guard_counts),  cmocka_unit_test(test_allocator),
        cmocka_unit_test(test_setup),         cmocka_unit_test(test_loop_zero_heap),
        cmocka_unit_test(test_timing),        cmocka_unit_test(test_default_step),
        cmocka_unit_test(test_equal_bounds),  cmocka_unit_test(test_out_of_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

#else
/* ------------------------------------------- control: Debian's libnlopt */

static void test_control_heap(void **state)
{
    problem_t p;
    nlopt_opt opt;
    good_heap_counts_t c;
    double x[N], f, worst = 0.0, t0;
    unsigned k;
    (void)state;
    memset(&p, 0, sizeof p);
    opt = make_opt(&p, 1, 100);
    assert_non_null(opt);
    t0 = now_s();
    good_heap_guard_begin();
    for (k = 0; k < LOOPS; ++k) {
        double e;
        set_frame(&p, x);
        assert_true(run_once(opt, x, &f) > 0);
        e = max_err(&p, x);
        worst = e > worst ? e : worst;
    }
    c = good_heap_guard_end();
    t0 = now_s() - t0;
    print_message("control (shared libnlopt, not renamed), %u x BOBYQA n=7 maxeval=100: heap calls %zu "
                  "(%.1f/optimize: %zu allocs, %zu frees, %zu bytes/optimize), worst |x-c| %.2e, "
                  "%.1f us/optimize\n",
                  LOOPS, good_heap_calls(&c), (double)good_heap_calls(&c) / (double)LOOPS, c.n_alloc, c.n_free,
                  c.bytes / LOOPS, worst, 1e6 * t0 / (double)LOOPS);
    assert_true(good_heap_calls(&c) > 0);
    assert_true(worst < 1e-4);
    nlopt_destroy(opt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_control_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
#endif
