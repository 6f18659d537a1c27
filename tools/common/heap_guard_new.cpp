// SPDX-License-Identifier: MIT
// C++ self-test of the heap guard: operator new / delete must be counted.
#include "heap_guard.h"

extern "C" int good_heap_guard_cxx_new_delete(void);

extern "C" int good_heap_guard_cxx_new_delete(void)
{
    good_heap_guard_begin();
    int *volatile p = new int(42);
    const int v = *p;
    delete p;
    const good_heap_counts_t c = good_heap_guard_end();
    return (c.n_alloc >= 1u && c.n_free >= 1u && v == 42) ? 1 : 0;
}
