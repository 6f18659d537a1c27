/* SPDX-License-Identifier: MIT */
#ifndef GOOD_HEAP_GUARD_H
#define GOOD_HEAP_GUARD_H
/*
 * No-heap harness for tests: counts every heap call of the whole process
 * (malloc, calloc, realloc, free, posix_memalign, aligned_alloc, and through
 * them C++ operator new / delete) between begin() and end().
 *
 * Plain builds interpose the allocator symbols in the test executable and
 * forward to glibc's __libc_* entry points, so calls from shared libraries
 * (libstdc++, NLopt, LCM, ...) are counted too. Sanitizer builds keep the
 * sanitizer's allocator and count through its malloc/free hooks.
 */
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct good_heap_counts {
    size_t n_alloc;  /* malloc, calloc, realloc, posix_memalign, aligned_alloc (incl. new) */
    size_t n_free;   /* free (incl. delete); realloc of a block counts one free and one alloc */
    size_t bytes;    /* bytes requested by the counted allocations */
} good_heap_counts_t;

/** Reset the counters and start counting. */
void good_heap_guard_begin(void);
/** Stop counting and return what was counted since begin(). */
good_heap_counts_t good_heap_guard_end(void);
/** Total heap calls in c. */
size_t good_heap_calls(const good_heap_counts_t *c);

#ifdef __cplusplus
}
#endif
#endif /* GOOD_HEAP_GUARD_H */
