/* SPDX-License-Identifier: MIT */
/* See nlopt_arena.h: the fixed arena behind the renamed NLopt's allocator. */
#include "nlopt_arena.h"

#include <stdint.h>
#include <string.h>

/* The bound arena is thread-local (see the header for why this is safe).
 * Build with -DGOOD_NLOPT_ARENA_TLS= for a single-threaded target without TLS. */
#ifndef GOOD_NLOPT_ARENA_TLS
#define GOOD_NLOPT_ARENA_TLS __thread
#endif
static GOOD_NLOPT_ARENA_TLS good_nlopt_arena_t *g_bound;

#define ALIGN ((size_t)GOOD_NLOPT_ARENA_ALIGN)
/* The header check word: size ^ MAGIC, so that a stale pointer (a block
 * dropped by reset() whose header was overwritten since) is recognised. */
#define MAGIC ((size_t)0x5A17C0DEu)

/* Block layout: [size][size ^ MAGIC][pad to 16] [payload, rounded up to 16].
 * Headers are read and written with memcpy (the buffer is the caller's bytes). */
static void hdr_write(unsigned char *blk, size_t size)
{
    size_t w[2];
    w[0] = size;
    w[1] = size ^ MAGIC;
    (void)memcpy(blk, w, sizeof w);
}

/* Size recorded for ptr (a pointer this allocator returned); 0 with *valid = 0
 * when the header does not check out. */
static size_t hdr_size(const unsigned char *ptr, int *valid)
{
    size_t w[2];
    (void)memcpy(w, ptr - ALIGN, sizeof w);
    *valid = (w[1] == (w[0] ^ MAGIC));
    return *valid ? w[0] : 0u;
}

static size_t payload_bytes(size_t size)
{
    /* callers have checked size <= cap, so this cannot overflow */
    return ((size == 0u ? 1u : size) + ALIGN - 1u) / ALIGN * ALIGN;
}

/* A region is [base, base + cap) with `*used` bytes handed out. */
static unsigned char *region_alloc(unsigned char *base, size_t cap, size_t *used, size_t size)
{
    size_t need;
    unsigned char *blk;
    if (base == NULL || size > cap) {
        return NULL;
    }
    need = ALIGN + payload_bytes(size);
    if (need > cap - *used) {
        return NULL;
    }
    blk = base + *used;
    hdr_write(blk, size);
    *used += need;
    return blk + ALIGN;
}

/* Offset of ptr's block header in [base, base + limit), or -1 if outside. */
static int block_offset(const unsigned char *base, size_t limit, const unsigned char *ptr, size_t *off)
{
    uintptr_t b = (uintptr_t)base;
    uintptr_t p = (uintptr_t)ptr;
    if (base == NULL || p < b + ALIGN || p - b > limit) {
        return -1;
    }
    *off = (size_t)(p - b) - ALIGN;
    return 0;
}

static void note_peak(good_nlopt_arena_t *a)
{
    if (a->used > a->peak) {
        a->peak = a->used;
    }
}

/* Resize ptr in place if it is the newest block of the region; returns ptr or NULL. */
static void *resize_top(unsigned char *base, size_t cap, size_t *used, unsigned char *ptr, size_t old,
                        size_t size)
{
    size_t off, need;
    if (block_offset(base, *used, ptr, &off) != 0 || off + ALIGN + payload_bytes(old) != *used) {
        return NULL;
    }
    if (size > cap) {
        return NULL;
    }
    need = ALIGN + payload_bytes(size);
    if (need > cap - off) {
        return NULL;
    }
    hdr_write(base + off, size);
    *used = off + need;
    return ptr;
}

int good_nlopt_arena_init(good_nlopt_arena_t *arena, void *buf, size_t cap)
{
    uintptr_t addr;
    size_t pad, usable, rsv;
    if (arena == NULL) {
        return -1;
    }
    (void)memset(arena, 0, sizeof *arena);
    if (buf == NULL) {
        return -1;
    }
    addr = (uintptr_t)buf;
    pad = (size_t)((ALIGN - (addr % ALIGN)) % ALIGN);
    if (cap < (size_t)GOOD_NLOPT_ARENA_MIN_BYTES) {
        return -1;
    }
    usable = (cap - pad) / ALIGN * ALIGN;
    /* the message reserve is always there: without it, an exhausted arena
     * could make NLopt abort() instead of returning NLOPT_OUT_OF_MEMORY */
    rsv = (size_t)GOOD_NLOPT_ARENA_MSG_RESERVE;
    if (usable < rsv + ALIGN) {
        return -1;
    }
    arena->buf = (unsigned char *)buf + pad;
    arena->cap = usable - rsv;
    arena->rsv = arena->buf + arena->cap;
    arena->rsv_cap = rsv;
    return 0;
}

void good_nlopt_arena_keep(good_nlopt_arena_t *arena)
{
    arena->base = arena->used;
    arena->rsv_base = arena->rsv_used;
}

void good_nlopt_arena_reset(good_nlopt_arena_t *arena)
{
    arena->used = arena->base;
    arena->rsv_used = arena->rsv_base;
}

size_t good_nlopt_arena_call_bytes(const good_nlopt_arena_t *arena)
{
    return (arena->used - arena->base) + (arena->rsv_used - arena->rsv_base);
}

good_nlopt_arena_t *good_nlopt_arena_bind(good_nlopt_arena_t *arena)
{
    good_nlopt_arena_t *prev = g_bound;
    g_bound = arena;
    return prev;
}

void good_nlopt_arena_unbind(void)
{
    g_bound = NULL;
}

good_nlopt_arena_t *good_nlopt_arena_bound(void)
{
    return g_bound;
}

/* A new block; a realloc (NLopt's error messages: nlopt_vsprintf) may fall
 * back to the message reserve when the main region is exhausted. */
static void *arena_alloc(good_nlopt_arena_t *a, size_t size, int may_use_reserve)
{
    void *p = region_alloc(a->buf, a->cap, &a->used, size);
    if (p != NULL) {
        note_peak(a);
    } else if (may_use_reserve && (p = region_alloc(a->rsv, a->rsv_cap, &a->rsv_used, size)) != NULL) {
        a->n_reserve++;
    } else {
        a->n_fail++;
        return NULL;
    }
    a->n_alloc++;
    return p;
}

void *good_nlopt_malloc(size_t size)
{
    good_nlopt_arena_t *a = g_bound;
    return a != NULL ? arena_alloc(a, size, 0) : NULL;
}

void *good_nlopt_calloc(size_t count, size_t size)
{
    void *p;
    if (size != 0u && count > SIZE_MAX / size) {
        if (g_bound != NULL) {
            g_bound->n_fail++;
        }
        return NULL;
    }
    p = good_nlopt_malloc(count * size);
    if (p != NULL) {
        (void)memset(p, 0, count * size); /* the arena's bytes are reused */
    }
    return p;
}

void *good_nlopt_realloc(void *ptr, size_t size)
{
    good_nlopt_arena_t *a = g_bound;
    unsigned char *old_p = (unsigned char *)ptr;
    unsigned char *p;
    size_t old, off, copy;
    int valid;

    if (a == NULL) {
        return NULL;
    }
    if (ptr == NULL) {
        return arena_alloc(a, size, 1);
    }
    if (size == 0u) { /* as glibc: frees (a no-op here) and returns NULL */
        good_nlopt_free(ptr);
        return NULL;
    }
    old = hdr_size(old_p, &valid);
    if (valid != 0) {
        /* the newest block of either region: grow or shrink in place */
        if (resize_top(a->buf, a->cap, &a->used, old_p, old, size) != NULL) {
            note_peak(a);
            return ptr;
        }
        if (resize_top(a->rsv, a->rsv_cap, &a->rsv_used, old_p, old, size) != NULL) {
            return ptr;
        }
        /* a live block that is big enough stays where it is */
        if (old >= size && (block_offset(a->buf, a->used, old_p, &off) == 0
                            || block_offset(a->rsv, a->rsv_used, old_p, &off) == 0)) {
            return ptr;
        }
    }
    p = arena_alloc(a, size, 1); /* move */
    if (p == NULL) {
        return NULL;
    }
    /* Copy what the old block held. A block from before a reset() may have a
     * stale header: never read past the end of the region it lies in. */
    copy = old < size ? old : size;
    if (block_offset(a->buf, a->cap + a->rsv_cap, old_p, &off) == 0) {
        size_t room = a->cap + a->rsv_cap - off - ALIGN;
        if (copy > room) {
            copy = room;
        }
    }
    if (copy > 0u) {
        (void)memmove(p, old_p, copy);
    }
    return p;
}

/* cppcheck-suppress constParameter ; free()'s signature: NLopt calls it as free (docs/STATIC_ANALYSIS.md) */
void good_nlopt_free(void *ptr)
{
    /* bump allocator: blocks go away with reset() */
    if (ptr != NULL && g_bound != NULL) {
        g_bound->n_free++;
    }
}
