/* SPDX-License-Identifier: MIT */
/* The no-heap harness itself, and the geometry kernel under it. */
#include "good_test.h"

#include <stdlib.h>

#include "good/good_geometry.h"
#include "heap_guard.h"

int good_heap_guard_cxx_new_delete(void);

/* The guard must see what it is meant to catch, or "zero" proves nothing. */
static void test_nomalloc_guard_counts_malloc_and_free(void **state)
{
    good_heap_counts_t c;
    void *volatile p;
    void *volatile q;
    (void)state;
    good_heap_guard_begin();
    p = malloc(100);
    q = calloc(3, 8);
    p = realloc(p, 300);
    free(q);
    free(p);
    c = good_heap_guard_end();
    assert_int_equal(c.n_alloc, 3);
    assert_int_equal(c.n_free, 3); /* realloc frees the old block */
    assert_int_equal(c.bytes, 100 + 24 + 300);
}

static void test_nomalloc_guard_counts_operator_new(void **state)
{
    (void)state;
    assert_int_equal(good_heap_guard_cxx_new_delete(), 1);
}

static void test_nomalloc_geometry_kernel_zero_heap(void **state)
{
    good_rng_t r = {777u};
    good_heap_counts_t c;
    float M[12] = {620, -700, 0, 0, 190, 0, -700, 0, 1, 0, 0, 0};
    float sink = 0.0f;
    int i;
    (void)state;
    good_heap_guard_begin();
    for (i = 0; i < 20000; i++) {
        good_box3d_t a = {{(float)good_rng_uniform(&r, -5, 40), (float)good_rng_uniform(&r, -5, 5), 0},
                          {4, 2, 1.5f}, (float)good_rng_uniform(&r, -4, 4), 1, 0};
        good_box3d_t b = a;
        good_box2d_t p, q;
        uint32_t fl;
        float v, c8[8][3];
        b.center[0] += 1.0f;
        b.yaw += 0.3f;
        (void)good_iou_bev(&a, &b, &v);
        sink += v;
        (void)good_iou_3d(&a, &b, &v);
        sink += v;
        (void)good_giou_3d(&a, &b, &v);
        sink += v;
        (void)good_box3d_corners(&a, c8);
        (void)good_project_box3d(M, 0.1f, &a, 1240, 380, &p, &fl);
        (void)good_project_box3d(M, 0.1f, &b, 1240, 380, &q, &fl);
        if (good_iou_2d(&p, &q, &v) == GOOD_OK) {
            sink += v;
        }
    }
    c = good_heap_guard_end();
    print_message("kernel: %zu heap calls over 20000 iterations (sink %g)\n",
                  good_heap_calls(&c), (double)sink);
    assert_int_equal(good_heap_calls(&c), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nomalloc_guard_counts_malloc_and_free),
        cmocka_unit_test(test_nomalloc_guard_counts_operator_new),
        cmocka_unit_test(test_nomalloc_geometry_kernel_zero_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
