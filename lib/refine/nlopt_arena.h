/* SPDX-License-Identifier: MIT */
#ifndef GOOD_NLOPT_ARENA_H
#define GOOD_NLOPT_ARENA_H
/*
 * A fixed, caller-owned arena that serves NLopt's heap calls.
 *
 * The project links libgood_nlopt.a (cmake/GoodNLopt.cmake): NLopt 2.7.1
 * (Debian's source package by default) built static in the build folder,
 * whose objects have malloc / calloc / realloc / free renamed to
 * good_nlopt_malloc / _calloc / _realloc / _free and every symbol they
 * define prefixed with good_nl_ (callers include the generated
 * good_nlopt_prefix.h before <nlopt.h>). Only NLopt's own references are
 * renamed, so nothing else in the process is affected (no link-wide
 * --wrap=malloc), and a program may link another NLopt beside it.
 *
 * Use (one arena per refine state, one buffer for everything):
 *
 *   static unsigned char buf[GOOD_NLOPT_ARENA_BYTES(7)];
 *   good_nlopt_arena_init(&a, buf, sizeof buf);
 *   good_nlopt_arena_bind(&a);             // init: the opt object lives in the arena too
 *   opt = nlopt_create(NLOPT_LN_BOBYQA, 7);
 *   nlopt_set_lower_bounds(...); nlopt_set_upper_bounds(...);
 *   nlopt_set_initial_step(...); nlopt_set_maxeval(...); nlopt_set_min_objective(...);
 *   good_nlopt_arena_keep(&a);             // what exists now survives reset()
 *   good_nlopt_arena_unbind();
 *   ...
 *   per box:  good_nlopt_arena_reset(&a); good_nlopt_arena_bind(&a);
 *             nlopt_set_lower_bounds(...) etc. (they overwrite in place, no allocation)
 *             r = nlopt_optimize(opt, x, &f);
 *             good_nlopt_arena_unbind();
 *
 * Allocation: a bump allocator. Every block has a 16-byte header (its size)
 * and is 16-byte aligned (>= max_align_t on x86_64, aarch64, armhf). free()
 * is a no-op; realloc grows the newest block in place, else copies into a
 * new block; calloc zeroes. reset() returns to the mark set by keep().
 *
 * Failure: with no arena bound, or when the arena is exhausted, malloc /
 * calloc return NULL and n_fail counts it; NLopt's BOBYQA then returns
 * NLOPT_OUT_OF_MEMORY. BUT NLopt abort()s when it cannot allocate an error
 * message (nlopt_vsprintf in util/stop.c: realloc failing -> abort()), e.g.
 * "failed to allocate initial step" or "bounds 0 fail ...". So the arena
 * keeps a small reserve (GOOD_NLOPT_ARENA_MSG_RESERVE bytes) that only a
 * realloc may use once the main region is exhausted: an undersized arena
 * then still yields an error code, not an abort. Consequence for callers:
 * EVERY NLopt call that can fail (setters included, nlopt_destroy aside)
 * must be made with an arena bound; unbound, an error message means abort().
 *
 * Process state: the bound arena is the one piece of process state, a
 * thread-local pointer (GOOD_NLOPT_ARENA_TLS, `__thread` by default: gcc and
 * clang accept it under -std=c99 -pedantic without a diagnostic, whereas C11's
 * _Thread_local draws "ISO C99 does not support '_Thread_local'"). The compiler
 * picks the TLS model: local-exec in the static libraries (position-dependent
 * code), a dynamic model when built PIC for libgood.so (GOOD_SHARED). It is safe
 * because it is set and cleared around each NLopt call sequence on the same
 * thread: NLopt does not call back into the allocator from other threads,
 * and each thread sees only its own binding. A single-threaded target without
 * TLS support can build with -DGOOD_NLOPT_ARENA_TLS= (a plain static).
 */
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Alignment of every block (and size of the block header). */
#define GOOD_NLOPT_ARENA_ALIGN 16u
/** Bytes a request of `bytes` takes in the arena (header + rounded payload). */
#define GOOD_NLOPT_ARENA_BLOCK(bytes) \
    (GOOD_NLOPT_ARENA_ALIGN + (((size_t)(bytes) + GOOD_NLOPT_ARENA_ALIGN - 1u) / GOOD_NLOPT_ARENA_ALIGN) * GOOD_NLOPT_ARENA_ALIGN)
/** Reserve for NLopt's error messages (realloc only, once the main region is exhausted). */
#define GOOD_NLOPT_ARENA_MSG_RESERVE 512u
/** The smallest buffer init() accepts (the reserve, one block, alignment slack). */
#define GOOD_NLOPT_ARENA_MIN_BYTES (GOOD_NLOPT_ARENA_MSG_RESERVE + 2u * GOOD_NLOPT_ARENA_ALIGN)
/** Upper bound of sizeof(struct nlopt_opt_s) in NLopt 2.7.1 (17 pointers, 13 ints,
 *  5 doubles, each counted as 8 bytes; measured: 248 on x86_64 and aarch64, 160 on armhf). */
#define GOOD_NLOPT_OPT_STRUCT_BYTES 280u
/** BOBYQA's workspace in doubles for n variables and npt = 2n + 1:
 *  (npt+5)(npt+n) + 3n(n+5)/2 (bobyqa.c). */
#define GOOD_NLOPT_BOBYQA_W_DOUBLES(n) \
    ((2u * (size_t)(n) + 6u) * (3u * (size_t)(n) + 1u) + 3u * (size_t)(n) * ((size_t)(n) + 5u) / 2u)
/** One n-double array. */
#define GOOD_NLOPT_ARENA_VEC(n) GOOD_NLOPT_ARENA_BLOCK(sizeof(double) * (size_t)(n))

/** nlopt_create + set_lower/upper_bounds + set_initial_step (+ set_xtol_abs,
 *  set_x_weights) + set_maxeval + set_min_objective: the opt object, lb, ub,
 *  dx (+ xtol_abs, x_weights). No nlopt_set_param, no constraints. */
#define GOOD_NLOPT_ARENA_SETUP_BYTES(n) \
    (GOOD_NLOPT_ARENA_BLOCK(GOOD_NLOPT_OPT_STRUCT_BYTES) + 5u * GOOD_NLOPT_ARENA_VEC(n))

/** One nlopt_optimize with BOBYQA, worst case:
 *  s, xs, sxl, sxu (n doubles each) + the workspace (the 5 blocks of every call),
 *  + a default initial step (n doubles) when none was set,
 *  + the copy NLopt makes when some lb[i] == ub[i] (opt object, lb, ub, dx,
 *    xtol_abs, x_weights, x: n doubles each, and its 64-byte wrapper data). */
#define GOOD_NLOPT_ARENA_CALL_BYTES(n) \
    (4u * GOOD_NLOPT_ARENA_VEC(n) + GOOD_NLOPT_ARENA_BLOCK(sizeof(double) * GOOD_NLOPT_BOBYQA_W_DOUBLES(n)) \
     + GOOD_NLOPT_ARENA_VEC(n) \
     + GOOD_NLOPT_ARENA_BLOCK(GOOD_NLOPT_OPT_STRUCT_BYTES) + 6u * GOOD_NLOPT_ARENA_VEC(n) + GOOD_NLOPT_ARENA_BLOCK(64u))

/** A safe arena size for BOBYQA (npt = 2n + 1) with n variables: setup, one
 *  optimize, the message reserve, and slack to align an unaligned buffer. */
#define GOOD_NLOPT_ARENA_BYTES(n) \
    (GOOD_NLOPT_ARENA_SETUP_BYTES(n) + GOOD_NLOPT_ARENA_CALL_BYTES(n) + GOOD_NLOPT_ARENA_MSG_RESERVE \
     + GOOD_NLOPT_ARENA_ALIGN)

/* The arena and its counters. The "allocations" and "frees" counted here are
 * NLopt's calls into good_nlopt_*, served from the caller's buffer: nothing
 * here touches the heap, at init or per optimisation. */
typedef struct good_nlopt_arena {
    unsigned char *buf; /* 16-byte aligned start of the main region */
    size_t cap;         /* bytes of the main region */
    size_t used;        /* bump offset in the main region */
    size_t base;        /* reset() returns `used` here (set by keep()) */
    size_t peak;        /* highest `used` since init */
    unsigned char *rsv; /* the message reserve, right after the main region */
    size_t rsv_cap;     /* its size: GOOD_NLOPT_ARENA_MSG_RESERVE */
    size_t rsv_used;    /* bump offset in the reserve */
    size_t rsv_base;    /* reset() returns `rsv_used` here (set by keep()) */
    /* counters of NLopt's allocator calls, which its renamed symbols send to this arena (never the heap) */
    size_t n_alloc;     /* blocks handed out since init (malloc, calloc, realloc that moved) */
    size_t n_free;      /* NLopt's free() calls with a non-NULL pointer since init (no-ops: blocks go back
                           with reset(); nothing here reaches the heap) */
    size_t n_fail;      /* requests answered with NULL since init */
    size_t n_reserve;   /* requests served from the message reserve since init */
} good_nlopt_arena_t;

/** Take buf[0, cap) (any alignment) as the arena; the counters start at 0.
 *  The last GOOD_NLOPT_ARENA_MSG_RESERVE bytes become the message reserve.
 *  Returns 0, or -1 if arena or buf is NULL or cap < GOOD_NLOPT_ARENA_MIN_BYTES. */
int good_nlopt_arena_init(good_nlopt_arena_t *arena, void *buf, size_t cap);
/** Everything allocated so far survives reset() (call after creating the opt). */
void good_nlopt_arena_keep(good_nlopt_arena_t *arena);
/** Drop every block since keep() (call before each nlopt_optimize). */
void good_nlopt_arena_reset(good_nlopt_arena_t *arena);
/** Bytes in use above the keep() mark (this call's blocks, headers included). */
size_t good_nlopt_arena_call_bytes(const good_nlopt_arena_t *arena);

/** Make arena the one this thread's NLopt allocates from; returns the previous
 *  binding (NULL if none) so that a caller can restore it. */
good_nlopt_arena_t *good_nlopt_arena_bind(good_nlopt_arena_t *arena);
/** Clear this thread's binding. */
void good_nlopt_arena_unbind(void);
/** This thread's bound arena, or NULL. */
good_nlopt_arena_t *good_nlopt_arena_bound(void);

/* What the renamed NLopt calls instead of malloc / calloc / realloc / free
 * (standard semantics, served by the bound arena; not for other callers). */
void *good_nlopt_malloc(size_t size);
void *good_nlopt_calloc(size_t count, size_t size);
void *good_nlopt_realloc(void *ptr, size_t size);
void good_nlopt_free(void *ptr);

#ifdef __cplusplus
}
#endif
#endif /* GOOD_NLOPT_ARENA_H */
