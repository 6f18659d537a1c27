/* SPDX-License-Identifier: MIT */
/* See heap_guard.h. Test support only: never linked into the library. */
#include "heap_guard.h"

#include <stdint.h>

static volatile int g_on;
static good_heap_counts_t g_counts;

void good_heap_guard_begin(void)
{
    g_counts.n_alloc = 0;
    g_counts.n_free = 0;
    g_counts.bytes = 0;
    g_on = 1;
}

good_heap_counts_t good_heap_guard_end(void)
{
    g_on = 0;
    return g_counts;
}

size_t good_heap_calls(const good_heap_counts_t *c)
{
    return c->n_alloc + c->n_free;
}

static void count_alloc(size_t n)
{
    if (g_on) {
        g_counts.n_alloc++;
        g_counts.bytes += n;
    }
}

static void count_free(const void *p)
{
    if (g_on && p != NULL) {
        g_counts.n_free++;
    }
}

#if defined(__SANITIZE_ADDRESS__) || defined(GOOD_HEAP_GUARD_SANITIZER)
/* The sanitizer owns malloc; it calls these hooks on every allocation.
 * (Declared here: gcc 12 ships the runtime but not <sanitizer/allocator_interface.h>.) */
extern int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void *, size_t),
                                                     void (*free_hook)(const volatile void *));

static void hook_malloc(const volatile void *p, size_t n)
{
    (void)p;
    count_alloc(n);
}

static void hook_free(const volatile void *p)
{
    count_free((const void *)(uintptr_t)p);
}

__attribute__((constructor)) static void install_hooks(void)
{
    (void)__sanitizer_install_malloc_and_free_hooks(hook_malloc, hook_free);
}
#else
/* Interpose the allocator: glibc exports its implementation as __libc_*. */
extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t m);
extern void *__libc_realloc(void *p, size_t n);
extern void *__libc_memalign(size_t a, size_t n);
extern void __libc_free(void *p);

void *malloc(size_t n);
void *calloc(size_t n, size_t m);
void *realloc(void *p, size_t n);
void free(void *p);
int posix_memalign(void **out, size_t a, size_t n);
void *aligned_alloc(size_t a, size_t n);
void *memalign(size_t a, size_t n);

void *malloc(size_t n)
{
    count_alloc(n);
    return __libc_malloc(n);
}

void *calloc(size_t n, size_t m)
{
    count_alloc(n * m);
    return __libc_calloc(n, m);
}

void *realloc(void *p, size_t n)
{
    /* counted as the sanitizers count it: a free of the old block (if any)
     * and an allocation of the new one (if n > 0) */
    count_free(p);
    if (n > 0u || p == NULL) {
        count_alloc(n);
    }
    return __libc_realloc(p, n);
}

void free(void *p)
{
    count_free(p);
    __libc_free(p);
}

void *memalign(size_t a, size_t n)
{
    count_alloc(n);
    return __libc_memalign(a, n);
}

void *aligned_alloc(size_t a, size_t n)
{
    count_alloc(n);
    return __libc_memalign(a, n);
}

int posix_memalign(void **out, size_t a, size_t n)
{
    void *p;
    count_alloc(n);
    p = __libc_memalign(a, n);
    if (p == NULL) {
        return 12; /* ENOMEM */
    }
    *out = p;
    return 0;
}
#endif
