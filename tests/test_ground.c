/* SPDX-License-Identifier: MIT */
/* Ground grid: flat and sloped ground, a car-sized block, kerb, bad points, empty scan, no heap. */
#include "good_test.h"

#include <string.h>

#include "good/good_ground.h"
#include "heap_guard.h"

#define NPTS 60000
static float g_pts[NPTS * 4];
static float g_ws[200 * 200 * 3];
static good_ground_config_t g_cfg;
static good_ground_state_t g_st;

static int setup(void **state)
{
    (void)state;
    good_ground_config_default(&g_cfg);
    return good_ground_init(&g_st, &g_cfg, g_ws, sizeof g_ws) == GOOD_OK ? 0 : -1;
}

/* ground z = z0 + sx x on a ring of radii 3..40 m, plus a 4 x 2 x 1.5 m box at (15, 0) */
static size_t scene(float z0, float sx, bool with_box, good_rng_t *r)
{
    size_t n = 0;
    while (n < NPTS - 2000) {
        const float x = (float)good_rng_uniform(r, -40, 40), y = (float)good_rng_uniform(r, -40, 40);
        if (x * x + y * y < 9.0f) continue;
        if (with_box && x > 13.0f && x < 17.0f && y > -1.0f && y < 1.0f) continue; /* shadowed by the box */
        g_pts[4 * n + 0] = x;
        g_pts[4 * n + 1] = y;
        g_pts[4 * n + 2] = z0 + sx * x + (float)good_rng_uniform(r, -0.02, 0.02);
        g_pts[4 * n + 3] = 0.0f;
        n++;
    }
    if (with_box) {
        for (; n < NPTS; n++) { /* returns from the box's surfaces, 0.3 .. 1.5 m above the ground */
            const float x = (float)good_rng_uniform(r, 13, 17), y = (float)good_rng_uniform(r, -1, 1);
            g_pts[4 * n + 0] = x;
            g_pts[4 * n + 1] = y;
            g_pts[4 * n + 2] = z0 + sx * x + (float)good_rng_uniform(r, 0.3, 1.5);
            g_pts[4 * n + 3] = 0.0f;
        }
    }
    return n;
}

static void test_ground_flat_and_box(void **state)
{
    good_rng_t r = {3u};
    const size_t n = scene(-1.7f, 0.0f, true, &r);
    const float on_box[3] = {15.0f, 0.0f, -1.0f};
    (void)state;
    assert_int_equal(good_ground_step(&g_st, g_pts, n, 4), GOOD_OK);
    good_assert_near_d(good_ground_z(&g_st, 10.0f, 5.0f), -1.7, 0.05);
    /* under the box: no ground return, the box's cells are cleared and filled from around */
    good_assert_near_d(good_ground_z(&g_st, 15.0f, 0.0f), -1.7, 0.05);
    good_assert_near_d(good_ground_height(&g_st, on_box), 0.7, 0.05);
    good_assert_near_d(good_ground_mean_z(&g_st, 15.0f, 0.0f, 2.0f), -1.7, 0.05);
    /* outside the grid: the plane */
    good_assert_near_d(good_ground_z(&g_st, 200.0f, 0.0f), -1.73, 1e-6);
}

static void test_ground_slope_followed(void **state)
{
    good_rng_t r = {4u};
    const size_t n = scene(-1.7f, 0.03f, false, &r); /* a 3 % road slope */
    (void)state;
    assert_int_equal(good_ground_step(&g_st, g_pts, n, 4), GOOD_OK);
    good_assert_near_d(good_ground_z(&g_st, 30.0f, 0.0f), -1.7 + 0.9, 0.06);
    good_assert_near_d(good_ground_z(&g_st, -30.0f, 0.0f), -1.7 - 0.9, 0.06);
}

static void test_ground_bad_points_and_empty_scan(void **state)
{
    good_rng_t r = {5u};
    size_t n = scene(-1.7f, 0.0f, false, &r);
    (void)state;
    g_pts[0] = NAN;
    g_pts[5] = INFINITY;
    g_pts[4 * 7 + 2] = -1e30f; /* far below: outside the height band */
    assert_int_equal(good_ground_step(&g_st, g_pts, n, 4), GOOD_OK);
    assert_int_equal(g_st.n_points_rejected, 2);
    good_assert_near_d(good_ground_z(&g_st, 10.0f, 5.0f), -1.7, 0.05);
    /* empty scan: the plane everywhere */
    assert_int_equal(good_ground_step(&g_st, NULL, 0, 4), GOOD_OK);
    good_assert_near_d(good_ground_z(&g_st, 10.0f, 5.0f), -1.73, 1e-6);
    assert_true(isnan(good_ground_z(&g_st, NAN, 0.0f)));
    n = 0;
}

/* a one-cell grid, an odd point count, stride 3, points outside: the cell's second lowest height */
static void test_ground_one_cell_odd_count_second_lowest(void **state)
{
    static const float pts[7 * 3] = {0.2f, 0.3f, -1.0f, 9.0f, 9.0f, -3.0f, 0.1f, 0.1f, -1.5f, 0.4f, 0.4f, -1.2f,
                                     0.3f, 0.2f, 9.0f, NAN, 0.0f, 0.0f, 0.1f, 0.4f, -1.4f};
    good_ground_config_t c;
    good_ground_state_t st;
    float ws[3];
    (void)state;
    good_ground_config_default(&c);
    c.x_min = c.y_min = 0.0f;
    c.x_max = c.y_max = c.cell_m = 0.5f;
    assert_int_equal(good_ground_init(&st, &c, ws, sizeof ws), GOOD_OK);
    assert_int_equal(good_ground_step(&st, pts, 7, 3), GOOD_OK);
    assert_int_equal(st.n_points_used, 4);     /* (9, 9) outside, z 9 above the band, NaN */
    assert_int_equal(st.n_points_rejected, 1);
    good_assert_near_d(good_ground_z(&st, 0.25f, 0.25f), -1.4, 1e-6); /* -1.5 lowest, -1.4 second */
}

/* the cells next to the points' box are filled from it, the farther ones get the plane */
static void test_ground_fill_beyond_box_then_plane(void **state)
{
    size_t n = 0;
    int i, j;
    (void)state;
    for (i = 0; i < 10; i++) {
        for (j = 0; j < 10; j++) { /* ground at -1.2 m over 20 <= x, y < 25 */
            g_pts[4 * n + 0] = 20.0f + 0.5f * (float)i + 0.25f;
            g_pts[4 * n + 1] = 20.0f + 0.5f * (float)j + 0.25f;
            g_pts[4 * n + 2] = -1.2f;
            n++;
        }
    }
    assert_int_equal(good_ground_step(&g_st, g_pts, n, 4), GOOD_OK);
    good_assert_near_d(good_ground_z(&g_st, 22.0f, 22.0f), -1.2, 1e-6);
    good_assert_near_d(good_ground_z(&g_st, 26.25f, 22.25f), -1.2, 1e-6);  /* 3 cells away: filled */
    good_assert_near_d(good_ground_z(&g_st, 18.25f, 18.25f), -1.2, 1e-6);  /* 3 + 3 cells: filled */
    good_assert_near_d(good_ground_z(&g_st, 30.25f, 22.25f), -1.73, 1e-6); /* 11 cells: the plane */
    good_assert_near_d(good_ground_z(&g_st, -20.0f, -20.0f), -1.73, 1e-6);
}

/* the non-finite count (any of x, y, z NaN or +-Inf; huge finite coordinates are outside, not rejected),
 * and the box of the used cells when only two opposite corner cells hold points (the box spans the grid,
 * its rows and columns found from both ends) */
static void test_ground_rejected_count_and_corner_box(void **state)
{
    static const float pts[10 * 4] = {
        3e38f, 0.0f, -1.7f, 0.0f,  -3.4e38f, 1.0f, -1.7f, 0.0f, /* finite, outside the area */
        NAN, 0.0f, -1.7f, 0.0f,    0.0f, INFINITY, -1.7f, 0.0f, /* rejected */
        0.0f, 0.0f, -INFINITY, 0.0f, 1.0f, 1.0f, NAN, 0.0f,     /* rejected */
        -49.9f, -49.9f, -1.0f, 0.0f, 49.9f, 49.9f, -1.2f, 0.0f, /* the corner cells (0, 0), (199, 199) */
        2.0f, 3.0f, 1e30f, 0.0f,   -INFINITY, 5.0f, 0.0f, 0.0f,  /* above the band; rejected */
    };
    (void)state;
    assert_int_equal(good_ground_step(&g_st, pts, 10, 4), GOOD_OK);
    assert_int_equal(g_st.n_points_used, 2);
    assert_int_equal(g_st.n_points_rejected, 5);
    good_assert_near_d(good_ground_z(&g_st, -49.75f, -49.75f), -1.0, 1e-6); /* the cell's centre */
    good_assert_near_d(good_ground_z(&g_st, 49.75f, 49.75f), -1.2, 1e-6);
    good_assert_near_d(good_ground_z(&g_st, -49.75f + 1.5f, -49.75f + 2.0f), -1.0, 1e-6); /* 7 cells: filled */
    good_assert_near_d(good_ground_z(&g_st, 49.75f - 4.0f, 49.75f), -1.2, 1e-6);          /* 8 cells: filled */
    good_assert_near_d(good_ground_z(&g_st, 49.75f - 4.5f, 49.75f), -1.73, 1e-6);         /* 9 cells: the plane */
    good_assert_near_d(good_ground_z(&g_st, 0.25f, 0.25f), -1.73, 1e-6);
}

/* good_ground_set_area: the points outside the area are not used; the cells further inside than the grid's
 * reach (fill 8 + slope check 4 + 1 cells) hold bitwise what the whole grid gives; outside it, the plane;
 * bad rectangles are refused and leave the area as it was */
static void test_ground_area_inside_matches_whole_grid(void **state)
{
    static float whole[200 * 200];
    good_rng_t r = {6u};
    const size_t n = scene(-1.7f, 0.03f, true, &r);
    const float reach = (8.0f + 4.0f + 1.0f) * 0.5f;
    uint32_t in_area = 0, used_whole;
    int i, j, n_cmp = 0;
    size_t k;
    (void)state;
    assert_int_equal(good_ground_step(&g_st, g_pts, n, 4), GOOD_OK);
    used_whole = g_st.n_points_used;
    for (i = 0; i < 200; i++) {
        for (j = 0; j < 200; j++) {
            whole[200 * j + i] = good_ground_z(&g_st, -49.75f + 0.5f * (float)i, -49.75f + 0.5f * (float)j);
        }
    }
    /* refused: not finite, empty, outside the grid; the area stays the whole grid */
    assert_int_equal(good_ground_set_area(&g_st, NAN, 40.0f, -30.0f, 30.0f), GOOD_ERR_INVAL);
    assert_int_equal(good_ground_set_area(&g_st, 5.0f, 4.0f, -30.0f, 30.0f), GOOD_ERR_INVAL);
    assert_int_equal(good_ground_set_area(&g_st, 60.0f, 70.0f, -30.0f, 30.0f), GOOD_ERR_INVAL);
    assert_int_equal(good_ground_step(&g_st, g_pts, n, 4), GOOD_OK);
    assert_int_equal(g_st.n_points_used, used_whole);
    /* the area [-5, 40] x [-30, 30]: cells 90..179 x 40..159 */
    assert_int_equal(good_ground_set_area(&g_st, -5.0f, 39.99f, -30.0f, 29.99f), GOOD_OK);
    assert_int_equal(good_ground_step(&g_st, g_pts, n, 4), GOOD_OK);
    for (k = 0; k < n; k++) {
        const float x = g_pts[4 * k], y = g_pts[4 * k + 1], z = g_pts[4 * k + 2];
        in_area += (x >= -5.0f && x < 40.0f && y >= -30.0f && y < 30.0f && z >= -4.0f && z <= 1.0f) ? 1u : 0u;
    }
    assert_int_equal(g_st.n_points_used, in_area);
    assert_true(in_area < used_whole);
    for (i = 0; i < 200; i++) {
        for (j = 0; j < 200; j++) {
            const float x = -49.75f + 0.5f * (float)i, y = -49.75f + 0.5f * (float)j;
            if (x > -5.0f + reach && x < 40.0f - reach && y > -30.0f + reach && y < 30.0f - reach) {
                const float z = good_ground_z(&g_st, x, y);
                assert_memory_equal(&z, &whole[200 * j + i], sizeof z);
                n_cmp++;
            }
        }
    }
    assert_true(n_cmp > 4000);
    /* outside the area and its fill: the plane, where the whole grid has the sloped ground */
    good_assert_near_d(good_ground_z(&g_st, -20.0f, 0.0f), -1.73, 1e-6);
    good_assert_near_d(whole[200 * 100 + 59], -1.7 - 0.03 * 20.0, 0.06);
    /* under the box, inside: still the ground around it */
    good_assert_near_d(good_ground_z(&g_st, 15.0f, 0.0f), -1.7 + 0.03 * 15.0, 0.06);
    assert_int_equal(good_ground_set_area(&g_st, -50.0f, 50.0f, -50.0f, 50.0f), GOOD_OK);
}

static void test_ground_config_and_workspace(void **state)
{
    good_ground_config_t c;
    good_ground_state_t st;
    (void)state;
    good_ground_config_default(&c);
    assert_int_equal(good_ground_workspace_bytes(&c), GOOD_GROUND_WORKSPACE_BYTES(200, 200));
    assert_int_equal(good_ground_init(&st, &c, g_ws, 100), GOOD_ERR_WORKSPACE);
    c.cell_m = 0.0f;
    assert_int_equal(good_ground_init(&st, &c, g_ws, sizeof g_ws), GOOD_ERR_INVAL);
    good_ground_config_default(&c);
    c.clear_radius_cells = 0;
    assert_int_equal(good_ground_init(&st, &c, g_ws, sizeof g_ws), GOOD_ERR_INVAL);
}

static void test_ground_zero_heap(void **state)
{
    good_rng_t r = {6u};
    const size_t n = scene(-1.7f, 0.0f, true, &r);
    good_heap_counts_t c;
    float s = 0.0f;
    int k;
    (void)state;
    good_heap_guard_begin();
    for (k = 0; k < 5; k++) {
        (void)good_ground_step(&g_st, g_pts, n, 4);
        s += good_ground_mean_z(&g_st, 10.0f, 0.0f, 1.0f);
    }
    c = good_heap_guard_end();
    assert_int_equal(good_heap_calls(&c), 0);
    assert_true(isfinite(s));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ground_flat_and_box),
        cmocka_unit_test(test_ground_slope_followed),
        cmocka_unit_test(test_ground_bad_points_and_empty_scan),
        cmocka_unit_test(test_ground_one_cell_odd_count_second_lowest),
        cmocka_unit_test(test_ground_fill_beyond_box_then_plane),
        cmocka_unit_test(test_ground_rejected_count_and_corner_box),
        cmocka_unit_test(test_ground_area_inside_matches_whole_grid),
        cmocka_unit_test(test_ground_config_and_workspace),
        cmocka_unit_test(test_ground_zero_heap),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
