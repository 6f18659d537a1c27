/* SPDX-License-Identifier: MIT */
/* Geometry kernel: exact cases, properties, projection, bad input. */
#include "good_test.h"

#include "good/good_geometry.h"

static good_box3d_t bx(float x, float y, float l, float w, float yaw)
{
    good_box3d_t b = {{x, y, 0.0f}, {l, w, 1.5f}, yaw, 1.0f, GOOD_CLASS_CAR};
    return b;
}

static good_box3d_d_t to_d(const good_box3d_t *b)
{
    good_box3d_d_t d;
    int k;
    for (k = 0; k < 3; k++) {
        d.center[k] = (double)b->center[k];
        d.size_m[k] = (double)b->size_m[k];
    }
    d.yaw = (double)b->yaw;
    return d;
}

typedef struct bev_case {
    const char *name;
    float a[5], b[5];
    double expect;
    double tol_f; /* tolerance of the float path */
} bev_case_t;

#define PI_F GOOD_PI_F
static const bev_case_t k_bev[] = {
    {"identical", {0, 0, 4, 2, 0}, {0, 0, 4, 2, 0}, 1.0, 0.0},
    {"identical rotated", {1, 2, 4, 2, 0.7f}, {1, 2, 4, 2, 0.7f}, 1.0, 0.0},
    {"identical far away (mmcv 0.333 case)", {626.4f, 512.9f, 14.02f, 9.28f, -0.1f},
     {626.4f, 512.9f, 14.02f, 9.28f, -0.1f}, 1.0, 0.0},
    {"disjoint", {0, 0, 4, 2, 0}, {10, 10, 4, 2, 1.0f}, 0.0, 0.0},
    {"disjoint close (mmcv 0.27-0.37 case)", {0, 0, 4, 2, 0.3f}, {0, 5, 4, 2, 0.3f}, 0.0, 0.0},
    {"touching edge", {0, 0, 4, 2, 0}, {4, 0, 4, 2, 0}, 0.0, 0.0},
    {"touching corner", {0, 0, 4, 2, 0}, {4, 2, 4, 2, 0}, 0.0, 0.0},
    {"touching edge rotated 90", {0, 0, 4, 2, 0}, {3, 0, 4, 2, PI_F / 2}, 0.0, 1e-6},
    {"collinear half overlap", {0, 0, 4, 2, 0}, {2, 0, 4, 2, 0}, 1.0 / 3.0, 1e-6},
    {"collinear side overlap", {0, 0, 4, 2, 0}, {0, 1, 4, 2, 0}, 1.0 / 3.0, 1e-6},
    {"quarter overlap", {0, 0, 2, 2, 0}, {1, 1, 2, 2, 0}, 1.0 / 7.0, 1e-6},
    {"contained", {0, 0, 4, 2, 0}, {0, 0, 2, 1, 0.3f}, 0.25, 1e-6},
    {"contained same edges", {0, 0, 4, 2, 0}, {1, 0, 2, 2, 0}, 0.5, 1e-6},
    {"cross 90 deg", {0, 0, 4, 2, 0}, {0, 0, 4, 2, PI_F / 2}, 1.0 / 3.0, 1e-6},
    {"octagon 45 deg", {0, 0, 2, 2, 0}, {0, 0, 2, 2, PI_F / 4}, 0.70710678118654752, 1e-6},
    {"yaw wrap +-pi", {0, 0, 4, 2, PI_F - 1e-6f}, {0, 0, 4, 2, -PI_F + 1e-6f}, 1.0, 1e-5},
    {"heading flip", {0, 0, 4, 2, 0}, {0, 0, 4, 2, PI_F}, 1.0, 1e-6},
    {"yaw beyond 2 pi", {0, 0, 4, 2, 0.2f}, {0, 0, 4, 2, 0.2f + 4 * PI_F}, 1.0, 1e-5},
    {"thin identical", {0, 0, 4, 1e-4f, 0.4f}, {0, 0, 4, 1e-4f, 0.4f}, 1.0, 1e-6},
    {"thin in thick", {0, 0, 4, 2, 0}, {0, 0, 4, 1e-3f, 0}, 1e-3 / 2.0, 1e-7},
    {"large coordinates shifted", {500, -300, 4, 2, 0.3f}, {500.47766824f, -299.85223987f, 4, 2, 0.3f},
     7.0 / 9.0, 2e-4},
};

static void test_geometry_bev_table_exact(void **state)
{
    size_t i;
    (void)state;
    for (i = 0; i < sizeof k_bev / sizeof k_bev[0]; i++) {
        const bev_case_t *c = &k_bev[i];
        good_box3d_t a = bx(c->a[0], c->a[1], c->a[2], c->a[3], c->a[4]);
        good_box3d_t b = bx(c->b[0], c->b[1], c->b[2], c->b[3], c->b[4]);
        good_box3d_d_t ad = to_d(&a), bd = to_d(&b);
        float f = -1.0f, g = -1.0f;
        double d = -1.0;
        print_message("bev case: %s\n", c->name);
        assert_int_equal(good_iou_bev(&a, &b, &f), GOOD_OK);
        assert_int_equal(good_iou_bev(&b, &a, &g), GOOD_OK);
        assert_int_equal(good_iou_bev_d(&ad, &bd, &d), GOOD_OK);
        good_assert_near_d(f, c->expect, c->tol_f);
        good_assert_near_d(g, c->expect, c->tol_f);
        /* the double path is exact up to the float rounding of the inputs */
        good_assert_near_d(d, c->expect, c->tol_f > 0.0 ? c->tol_f : 1e-12);
    }
}

static void test_geometry_3d_table_exact(void **state)
{
    good_box3d_t a = {{0, 0, 1}, {4, 2, 2}, 0.3f, 1, 0};
    good_box3d_t b = a;
    float v;
    (void)state;
    assert_int_equal(good_iou_3d(&a, &b, &v), GOOD_OK);
    assert_true(v == 1.0f);
    b.center[2] = 2.0f; /* half the height overlaps: V/2 / (3V/2) */
    assert_int_equal(good_iou_3d(&a, &b, &v), GOOD_OK);
    good_assert_near_d(v, 1.0 / 3.0, 1e-6);
    b.center[2] = 3.0f; /* stacked, touching */
    assert_int_equal(good_iou_3d(&a, &b, &v), GOOD_OK);
    assert_true(v == 0.0f);
    b.center[2] = 1.0f;
    b.size_m[2] = 1.0f; /* inside in z: V/2 / V */
    assert_int_equal(good_iou_3d(&a, &b, &v), GOOD_OK);
    good_assert_near_d(v, 0.5, 1e-6);
    b.center[0] = 10.0f; /* z overlaps, BEV disjoint */
    assert_int_equal(good_iou_3d(&a, &b, &v), GOOD_OK);
    assert_true(v == 0.0f);
}

static void test_geometry_giou_exact(void **state)
{
    good_box3d_t a = {{0, 0, 0}, {2, 2, 2}, 0, 1, 0};
    good_box3d_t b = a;
    float g;
    (void)state;
    assert_int_equal(good_giou_3d(&a, &b, &g), GOOD_OK);
    good_assert_near_d(g, 1.0, 1e-6);
    b.center[0] = 2.0f; /* touching: hull = union, GIoU = 0 */
    assert_int_equal(good_giou_3d(&a, &b, &g), GOOD_OK);
    good_assert_near_d(g, 0.0, 1e-6);
    b.center[0] = 4.0f; /* gap of 2: hull 6x2x2 = 24, union 16 -> -1/3 */
    assert_int_equal(good_giou_3d(&a, &b, &g), GOOD_OK);
    good_assert_near_d(g, -1.0 / 3.0, 1e-6);
    assert_int_equal(good_giou_bev(&a, &b, &g), GOOD_OK);
    good_assert_near_d(g, -1.0 / 3.0, 1e-6);
    b.center[0] = 1000.0f; /* far apart: towards -1, never below */
    assert_int_equal(good_giou_3d(&a, &b, &g), GOOD_OK);
    assert_true(g < -0.99f && g >= -1.0f);
    b.center[0] = 0.0f;
    b.center[2] = 4.0f; /* stacked with a gap */
    assert_int_equal(good_giou_3d(&a, &b, &g), GOOD_OK);
    good_assert_near_d(g, -1.0 / 3.0, 1e-6);
}

static void random_box(good_rng_t *r, good_box3d_t *b, double cx, double cy)
{
    const int ped = good_rng_uniform(r, 0, 1) < 0.3;
    b->center[0] = (float)(cx + good_rng_uniform(r, -3, 3));
    b->center[1] = (float)(cy + good_rng_uniform(r, -3, 3));
    b->center[2] = (float)good_rng_uniform(r, -0.5, 0.5);
    b->size_m[0] = (float)(ped ? good_rng_uniform(r, 0.3, 1.2) : good_rng_uniform(r, 3.0, 5.5));
    b->size_m[1] = (float)(ped ? good_rng_uniform(r, 0.3, 1.0) : good_rng_uniform(r, 1.4, 2.2));
    b->size_m[2] = (float)(ped ? good_rng_uniform(r, 1.4, 2.0) : good_rng_uniform(r, 1.3, 2.0));
    b->yaw = (float)good_rng_uniform(r, -4, 4);
    b->score = 1.0f;
    b->class_id = 0;
}

/* Properties on random pairs: range, symmetry, self-IoU, float vs double,
 * and the rectangle fast path against the general convex-polygon path. */
static void test_geometry_random_properties_hold(void **state)
{
    good_rng_t r = {0x9e3779b97f4a7c15ull};
    int i, n_overlap = 0;
    double max_fd = 0.0, max_poly = 0.0;
    (void)state;
    for (i = 0; i < 100000; i++) {
        good_box3d_t a, b;
        good_box3d_d_t ad, bd;
        good_vec2_t pa[4], pb[4];
        good_vec2_d_t qa[4], qb[4];
        float f, g, s, i3, gi;
        double d, inter;
        int k;
        const double cx = good_rng_uniform(&r, -300, 300), cy = good_rng_uniform(&r, -300, 300);
        random_box(&r, &a, cx, cy);
        random_box(&r, &b, cx, cy);
        ad = to_d(&a);
        bd = to_d(&b);
        assert_int_equal(good_iou_bev(&a, &b, &f), GOOD_OK);
        assert_int_equal(good_iou_bev(&b, &a, &g), GOOD_OK);
        assert_int_equal(good_iou_bev(&a, &a, &s), GOOD_OK);
        assert_int_equal(good_iou_bev_d(&ad, &bd, &d), GOOD_OK);
        assert_int_equal(good_iou_3d(&a, &b, &i3), GOOD_OK);
        assert_int_equal(good_giou_3d(&a, &b, &gi), GOOD_OK);
        assert_true(f >= 0.0f && f <= 1.0f);
        assert_true(i3 >= 0.0f && i3 <= 1.0f);
        assert_true(gi >= -1.0f && gi <= 1.0f && gi <= i3 + 1e-6f);
        assert_true(s == 1.0f);
        good_assert_near_d(f, g, 2e-5);
        if (fabs((double)f - d) > max_fd) {
            max_fd = fabs((double)f - d);
        }
        n_overlap += d > 0.0;
        /* general polygon path in double on the same footprints */
        (void)good_box3d_footprint(&a, pa);
        (void)good_box3d_footprint(&b, pb);
        for (k = 0; k < 4; k++) {
            qa[k].x = (double)pa[k].x - ad.center[0];
            qa[k].y = (double)pa[k].y - ad.center[1];
            qb[k].x = (double)pb[k].x - ad.center[0];
            qb[k].y = (double)pb[k].y - ad.center[1];
        }
        assert_int_equal(good_convex_intersection_area_d(qa, 4, qb, 4, &inter), GOOD_OK);
        {
            const double aa = ad.size_m[0] * ad.size_m[1], ab = bd.size_m[0] * bd.size_m[1];
            const double iou_poly = inter / (aa + ab - inter);
            /* footprints were built in float: compare loosely */
            if (fabs(iou_poly - d) > max_poly) {
                max_poly = fabs(iou_poly - d);
            }
        }
    }
    print_message("random pairs: %d overlapping of 100000, max |float - double| = %.3g, "
                  "max |rect path - polygon path| = %.3g\n", n_overlap, max_fd, max_poly);
    assert_true(n_overlap > 20000);
    assert_true(max_fd < 1e-4);
    assert_true(max_poly < 1e-4);
}

static void test_geometry_convex_polygons_exact(void **state)
{
    /* unit square (clockwise) and a triangle covering its lower-left half */
    const good_vec2_t sq[4] = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
    const good_vec2_t tri[3] = {{0, 0}, {1, 0}, {0, 1}};
    const good_vec2_t far_tri[3] = {{5, 5}, {6, 5}, {5, 6}};
    const good_vec2_t bad[3] = {{0, 0}, {NAN, 0}, {0, 1}};
    good_vec2_t hex[6];
    float a;
    int k;
    (void)state;
    assert_int_equal(good_convex_intersection_area(sq, 4, tri, 3, &a), GOOD_OK);
    good_assert_near_d(a, 0.5, 1e-7);
    assert_int_equal(good_convex_intersection_area(sq, 4, sq, 4, &a), GOOD_OK);
    good_assert_near_d(a, 1.0, 1e-7);
    assert_int_equal(good_convex_intersection_area(sq, 4, far_tri, 3, &a), GOOD_OK);
    assert_true(a == 0.0f);
    for (k = 0; k < 6; k++) { /* regular hexagon of circumradius 1 */
        hex[k].x = cosf((float)k * GOOD_PI_F / 3.0f);
        hex[k].y = sinf((float)k * GOOD_PI_F / 3.0f);
    }
    assert_int_equal(good_convex_intersection_area(hex, 6, hex, 6, &a), GOOD_OK);
    good_assert_near_d(a, 1.5 * sqrt(3.0), 1e-5);
    assert_int_equal(good_convex_intersection_area(sq, 4, bad, 3, &a), GOOD_ERR_RANGE);
    assert_true(a == 0.0f);
    good_assert_near_d(good_polygon_area(tri, 3), 0.5, 1e-7);
    good_assert_near_d(good_polygon_area(sq, 4), -1.0, 1e-7);
}

static void test_geometry_bad_input_gives_status(void **state)
{
    good_box3d_t ok = bx(0, 0, 4, 2, 0), b;
    good_box3d_d_t okd = to_d(&ok), bd;
    float v = 5.0f;
    double d = 5.0;
    int field;
    (void)state;
    for (field = 0; field < 7; field++) {
        static const float bad_values[4] = {NAN, INFINITY, 0.0f, -1.0f};
        int j;
        for (j = 0; j < 4; j++) {
            float *p;
            b = ok;
            p = field < 3 ? &b.center[field] : field < 6 ? &b.size_m[field - 3] : &b.yaw;
            *p = bad_values[j];
            if (field < 3 || field == 6) {
                if (j >= 2) {
                    continue; /* 0 and -1 are fine centres and yaws */
                }
            }
            v = 5.0f;
            assert_int_equal(good_iou_bev(&ok, &b, &v), GOOD_ERR_RANGE);
            assert_true(v == 0.0f);
            assert_int_equal(good_iou_3d(&b, &ok, &v), GOOD_ERR_RANGE);
            assert_true(v == 0.0f);
            assert_int_equal(good_giou_3d(&b, &ok, &v), GOOD_ERR_RANGE);
            assert_true(v == 0.0f);
            bd = to_d(&b);
            assert_int_equal(good_iou_3d_d(&okd, &bd, &d), GOOD_ERR_RANGE);
            assert_true(d == 0.0);
        }
    }
}

/* A camera looking along LiDAR +x: u w = f (-y) + cx x, v w = f (-z) + cy x, w = x. */
static void camera_forward(float M[12], float f, float cx, float cy)
{
    const float m[12] = {cx, -f, 0, 0, cy, 0, -f, 0, 1, 0, 0, 0};
    int i;
    for (i = 0; i < 12; i++) {
        M[i] = m[i];
    }
}

static void test_geometry_projection_in_front_exact(void **state)
{
    float M[12];
    good_box3d_t b = {{10, 0, 0}, {2, 2, 2}, 0, 0.5f, 1};
    good_box2d_t r;
    uint32_t fl;
    (void)state;
    camera_forward(M, 700, 620, 190);
    assert_int_equal(good_project_box3d(M, 0.1f, &b, 1240, 380, &r, &fl), GOOD_OK);
    assert_true(fl == (GOOD_PROJ_IN_FRONT | GOOD_PROJ_IN_IMAGE));
    /* the near face at x = 9 spans y, z in [-1, 1] */
    good_assert_near_d(r.u_min, 620.0 - 700.0 / 9.0, 1e-3);
    good_assert_near_d(r.u_max, 620.0 + 700.0 / 9.0, 1e-3);
    good_assert_near_d(r.v_min, 190.0 - 700.0 / 9.0, 1e-3);
    good_assert_near_d(r.v_max, 190.0 + 700.0 / 9.0, 1e-3);
    assert_true(r.score == 0.5f && r.class_id == 1);
}

static void test_geometry_projection_partly_behind_clips_near(void **state)
{
    float M[12];
    /* x from -1 to 3, y from 4 to 6, z from -1 to 1: the visible part is
     * x in [0.1, 3]; u = 620 - 700 y / x */
    good_box3d_t b = {{1, 5, 0}, {4, 2, 2}, 0, 1, 0};
    good_box2d_t r;
    uint32_t fl;
    (void)state;
    camera_forward(M, 700, 620, 190);
    assert_int_equal(good_project_box3d(M, 0.1f, &b, 0, 0, &r, &fl), GOOD_OK);
    assert_true((fl & GOOD_PROJ_IN_FRONT) && (fl & GOOD_PROJ_NEAR_CLIPPED));
    good_assert_near_d(r.u_min, 620.0 - 700.0 * 6.0 / 0.1, 0.5);
    good_assert_near_d(r.u_max, 620.0 - 700.0 * 4.0 / 3.0, 1e-2);
    good_assert_near_d(r.v_min, 190.0 - 700.0 / 0.1, 0.5);
    good_assert_near_d(r.v_max, 190.0 + 700.0 / 0.1, 0.5);
    /* with the image: wholly left of it, so not in the image */
    assert_int_equal(good_project_box3d(M, 0.1f, &b, 1240, 380, &r, &fl), GOOD_OK);
    assert_true((fl & GOOD_PROJ_IN_IMAGE) == 0u && (fl & GOOD_PROJ_IN_FRONT));
    /* a box around the camera covers the whole image */
    b.center[1] = 0.0f;
    assert_int_equal(good_project_box3d(M, 0.1f, &b, 1240, 380, &r, &fl), GOOD_OK);
    assert_true((fl & GOOD_PROJ_IN_IMAGE) && (fl & GOOD_PROJ_IMG_CLIPPED));
    assert_true(r.u_min == 0.0f && r.v_min == 0.0f && r.u_max == 1240.0f && r.v_max == 380.0f);
}

static void test_geometry_projection_behind_not_visible(void **state)
{
    float M[12], uv[2];
    const float p[3] = {-5, 0, 0};
    good_box3d_t b = {{-10, 0, 0}, {4, 2, 2}, 0.3f, 1, 0};
    good_box2d_t r;
    uint32_t fl = 99;
    (void)state;
    camera_forward(M, 700, 620, 190);
    assert_int_equal(good_project_box3d(M, 0.1f, &b, 1240, 380, &r, &fl), GOOD_OK);
    assert_true(fl == 0u);
    assert_true(r.u_min == 0.0f && r.u_max == 0.0f);
    assert_int_equal(good_project_point(M, 0.1f, p, uv), GOOD_ERR_RANGE);
    M[0] = NAN;
    assert_int_equal(good_project_box3d(M, 0.1f, &b, 1240, 380, &r, &fl), GOOD_ERR_RANGE);
    camera_forward(M, 700, 620, 190);
    assert_int_equal(good_project_box3d(M, 0.0f, &b, 1240, 380, &r, &fl), GOOD_ERR_RANGE);
}

static void test_geometry_corners_and_contains(void **state)
{
    good_box3d_t b = {{1, 2, 3}, {4, 2, 1}, GOOD_PI_F / 2, 1, 0};
    float c[8][3];
    const float inside[3] = {1.9f, 3.9f, 3.4f}, outside[3] = {2.5f, 2, 3};
    const float on_face[3] = {1, 4, 3}, nan_p[3] = {NAN, 2, 3};
    (void)state;
    assert_int_equal(good_box3d_corners(&b, c), GOOD_OK);
    /* corner 0 is (+l/2, +w/2) in the box frame: rotated 90 deg -> (-1, +2) */
    good_assert_near_d(c[0][0], 0.0, 1e-6);
    good_assert_near_d(c[0][1], 4.0, 1e-6);
    good_assert_near_d(c[0][2], 2.5, 1e-6);
    good_assert_near_d(c[4][2], 3.5, 1e-6);
    good_assert_near_d(c[2][0], 2.0, 1e-6);
    good_assert_near_d(c[2][1], 0.0, 1e-6);
    assert_true(good_box3d_contains(&b, inside));
    assert_false(good_box3d_contains(&b, outside));
    assert_true(good_box3d_contains(&b, on_face));
    assert_false(good_box3d_contains(&b, nan_p));
    b.size_m[0] = -1.0f;
    assert_int_equal(good_box3d_corners(&b, c), GOOD_ERR_RANGE);
    assert_false(good_box3d_contains(&b, inside));
}

static void test_geometry_iou_2d_exact(void **state)
{
    good_box2d_t a = {0, 0, 10, 10, 1, 0}, b = {5, 0, 15, 10, 1, 0};
    float v;
    (void)state;
    assert_int_equal(good_iou_2d(&a, &a, &v), GOOD_OK);
    assert_true(v == 1.0f);
    assert_int_equal(good_iou_2d(&a, &b, &v), GOOD_OK);
    good_assert_near_d(v, 1.0 / 3.0, 1e-7);
    b.u_min = 10.0f; /* touching */
    assert_int_equal(good_iou_2d(&a, &b, &v), GOOD_OK);
    assert_true(v == 0.0f);
    b.u_min = 20.0f; /* inverted */
    assert_int_equal(good_iou_2d(&a, &b, &v), GOOD_ERR_RANGE);
    assert_true(v == 0.0f);
    b.u_min = NAN;
    assert_int_equal(good_iou_2d(&a, &b, &v), GOOD_ERR_RANGE);
}

static void test_geometry_wrap_pi_in_range(void **state)
{
    good_rng_t r = {12345u};
    int i;
    (void)state;
    assert_true(good_wrap_pi(GOOD_PI_F) == -GOOD_PI_F);
    assert_true(good_wrap_pi(-GOOD_PI_F) == -GOOD_PI_F);
    assert_true(good_wrap_pi(0.5f) == 0.5f);
    /* 3 pi in float is just below 3 pi: it wraps to just below +pi */
    good_assert_near_d(fabsf(good_wrap_pi(3.0f * GOOD_PI_F)), GOOD_PI_D, 1e-6);
    good_assert_near_d(good_wrap_pi(2.0f * GOOD_PI_F + 0.25f), 0.25, 1e-6);
    good_assert_near_d(good_wrap_pi_d(-3.0 * GOOD_PI_D + 0.1), -GOOD_PI_D + 0.1, 1e-12);
    assert_true(isnan(good_wrap_pi(NAN)));
    /* huge finite angles still land in range (found by the pipeline's garbage test) */
    assert_true(good_wrap_pi(7.55578637e22f) >= -GOOD_PI_F && good_wrap_pi(7.55578637e22f) < GOOD_PI_F);
    assert_true(good_wrap_pi(-3e38f) >= -GOOD_PI_F && good_wrap_pi(-3e38f) < GOOD_PI_F);
    assert_true(good_wrap_pi_d(1e300) >= -GOOD_PI_D && good_wrap_pi_d(1e300) < GOOD_PI_D);
    assert_true(isnan(good_wrap_pi(INFINITY)));
    for (i = 0; i < 100000; i++) {
        const float a = (float)good_rng_uniform(&r, -1e4, 1e4);
        const float w = good_wrap_pi(a);
        assert_true(w >= -GOOD_PI_F && w < GOOD_PI_F);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_geometry_bev_table_exact),
        cmocka_unit_test(test_geometry_3d_table_exact),
        cmocka_unit_test(test_geometry_giou_exact),
        cmocka_unit_test(test_geometry_random_properties_hold),
        cmocka_unit_test(test_geometry_convex_polygons_exact),
        cmocka_unit_test(test_geometry_bad_input_gives_status),
        cmocka_unit_test(test_geometry_projection_in_front_exact),
        cmocka_unit_test(test_geometry_projection_partly_behind_clips_near),
        cmocka_unit_test(test_geometry_projection_behind_not_visible),
        cmocka_unit_test(test_geometry_corners_and_contains),
        cmocka_unit_test(test_geometry_iou_2d_exact),
        cmocka_unit_test(test_geometry_wrap_pi_in_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
