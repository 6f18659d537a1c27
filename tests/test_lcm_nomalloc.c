/* SPDX-License-Identifier: MIT */
/* The node's receive-fuse-publish loop without the transport: decode + validate of every input
 * message, frame assembly (with a chunked scan), good_fuser_step, encode of objects and diagnostics.
 * Zero heap calls per frame after a warm-up (the transport's own heap use is measured by the node
 * test over udpm, tests/check_lcm_node.sh). */
#include "good_test.h"

#include <lcm/lcm.h>
#include <string.h>

#include "good/good_lcm.h"
#include "good/good_fuser.h"
#include "heap_guard.h"

static good_lcm_collector_config_t g_ccfg;
static good_lcm_collector_t g_col;
static good_lcm_io_t g_io;
static good_fuser_config_t g_fcfg;
static good_fuser_t g_fuser;
static float g_ws[2 * 8192 * 4];
static unsigned char g_buf[GOOD_LCM_TX_BYTES];
static float g_pts[6000 * 4];

static void one_frame(int k, size_t *n_objects)
{
    static good_object_t out[GOOD_MAX_OBJECTS];
    const int64_t t = 1000000 + 100000 * (int64_t)k;
    good_box3d_t b[2] = {{{15.0f, 1.0f, -0.9f}, {4.1f, 1.7f, 1.5f}, 0.1f, 8.0f, GOOD_CLASS_CAR},
                         {{30.0f, -6.0f, -0.9f}, {4.0f, 1.7f, 1.5f}, 0.0f, -1.0f, GOOD_CLASS_CAR}};
    good_box2d_t d = {510.0f, 190.0f, 625.0f, 265.0f, 0.95f, GOOD_CLASS_CAR};
    good_fuser_stats_t st;
    good_lcm_collector_info_t info;
    good_lcm_diag_t diag;
    good_frame_t f;
    const void *data;
    size_t len, n = 0;
    bool ready;
    uint16_t c;
    for (c = 0; c < 3; c++) {
        assert_int_equal(good_lcm_encode_points_chunk(t, k, g_pts, 6000, c, g_buf, sizeof g_buf, &len), GOOD_OK);
        assert_int_equal(good_lcm_io_ingest(&g_io, GOOD_LCM_CH_POINTS, g_buf, len, t), GOOD_OK);
    }
    assert_int_equal(good_lcm_encode_det2d(t, k, 0, &d, 1, g_buf, sizeof g_buf, &len), GOOD_OK);
    assert_int_equal(good_lcm_io_ingest(&g_io, GOOD_LCM_CH_DET2D, g_buf, len, t), GOOD_OK);
    assert_int_equal(good_lcm_encode_det3d(t, k, b, 2, g_buf, sizeof g_buf, &len), GOOD_OK);
    assert_int_equal(good_lcm_io_ingest(&g_io, GOOD_LCM_CH_DET3D, g_buf, len, t), GOOD_OK);
    assert_int_equal(good_lcm_collector_pop(&g_col, t, &f, &info, &ready), GOOD_OK);
    assert_true(ready);
    assert_int_equal(f.n_points, 6000);
    assert_true(good_fuser_step(&g_fuser, &f, out, GOOD_MAX_OBJECTS, &n, &st) >= 0);
    assert_int_equal(good_lcm_io_encode_objects(&g_io, f.t_us, info.sweep_id, info.cameras_present, out, n, &data,
                                                &len), GOOD_OK);
    memset(&diag, 0, sizeof diag);
    diag.t_us = f.t_us;
    diag.sweep_id = info.sweep_id;
    diag.info = &info;
    diag.stats = &st;
    assert_int_equal(good_lcm_io_encode_diag(&g_io, &diag, &data, &len), GOOD_OK);
    *n_objects = n;
}

static void test_lcm_loop_no_heap_per_frame(void **state)
{
    good_calib_t calib;
    const float P[12] = {700, 0, 620, 0, 0, 700, 190, 0, 0, 0, 1, 0};
    const float R[9] = {0, -1, 0, 0, 0, -1, 1, 0, 0};
    good_heap_counts_t hc;
    size_t i, n = 0;
    int k;
    (void)state;
    for (i = 0; i < 6000u; i++) {
        g_pts[4 * i] = 5.0f + (float)(i % 100) * 0.3f;
        g_pts[4 * i + 1] = -10.0f + (float)(i / 100) * 0.3f;
        g_pts[4 * i + 2] = -1.7f + ((i % 7) == 0 ? 1.0f : 0.0f);
        g_pts[4 * i + 3] = 0.5f;
    }
    memset(&calib, 0, sizeof calib);
    memcpy(calib.cam[0].P, P, sizeof P);
    memcpy(calib.cam[0].T_cam_lidar.R, R, sizeof R);
    calib.cam[0].width_px = 1240.0f;
    calib.cam[0].height_px = 380.0f;
    calib.cam[0].class_mask = 1u << GOOD_CLASS_CAR;
    calib.n_cameras = 1;
    good_lcm_collector_config_default(&g_ccfg);
    g_ccfg.max_points = 8192;
    assert_int_equal(good_lcm_collector_init(&g_col, &g_ccfg, g_ws, sizeof g_ws), GOOD_OK);
    assert_int_equal(good_lcm_io_init(&g_io, NULL, &g_col), GOOD_OK);
    good_fuser_config_default(&g_fcfg);
    assert_int_equal(good_fuser_init(&g_fuser, &g_fcfg, &calib), GOOD_OK);
    for (k = 0; k < 3; k++) one_frame(k, &n); /* warm-up */
    good_heap_guard_begin();
    for (k = 3; k < 53; k++) one_frame(k, &n);
    hc = good_heap_guard_end();
    print_message("50 frames (3 points chunks, 1 image, 1 sweep each): %zu heap calls, %zu objects last frame\n",
                  good_heap_calls(&hc), n);
    assert_int_equal(good_heap_calls(&hc), 0);
    assert_int_equal(n, 1);
    assert_int_equal(g_col.cnt.n_frames, 53);
    good_fuser_deinit(&g_fuser);
}

static int g_got;
static void on_any(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)rbuf;
    (void)channel;
    (void)user;
    g_got++;
}

/* Control: the guard sees LCM's own heap calls inside liblcm (memq:// copies every message), so the
 * zero that the udpm node test measures around lcm_handle / lcm_publish is a measured one. */
static void test_lcm_memq_control_counts_lcm_heap(void **state)
{
    lcm_t *lcm = lcm_create("memq://");
    good_heap_counts_t hc;
    size_t len;
    int k;
    good_box3d_t b = {{15.0f, 1.0f, -0.9f}, {4.1f, 1.7f, 1.5f}, 0.1f, 8.0f, GOOD_CLASS_CAR};
    (void)state;
    assert_non_null(lcm);
    assert_non_null(lcm_subscribe(lcm, GOOD_LCM_CH_DET3D, on_any, NULL));
    assert_int_equal(good_lcm_encode_det3d(1, 1, &b, 1, g_buf, sizeof g_buf, &len), GOOD_OK);
    for (k = 0; k < 3; k++) { /* warm-up */
        assert_int_equal(lcm_publish(lcm, GOOD_LCM_CH_DET3D, g_buf, (unsigned)len), 0);
        assert_int_equal(lcm_handle(lcm), 0);
    }
    good_heap_guard_begin();
    for (k = 0; k < 10; k++) {
        (void)lcm_publish(lcm, GOOD_LCM_CH_DET3D, g_buf, (unsigned)len);
        (void)lcm_handle(lcm);
    }
    hc = good_heap_guard_end();
    print_message("memq:// publish + handle of a %zu-byte message: %.1f allocs, %.1f frees per message\n", len,
                  (double)hc.n_alloc / 10.0, (double)hc.n_free / 10.0);
    assert_int_equal(g_got, 13);
    assert_true(hc.n_alloc > 0u);
    lcm_destroy(lcm);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lcm_loop_no_heap_per_frame),
        cmocka_unit_test(test_lcm_memq_control_counts_lcm_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
