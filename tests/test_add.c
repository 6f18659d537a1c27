/* SPDX-License-Identifier: MIT */
/* Add stage: cuboid from a 2D box on a synthetic KITTI-like rig, the depth
 * sweep, bad input (no points, NaN points, points behind, horizon, border,
 * a frustum over max_points), libccd overlap against IoU3D, config, no heap. */
#include "good_test.h"

#include <math.h>
#include <string.h>

#include "good/good_add.h"
#include "good/good_geometry.h"
#include "good/good_fuser.h"
#include "heap_guard.h"

#define NPTS 40000
static float g_pts[NPTS * 4];
static good_add_config_t g_cfg;
static good_add_state_t g_st;
static float g_ws[GOOD_ADD_WORKSPACE_BYTES(512) / sizeof(float)];
static float g_M[12];
static const float g_plane[3] = {-1.73f, 0.0f, 0.0f};
static good_add_camera_t g_cam;

/* KITTI-like camera: f = 720 px, 1242 x 375, 1.65 m above the road looking
 * along LiDAR +x; LiDAR 1.73 m above the road (camera 0.08 m below it). */
static void rig(void)
{
    good_camera_t c;
    memset(&c, 0, sizeof c);
    c.P[0] = 720.0f; c.P[2] = 621.0f; c.P[5] = 720.0f; c.P[6] = 187.5f; c.P[10] = 1.0f;
    /* camera x = -y_lidar, y = -z_lidar, z = x_lidar */
    c.T_cam_lidar.R[1] = -1.0f; c.T_cam_lidar.R[5] = -1.0f; c.T_cam_lidar.R[6] = 1.0f;
    c.T_cam_lidar.t[1] = -0.08f;
    c.width_px = 1242.0f;
    c.height_px = 375.0f;
    good_camera_matrix(&c, g_M);
    g_cam.M = g_M;
    g_cam.width_px = 1242.0f;
    g_cam.height_px = 375.0f;
    g_cam.w_near_m = 0.1f;
}

static int setup(void **state)
{
    (void)state;
    rig();
    good_add_config_default(&g_cfg);
    return good_add_init(&g_st, &g_cfg, g_ws, sizeof g_ws) == GOOD_OK ? 0 : -1;
}

/* ground points everywhere ahead, plus the visible surfaces of a car at (x, y) */
static size_t scene(const good_box3d_t *car, size_t n_car, good_rng_t *r)
{
    size_t n = 0;
    while (n < NPTS - n_car) {
        g_pts[4 * n + 0] = (float)good_rng_uniform(r, 2, 60);
        g_pts[4 * n + 1] = (float)good_rng_uniform(r, -20, 20);
        g_pts[4 * n + 2] = -1.73f + (float)good_rng_uniform(r, -0.02, 0.02);
        g_pts[4 * n + 3] = 0.0f;
        n++;
    }
    for (; n < NPTS; n++) { /* the car's near face and top: returns inside the box */
        const float a = (float)good_rng_uniform(r, -0.5, -0.3) * car->size_m[0];
        const float b = (float)good_rng_uniform(r, -0.5, 0.5) * car->size_m[1];
        const float c = (float)good_rng_uniform(r, -0.3, 0.5) * car->size_m[2];
        const float cy = cosf(car->yaw), sy = sinf(car->yaw);
        g_pts[4 * n + 0] = car->center[0] + cy * a - sy * b;
        g_pts[4 * n + 1] = car->center[1] + sy * a + cy * b;
        g_pts[4 * n + 2] = car->center[2] + c;
        g_pts[4 * n + 3] = 0.0f;
    }
    return n;
}

static good_box3d_t car_at(float x, float y, float yaw)
{
    good_box3d_t b;
    memset(&b, 0, sizeof b);
    b.center[0] = x;
    b.center[1] = y;
    b.size_m[0] = 3.88f;
    b.size_m[1] = 1.63f;
    b.size_m[2] = 1.53f;
    b.center[2] = -1.73f + 0.5f * b.size_m[2];
    b.yaw = yaw;
    b.class_id = GOOD_CLASS_CAR;
    return b;
}

static good_box2d_t box_of(const good_box3d_t *b)
{
    good_box2d_t r;
    uint32_t fl = 0;
    assert_int_equal(good_project_box3d(g_M, 0.1f, b, 1242.0f, 375.0f, &r, &fl), GOOD_OK);
    r.score = 0.9f;
    r.class_id = b->class_id;
    return r;
}

static void test_add_recovers_depth(void **state)
{
    /* Algorithm 1 with the yaw of the 2D fit at 8-40 m, then with the yaw from the points (the default) */
    static const float dist[8] = {8.0f, 15.0f, 25.0f, 40.0f, 8.0f, 15.0f, 25.0f, 40.0f};
    good_rng_t r;
    int i;
    (void)state;
    r.s = 0x9E3779B97F4A7C15ull * 7u;
    for (i = 0; i < 8; i++) {
        g_cfg.mode = GOOD_ADD_PAPER;
        g_cfg.yaw_points = i < 4 ? 0u : 30u;
        const good_box3d_t car = car_at(dist[i], 1.5f, 0.3f);
        const good_box2d_t b2 = box_of(&car);
        const size_t n = scene(&car, 3000, &r);
        good_box3d_t out;
        good_add_info_t info;
        assert_int_equal(good_add_collect(&g_st, &g_cam, &b2, 1, g_pts, n, 4, NULL, g_plane), GOOD_OK);
        assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_OK);
        assert_int_equal(info.outcome, GOOD_ADD_OK);
        assert_true(info.n_points > 100u); /* non-ground only: the ground points were left out */
        assert_true(info.fit_iou > 0.5f);
        /* the centre within a metre of the truth, along the ray and across it */
        assert_true(fabsf(out.center[0] - car.center[0]) < 1.0f);
        assert_true(fabsf(out.center[1] - car.center[1]) < 0.5f);
        assert_true(fabsf(out.center[2] - car.center[2]) < 0.1f);
        assert_int_equal(out.class_id, GOOD_CLASS_CAR);
        assert_true(out.score == 0.9f);
    }
}

static void test_add_paper_sweep_moves_into_points(void **state)
{
    /* the box says 15 m but the points are 1.4 m farther: the ground ray
     * gives the near estimate, Algorithm 1 walks to the points */
    good_rng_t r;
    good_box3d_t car = car_at(15.0f, 0.0f, 0.0f), far = car_at(16.4f, 0.0f, 0.0f), out;
    const good_box2d_t b2 = box_of(&car);
    good_add_info_t info;
    size_t n;
    (void)state;
    r.s = 0x9E3779B97F4A7C15ull * 8u;
    g_cfg.mode = GOOD_ADD_PAPER;
    n = scene(&far, 3000, &r);
    assert_int_equal(good_add_collect(&g_st, &g_cam, &b2, 1, g_pts, n, 4, NULL, g_plane), GOOD_OK);
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_OK);
    assert_true(info.swept);
    assert_true(info.depth_m > info.depth0_m + 0.5f);
    assert_true(fabsf(out.center[0] - far.center[0]) < 0.6f);
    /* both ways finds it too */
    g_cfg.mode = GOOD_ADD_BOTH_WAYS;
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_OK);
    assert_true(fabsf(out.center[0] - far.center[0]) < 0.6f);
    g_cfg.mode = GOOD_ADD_PAPER;
}

/* ---- Algorithm 1, branch by branch, on hand-placed points ----
 * A car straight ahead (yaw 0) at 15 m: its 2D box's bottom-edge ray meets the road at the near face,
 * x = 15 - 3.88 / 2 = 13.06 m, and the yaw fit (yaw 0) pushes the centre back by l / 2 to x = 15.00 m,
 * y = 0, z = -1.73 + 1.53 / 2 = -0.965 m. The sweep then moves the centre by 0.2 m per step along +x; a
 * point at x = cx0 + o (on the axis, at the centre's height) is inside the cuboid of step i when
 * |o - 0.2 i| <= 1.94. Clusters (5 points each unless said, spread 0.1 m across, inside the width):
 *   A at o = -1.90: inside at step 0 only;  B at o = +2.10: inside at steps 1..20;
 *   C at o = -1.50: inside at steps 0..2;   F at o = +10:  never inside within 20 steps. */
static size_t cluster(size_t n, float x, float z, int k)
{
    int i;
    for (i = 0; i < k; i++, n++) {
        g_pts[4 * n + 0] = x;
        g_pts[4 * n + 1] = -0.2f + 0.1f * (float)(i % 5);
        g_pts[4 * n + 2] = z;
        g_pts[4 * n + 3] = 0.0f;
    }
    return n;
}

static good_box2d_t g_b15;
static good_box3d_t g_init; /* the initial cuboid (GOOD_ADD_NO_SWEEP) */

static int setup_sweep(void **state)
{
    good_add_info_t info;
    size_t n;
    const good_box3d_t car = car_at(15.0f, 0.0f, 0.0f);
    if (setup(state) != 0) {
        return -1;
    }
    g_b15 = box_of(&car);
    g_cfg.bottom_margin_px = -1.0f;
    g_cfg.yaw_points = 0;
    n = cluster(0, 25.0f, -0.965f, 5);
    g_cfg.mode = GOOD_ADD_NO_SWEEP;
    if (good_add_collect(&g_st, &g_cam, &g_b15, 1, g_pts, n, 4, NULL, g_plane) != GOOD_OK ||
        good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &g_init, &info) != GOOD_OK) {
        return -1;
    }
    g_cfg.mode = GOOD_ADD_PAPER;
    return 0;
}

static void sweep_on(size_t n, const float *plane, good_box3d_t *out, good_add_info_t *info)
{
    assert_int_equal(good_add_collect(&g_st, &g_cam, &g_b15, 1, g_pts, n, 4, NULL, plane), GOOD_OK);
    assert_int_equal(g_st.n_pts[0], (uint16_t)n); /* every placed point is a non-ground frustum point */
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, plane, out, info), GOOD_OK);
}

static void test_alg1_initial_cuboid(void **state)
{
    (void)state;
    /* the hand computation above */
    assert_true(fabsf(g_init.center[0] - 15.0f) < 2e-3f);
    assert_true(fabsf(g_init.center[1]) < 1e-3f);
    assert_true(fabsf(g_init.center[2] - (-0.965f)) < 1e-4f);
    assert_true(fabsf(g_init.yaw) < 1e-6f);
}

static void test_alg1_no_drop_keeps_original(void **state)
{
    good_box3d_t out;
    good_add_info_t info;
    const float cx0 = g_init.center[0];
    size_t n;
    (void)state;
    /* F only: the count is 0 at every step, never drops: the original depth and z, not moved */
    n = cluster(0, cx0 + 10.0f, -0.965f, 5);
    sweep_on(n, g_plane, &out, &info);
    assert_false(info.swept);
    assert_true(info.depth_m == info.depth0_m);
    assert_memory_equal(out.center, g_init.center, sizeof out.center);
    assert_int_equal(info.best_count, 0);
    /* B only: the count rises (0 -> 5) and never drops within 20 steps: still the original depth
     * (Algorithm 1 moves only at a drop) */
    n = cluster(0, cx0 + 2.10f, -0.965f, 5);
    sweep_on(n, g_plane, &out, &info);
    assert_false(info.swept);
    assert_memory_equal(out.center, g_init.center, sizeof out.center);
}

static void test_alg1_drop_at_first_step(void **state)
{
    good_box3d_t out;
    good_add_info_t info;
    const float cx0 = g_init.center[0];
    size_t n;
    (void)state;
    /* A: 5 inside at step 0, 0 at step 1: the drop at the first step -> one step back = the original
     * depth, z on the mean ground there (the plane: -1.73 + 0.765) */
    n = cluster(0, cx0 - 1.9f, -0.965f, 5);
    sweep_on(n, g_plane, &out, &info);
    assert_true(info.swept);
    assert_true(info.depth_m == info.depth0_m);
    assert_int_equal(info.best_count, 5);
    assert_true(out.center[0] == g_init.center[0] && out.center[1] == g_init.center[1]);
    assert_true(fabsf(out.center[2] - (-0.965f)) < 1e-6f);
}

static void test_alg1_drop_after_plateau(void **state)
{
    good_box3d_t out;
    good_add_info_t info;
    const float cx0 = g_init.center[0];
    size_t n;
    (void)state;
    /* A (5) + B (6) + C (4): counts 9, 10, 10, 6: the first drop at step 3 -> step 2, the end of the
     * plateau: depth0 + 0.4 m, 10 points */
    n = cluster(0, cx0 - 1.9f, -0.965f, 5);
    n = cluster(n, cx0 + 2.10f, -0.965f, 6);
    n = cluster(n, cx0 - 1.5f, -0.965f, 4);
    sweep_on(n, g_plane, &out, &info);
    assert_true(info.swept);
    assert_int_equal(info.best_count, 10);
    assert_true(fabsf(info.depth_m - (info.depth0_m + 0.4f)) < 1e-4f);
    assert_true(fabsf(out.center[0] - (cx0 + 0.4f)) < 1e-4f);
    assert_true(fabsf(out.center[1] - g_init.center[1]) < 1e-4f);
}

static void test_alg1_z_kept_or_reseated(void **state)
{
    /* A road falling 1 cm per metre: on it the initial cuboid is not at 15 m, so it is re-made on that
     * plane. Five points 1 mm under its top face, 0.5 m ahead of its centre: inside at steps 0..12 when
     * z is kept (the paper: drop at 13 -> depth0 + 2.4 m); out at step 1 when each step's cuboid is
     * re-seated on the road (2 mm lower per step: drop at 1 -> depth0) */
    static const float slope[3] = {-1.73f, -0.01f, 0.0f};
    good_box3d_t init, out;
    good_add_info_t info;
    size_t n;
    (void)state;
    n = cluster(0, 40.0f, -0.965f, 5);
    g_cfg.mode = GOOD_ADD_NO_SWEEP;
    assert_int_equal(good_add_collect(&g_st, &g_cam, &g_b15, 1, g_pts, n, 4, NULL, slope), GOOD_OK);
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, slope, &init, &info), GOOD_OK);
    assert_true(fabsf(init.center[2] - (good_plane_z(slope, init.center[0], init.center[1]) + 0.765f)) < 1e-5f);
    g_cfg.mode = GOOD_ADD_PAPER;
    n = cluster(0, init.center[0] + 0.5f, init.center[2] + 0.765f - 0.001f, 5);
    g_cfg.reseat_z = false;
    sweep_on(n, slope, &out, &info);
    assert_true(info.swept);
    assert_true(fabsf(info.depth_m - (info.depth0_m + 2.4f)) < 1e-3f);
    assert_int_equal(info.best_count, 5);
    /* z after the sweep: the mean ground at the final depth (the plane there) + h / 2 */
    assert_true(fabsf(out.center[2] - (good_plane_z(slope, out.center[0], out.center[1]) + 0.765f)) < 1e-5f);
    g_cfg.reseat_z = true;
    sweep_on(n, slope, &out, &info);
    assert_true(info.swept);
    assert_true(info.depth_m == info.depth0_m);
}

static void test_alg1_both_ways(void **state)
{
    good_box3d_t out;
    good_add_info_t info;
    const float cx0 = g_init.center[0];
    size_t n;
    (void)state;
    g_cfg.mode = GOOD_ADD_BOTH_WAYS;
    /* a cluster at o = +1.0: 5 inside for steps -4..14, a tie: the farthest, step 14 (depth0 + 2.8 m) */
    n = cluster(0, cx0 + 1.0f, -0.965f, 5);
    sweep_on(n, g_plane, &out, &info);
    assert_true(info.swept);
    assert_true(fabsf(info.depth_m - (info.depth0_m + 2.8f)) < 1e-4f);
    /* and 7 at o = -3.0 (inside for steps -20..-6): the most points win, the farthest of them: step -6 */
    n = cluster(n, cx0 - 3.0f, -0.965f, 7);
    sweep_on(n, g_plane, &out, &info);
    assert_int_equal(info.best_count, 7);
    assert_true(fabsf(info.depth_m - (info.depth0_m - 1.2f)) < 1e-4f);
    /* nothing inside anywhere: not moved */
    n = cluster(0, cx0 + 10.0f, -0.965f, 5);
    sweep_on(n, g_plane, &out, &info);
    assert_false(info.swept);
    assert_memory_equal(out.center, g_init.center, sizeof out.center);
    g_cfg.mode = GOOD_ADD_PAPER;
}

static void test_add_truncated_bottom_from_points(void **state)
{
    /* A car 6 m ahead: its near face (4.06 m) is below the image (v = 480 > 375), so the box is cut at
     * v = 375, whose ray meets the road at 720 * 1.65 / 187.5 = 6.34 m: the near side 2.3 m too far.
     * With bottom_margin_px the near side is the 0.2-quantile of the frustum points' distance instead. */
    good_rng_t r;
    const good_box3d_t car = car_at(6.0f, 0.0f, 0.0f);
    good_box2d_t b2 = box_of(&car);
    good_box3d_t out;
    good_add_info_t info;
    size_t n;
    (void)state;
    r.s = 0x9E3779B97F4A7C15ull * 14u;
    g_cfg.bottom_margin_px = -1.0f; /* the default is 2 */
    b2.v_max = fminf(b2.v_max, 375.0f);
    assert_true(b2.v_max == 375.0f);
    n = scene(&car, 3000, &r);
    g_cfg.mode = GOOD_ADD_NO_SWEEP;
    assert_int_equal(good_add_collect(&g_st, &g_cam, &b2, 1, g_pts, n, 4, NULL, g_plane), GOOD_OK);
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_OK);
    assert_false(info.trunc_points);
    assert_true(out.center[0] - car.center[0] > 1.5f); /* the ray alone: too far */
    g_cfg.bottom_margin_px = 2.0f;
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_OK);
    assert_true(info.trunc_points);
    assert_true(fabsf(out.center[0] - car.center[0]) < 0.5f);
    g_cfg.bottom_margin_px = -1.0f;
    g_cfg.mode = GOOD_ADD_PAPER;
}

static void test_add_yaw_from_points(void **state)
{
    /* A car at 20 m turned by 0.65 rad (37 degrees): the 2D fit samples the yaw every 15 degrees, so it is
     * at least 7 degrees off; the L-shape fit to the points of its near face and top recovers it within 5
     * degrees, modulo 180 */
    good_rng_t r;
    const good_box3d_t car = car_at(20.0f, 1.0f, 0.65f);
    const good_box2d_t b2 = box_of(&car);
    good_box3d_t out;
    good_add_info_t info;
    size_t n;
    (void)state;
    r.s = 0x9E3779B97F4A7C15ull * 15u;
    n = scene(&car, 3000, &r);
    g_cfg.yaw_points = 0;
    assert_int_equal(good_add_collect(&g_st, &g_cam, &b2, 1, g_pts, n, 4, NULL, g_plane), GOOD_OK);
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_OK);
    assert_false(info.yaw_from_points);
    assert_true(fabsf(good_wrap_pi(2.0f * (out.yaw - car.yaw))) > 2.0f * 0.122f);
    g_cfg.yaw_points = 45;
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_OK);
    assert_true(info.yaw_from_points);
    assert_true(fabsf(good_wrap_pi(2.0f * (out.yaw - car.yaw))) < 2.0f * 0.0873f);
    g_cfg.yaw_points = 0;
}

static void test_add_bad_points(void **state)
{
    good_rng_t r;
    const good_box3d_t car = car_at(15.0f, 0.0f, 0.0f);
    const good_box2d_t b2 = box_of(&car);
    good_box3d_t out, out_nan;
    good_add_info_t info, info_nan;
    size_t n, i;
    (void)state;
    r.s = 0x9E3779B97F4A7C15ull * 9u;
    /* empty cloud: no points -> rejected (counted by the caller), or camera-only */
    assert_int_equal(good_add_collect(&g_st, &g_cam, &b2, 1, NULL, 0, 4, NULL, g_plane), GOOD_OK);
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_NOTE_REJECTED);
    assert_int_equal(info.outcome, GOOD_ADD_NO_POINTS);
    g_cfg.camera_only = true;
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_OK);
    assert_true(fabsf(out.center[0] - car.center[0]) < 1.0f); /* the ground ray alone */
    g_cfg.camera_only = false;
    /* NaN points are skipped: the same cuboid as without them */
    n = scene(&car, 3000, &r);
    assert_int_equal(good_add_collect(&g_st, &g_cam, &b2, 1, g_pts, n, 4, NULL, g_plane), GOOD_OK);
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_OK);
    for (i = 0; i < n; i += 7) {
        g_pts[4 * i + (i % 3)] = (i % 2) ? NAN : INFINITY;
    }
    assert_int_equal(good_add_collect(&g_st, &g_cam, &b2, 1, g_pts, n, 4, NULL, g_plane), GOOD_OK);
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out_nan, &info_nan), GOOD_OK);
    assert_true(info_nan.n_points < info.n_points);
    assert_true(isfinite(out_nan.center[0]) && fabsf(out_nan.center[0] - out.center[0]) < 0.5f);
    /* points all behind the camera: none in the frustum */
    for (i = 0; i < n; i++) {
        g_pts[4 * i] = -fabsf(isfinite(g_pts[4 * i]) ? g_pts[4 * i] : 5.0f) - 1.0f;
    }
    assert_int_equal(good_add_collect(&g_st, &g_cam, &b2, 1, g_pts, n, 4, NULL, g_plane), GOOD_OK);
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_NOTE_REJECTED);
    assert_int_equal(info.n_points, 0);
}

static void test_add_horizon_border_capacity(void **state)
{
    good_box2d_t b[GOOD_ADD_MAX_CANDIDATES + 1];
    good_box3d_t out;
    good_add_info_t info;
    good_rng_t r;
    const good_box3d_t car = car_at(6.0f, -2.5f, 0.0f);
    size_t n, j;
    (void)state;
    r.s = 0x9E3779B97F4A7C15ull * 10u;
    n = scene(&car, 3000, &r);
    /* a box whose bottom is above the horizon row (187.5): its ray never meets the ground */
    memset(b, 0, sizeof b);
    b[0].u_min = 600; b[0].u_max = 640; b[0].v_min = 100; b[0].v_max = 180; b[0].score = 0.9f;
    b[0].class_id = GOOD_CLASS_CAR;
    /* a box cut by the image's right border */
    b[1] = box_of(&car);
    b[1].u_max = fminf(b[1].u_max, 1242.0f);
    /* a class without a size prior */
    b[2] = b[1];
    b[2].class_id = 5;
    assert_int_equal(good_add_collect(&g_st, &g_cam, b, 3, g_pts, n, 4, NULL, g_plane), GOOD_OK);
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info), GOOD_NOTE_REJECTED);
    assert_int_equal(info.outcome, GOOD_ADD_HORIZON);
    assert_true(good_add_build(&g_st, 1, &g_cam, NULL, g_plane, &out, &info) >= 0);
    assert_true(info.outcome == GOOD_ADD_OK && isfinite(out.center[0]) && isfinite(out.center[1]));
    assert_int_equal(good_add_build(&g_st, 2, &g_cam, NULL, g_plane, &out, &info), GOOD_ERR_RANGE);
    assert_int_equal(info.outcome, GOOD_ADD_INVALID);
    /* over the candidate capacity: refused, nothing written */
    for (j = 0; j <= GOOD_ADD_MAX_CANDIDATES; j++) {
        b[j] = b[1];
    }
    assert_int_equal(good_add_collect(&g_st, &g_cam, b, GOOD_ADD_MAX_CANDIDATES + 1, g_pts, n, 4, NULL, g_plane),
                     GOOD_ERR_CAPACITY);
}

static void test_add_frustum_over_capacity(void **state)
{
    /* 20000 car points in one frustum, 512 kept: thinned evenly and counted */
    good_rng_t r;
    const good_box3d_t car = car_at(12.0f, 0.0f, 0.0f);
    const good_box2d_t b2 = box_of(&car);
    good_box3d_t out1, out2;
    good_add_info_t info;
    size_t n;
    (void)state;
    r.s = 0x9E3779B97F4A7C15ull * 11u;
    n = scene(&car, 20000, &r);
    assert_int_equal(good_add_collect(&g_st, &g_cam, &b2, 1, g_pts, n, 4, NULL, g_plane), GOOD_OK);
    assert_true(g_st.n_decimated > 10000u);
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out1, &info), GOOD_OK);
    assert_true(info.n_points <= 512u && info.n_points >= 256u);
    assert_true(fabsf(out1.center[0] - car.center[0]) < 1.0f);
    /* deterministic */
    assert_int_equal(good_add_collect(&g_st, &g_cam, &b2, 1, g_pts, n, 4, NULL, g_plane), GOOD_OK);
    assert_int_equal(good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out2, &info), GOOD_OK);
    assert_memory_equal(out1.center, out2.center, sizeof out1.center);
    assert_true(out1.yaw == out2.yaw);
}

static void test_add_overlap_matches_iou(void **state)
{
    /* libccd GJK says "overlap" exactly when the exact 3D IoU of the shrunk boxes is > 0
     * (away from touching: pairs within 1 mm of contact are skipped) */
    good_rng_t r;
    int i, n_hit = 0, n_checked = 0;
    (void)state;
    r.s = 0x9E3779B97F4A7C15ull * 12u;
    for (i = 0; i < 4000; i++) {
        good_box3d_t a = car_at(0.0f, 0.0f, (float)good_rng_uniform(&r, -3.1, 3.1));
        good_box3d_t b = car_at((float)good_rng_uniform(&r, -5, 5), (float)good_rng_uniform(&r, -4, 4),
                                (float)good_rng_uniform(&r, -3.1, 3.1));
        good_box3d_t as = a, bs = b, grown;
        float iou = 0.0f, iou_g = 0.0f;
        int k;
        b.center[2] += (float)good_rng_uniform(&r, -2, 2);
        bs = b;
        for (k = 0; k < 3; k++) {
            as.size_m[k] *= 0.9f;
            bs.size_m[k] *= 0.9f;
        }
        assert_int_equal(good_iou_3d(&as, &bs, &iou), GOOD_OK);
        grown = bs;
        for (k = 0; k < 3; k++) {
            grown.size_m[k] += 0.002f;
        }
        assert_int_equal(good_iou_3d(&as, &grown, &iou_g), GOOD_OK);
        if ((iou > 0.0f) != (iou_g > 0.0f)) {
            continue; /* within a millimetre of touching */
        }
        n_checked++;
        n_hit += iou > 0.0f;
        assert_int_equal(good_add_overlap(&a, &b, 0.9f, 100), iou > 0.0f);
    }
    assert_true(n_checked > 3900 && n_hit > 500 && n_hit < n_checked - 500);
}

static void test_add_config_and_workspace(void **state)
{
    good_add_config_t c;
    good_add_state_t s;
    (void)state;
    good_add_config_default(&c);
    assert_int_equal(good_add_init(&s, &c, g_ws, sizeof g_ws - 4), GOOD_ERR_WORKSPACE);
    assert_int_equal(good_add_init(&s, &c, NULL, 0), GOOD_ERR_WORKSPACE);
    c.step_m = NAN;
    assert_int_equal(good_add_init(&s, &c, g_ws, sizeof g_ws), GOOD_ERR_INVAL);
    good_add_config_default(&c);
    c.size_prior[1][1] = -1.0f;
    assert_int_equal(good_add_init(&s, &c, g_ws, sizeof g_ws), GOOD_ERR_INVAL);
    good_add_config_default(&c);
    c.n_steps = 0;
    assert_int_equal(good_add_init(&s, &c, g_ws, sizeof g_ws), GOOD_ERR_INVAL);
    good_add_config_default(&c);
    c.max_points = 9000;
    assert_int_equal(good_add_init(&s, &c, g_ws, sizeof g_ws), GOOD_ERR_INVAL);
}

static void test_add_zero_heap(void **state)
{
    good_rng_t r;
    const good_box3d_t car = car_at(20.0f, 2.0f, 1.0f);
    const good_box2d_t b2 = box_of(&car);
    good_box3d_t out;
    good_add_info_t info;
    good_heap_counts_t c;
    size_t n;
    (void)state;
    r.s = 0x9E3779B97F4A7C15ull * 13u;
    n = scene(&car, 3000, &r);
    good_heap_guard_begin();
    (void)good_add_collect(&g_st, &g_cam, &b2, 1, g_pts, n, 4, NULL, g_plane);
    (void)good_add_build(&g_st, 0, &g_cam, NULL, g_plane, &out, &info);
    (void)good_add_overlap(&out, &car, 0.9f, 100);
    c = good_heap_guard_end();
    assert_int_equal(good_heap_calls(&c), 0);
    assert_int_equal(info.outcome, GOOD_ADD_OK);
    assert_true(good_add_overlap(&out, &car, 0.9f, 100));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_add_recovers_depth, setup),
        cmocka_unit_test_setup(test_add_paper_sweep_moves_into_points, setup),
        cmocka_unit_test_setup(test_alg1_initial_cuboid, setup_sweep),
        cmocka_unit_test_setup(test_alg1_no_drop_keeps_original, setup_sweep),
        cmocka_unit_test_setup(test_alg1_drop_at_first_step, setup_sweep),
        cmocka_unit_test_setup(test_alg1_drop_after_plateau, setup_sweep),
        cmocka_unit_test_setup(test_alg1_z_kept_or_reseated, setup_sweep),
        cmocka_unit_test_setup(test_alg1_both_ways, setup_sweep),
        cmocka_unit_test_setup(test_add_truncated_bottom_from_points, setup),
        cmocka_unit_test_setup(test_add_yaw_from_points, setup),
        cmocka_unit_test_setup(test_add_bad_points, setup),
        cmocka_unit_test_setup(test_add_horizon_border_capacity, setup),
        cmocka_unit_test_setup(test_add_frustum_over_capacity, setup),
        cmocka_unit_test(test_add_overlap_matches_iou),
        cmocka_unit_test(test_add_config_and_workspace),
        cmocka_unit_test_setup(test_add_zero_heap, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
