/* SPDX-License-Identifier: MIT */
/* The fuser: accounting of every input, bad input, several cameras, no heap. */
#include "good_test.h"

#include <string.h>

#include "good/good_geometry.h"
#include "good/good_fuser.h"
#include "heap_guard.h"

/* camera 0 looks along LiDAR +x, camera 1 45 degrees to the left; 700 px focal, 1240 x 380 */
static void camera_along(good_camera_t *c, float yaw)
{
    const float P[12] = {700, 0, 620, 0, 0, 700, 190, 0, 0, 0, 1, 0};
    const float cy = cosf(yaw), sy = sinf(yaw);
    /* optical axes: z_cam = (cy, sy, 0), x_cam = (sy, -cy, 0), y_cam = (0, 0, -1) */
    const float R[9] = {sy, -cy, 0, 0, 0, -1, cy, sy, 0};
    memset(c, 0, sizeof *c);
    memcpy(c->P, P, sizeof P);
    memcpy(c->T_cam_lidar.R, R, sizeof R);
    c->width_px = 1240;
    c->height_px = 380;
    c->class_mask = (1u << GOOD_CLASS_CAR) | (1u << GOOD_CLASS_PEDESTRIAN);
}

static good_calib_t g_calib;
static good_fuser_config_t g_cfg;
static good_fuser_t g_fuser;
static float g_ws[(200u * 200u * 12u + GOOD_ADD_WORKSPACE_BYTES(512)) / sizeof(float) + 16u];

static int setup(void **state)
{
    (void)state;
    memset(&g_calib, 0, sizeof g_calib);
    camera_along(&g_calib.cam[0], 0.0f);
    camera_along(&g_calib.cam[1], GOOD_PI_F / 4.0f); /* overlaps camera 0 */
    g_calib.n_cameras = 2;
    good_fuser_config_default(&g_cfg);
    if (good_fuser_init(&g_fuser, &g_cfg, &g_calib) != GOOD_OK) {
        return -1;
    }
    assert_true(good_fuser_workspace_bytes(&g_cfg) <= sizeof g_ws);
    return good_fuser_set_workspace(&g_fuser, g_ws, sizeof g_ws) == GOOD_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    good_fuser_deinit(&g_fuser);
    return 0;
}

static good_box3d_t car(float x, float y, float raw_score)
{
    good_box3d_t b = {{x, y, -0.95f}, {4.0f, 1.7f, 1.5f}, 0.1f, raw_score, GOOD_CLASS_CAR};
    return b;
}

static good_box2d_t seen(int cam, const good_box3d_t *b)
{
    float M[12];
    good_box2d_t r;
    uint32_t fl;
    good_camera_matrix(&g_calib.cam[cam], M);
    assert_int_equal(good_project_box3d(M, 0.1f, b, 1240, 380, &r, &fl), GOOD_OK);
    assert_true(fl & GOOD_PROJ_IN_IMAGE);
    r.score = 0.9f;
    r.class_id = b->class_id;
    return r;
}

static void check_identity(const good_fuser_stats_t *s)
{
    assert_int_equal(s->n_in_3d, s->drop_3d_invalid + s->drop_3d_class + s->drop_3d_capacity + s->n_refined +
                                     s->n_matched_unrefined + s->n_refine_skipped + s->n_kept + s->n_deleted + s->drop_3d_output);
    assert_int_equal(s->n_in_2d, s->drop_2d_invalid + s->drop_2d_class + s->drop_2d_capacity + s->drop_2d_camera +
                                     s->drop_2d_outside + s->n_matched_2d + s->n_unmatched_2d);
    assert_int_equal(s->n_unmatched_2d, s->n_added + s->add_off + s->add_ineligible + s->add_explained +
                                            s->add_horizon + s->add_no_points + s->add_duplicate + s->add_capacity);
    assert_int_equal(s->n_out, s->n_refined + s->n_matched_unrefined + s->n_refine_skipped + s->n_kept + s->n_added);
    /* the library's own check agrees, and fails on a counter one off */
    assert_true(good_fuser_stats_consistent(s));
    {
        good_fuser_stats_t t = *s;
        t.n_deleted++;
        assert_false(good_fuser_stats_consistent(&t));
        t = *s;
        t.add_duplicate++;
        assert_false(good_fuser_stats_consistent(&t));
    }
}

static void test_fuser_empty_frame_is_fine(void **state)
{
    good_frame_t fr;
    good_object_t out[4];
    good_fuser_stats_t s;
    size_t n = 9;
    (void)state;
    memset(&fr, 0, sizeof fr);
    fr.cam[0].present = fr.cam[1].present = true;
    assert_int_equal(good_fuser_step(&g_fuser, &fr, out, 4, &n, &s), GOOD_OK);
    assert_int_equal(n, 0);
    check_identity(&s);
}

static void test_fuser_match_refine_keep_delete(void **state)
{
    good_box3d_t b3[3];
    good_box2d_t b2[1];
    good_frame_t fr;
    good_object_t out[8];
    good_fuser_stats_t s;
    size_t n, k;
    int n_ref = 0, n_kept = 0;
    (void)state;
    b3[0] = car(15, 1, 8.0f);   /* seen by camera 0: matched */
    b3[1] = car(25, -3, -1.0f); /* in camera 0's view, weak, no 2D box: deleted */
    b3[2] = car(-20, 0, -1.0f); /* behind both cameras, weak: nobody could confirm it: kept */
    b2[0] = seen(0, &b3[0]);
    memset(&fr, 0, sizeof fr);
    fr.boxes3d = b3;
    fr.n_boxes3d = 3;
    fr.cam[0].boxes = b2;
    fr.cam[0].n_boxes = 1;
    fr.cam[0].present = true;
    fr.cam[1].present = true;
    assert_int_equal(good_fuser_step(&g_fuser, &fr, out, 8, &n, &s), GOOD_OK);
    check_identity(&s);
    assert_int_equal(s.n_matched, 1);
    assert_int_equal(s.n_deleted, 1);
    assert_int_equal(s.n_kept, 1);
    assert_int_equal(n, 2);
    for (k = 0; k < n; k++) {
        if (out[k].provenance == GOOD_PROV_REFINED) {
            n_ref++;
            assert_int_equal(out[k].idx_3d, 0);
            assert_int_equal(out[k].idx_2d, 0);
            assert_int_equal(out[k].camera, 0);
            assert_true(out[k].box.score >= out[k].score_3d && out[k].box.score <= 1.0f);
        } else {
            n_kept++;
            assert_int_equal(out[k].provenance, GOOD_PROV_KEPT);
            assert_int_equal(out[k].idx_3d, 2);
        }
    }
    assert_int_equal(n_ref, 1);
    assert_int_equal(n_kept, 1);
    /* camera 0 missing: nothing is deleted on its account */
    fr.cam[0].present = false;
    assert_int_equal(good_fuser_step(&g_fuser, &fr, out, 8, &n, &s), GOOD_OK);
    check_identity(&s);
    assert_int_equal(s.n_deleted, 0);
    assert_int_equal(s.n_kept, 3);
    assert_int_equal(s.n_cameras_missing, 1);
    assert_int_equal(s.drop_2d_camera, 1);
}

/* One frame through a fuser freshly made with cfg (on the shared workspace), its counters checked. */
static void step_with(good_fuser_t *f, const good_fuser_config_t *cfg, const good_frame_t *fr, good_object_t *out,
                      size_t cap, size_t *n, good_fuser_stats_t *s)
{
    assert_int_equal(good_fuser_init(f, cfg, &g_calib), GOOD_OK);
    assert_int_equal(good_fuser_set_workspace(f, g_ws, sizeof g_ws), GOOD_OK);
    assert_int_equal(good_fuser_step(f, fr, out, cap, n, s), GOOD_OK);
    check_identity(s);
}

/* The refine gates: a 2D box that agrees with the detection's projection (IoU >= refine_gate_iou2d_max) or
 * touches the image border passes the detection as it came (refine_status 3, counted in n_refine_gated, a
 * part of n_refined); the gates off (the paper's default), the same box is refined. */
static void test_fuser_refine_gates(void **state)
{
    good_box3d_t b3[2];
    good_box2d_t b2[2];
    good_frame_t fr;
    good_object_t out[4];
    good_fuser_stats_t s;
    good_fuser_config_t cfg = g_cfg;
    good_fuser_t f;
    size_t n, k;
    (void)state;
    b3[0] = car(15, 1, 8.0f);
    b3[0].size_m[0] = 5.0f;      /* l/w 2.9: the shape prior pulls it (refine would move it) */
    b2[0] = seen(0, &b3[0]);     /* IoU 1 with its projection: agrees */
    b3[1] = car(12, 4.8f, 8.0f); /* towards the image's left edge */
    b2[1] = seen(0, &b3[1]);
    assert_true(b2[1].u_min > 2.0f);
    b2[1].u_min = 0.0f; /* truncated by the border: grown to the edge */
    memset(&fr, 0, sizeof fr);
    fr.boxes3d = b3;
    fr.n_boxes3d = 2;
    fr.cam[0].boxes = b2;
    fr.cam[0].n_boxes = 2;
    fr.cam[0].present = fr.cam[1].present = true;
    /* the default gates off the border: the truncated box passes */
    assert_true(g_cfg.refine_gate_border_px == 2.0f);
    assert_int_equal(good_fuser_step(&g_fuser, &fr, out, 4, &n, &s), GOOD_OK);
    check_identity(&s);
    assert_int_equal(s.n_refine_gated, 1);
    /* the gates off (the paper): both refined and moved */
    cfg.refine_gate_border_px = -1.0f;
    step_with(&f, &cfg, &fr, out, 4, &n, &s);
    assert_int_equal(s.n_refined, 2);
    assert_int_equal(s.n_refine_gated, 0);
    for (k = 0; k < n; k++) {
        assert_int_equal(out[k].refine_status, 1);
    }
    assert_true(fabsf(out[0].box.size_m[0] - b3[out[0].idx_3d].size_m[0]) +
                    fabsf(out[1].box.size_m[0] - b3[out[1].idx_3d].size_m[0]) > 0.01f);
    /* both gates on: both pass unchanged, one for each gate */
    cfg.refine_gate_iou2d_max = 0.9f;
    cfg.refine_gate_border_px = 2.0f;
    step_with(&f, &cfg, &fr, out, 4, &n, &s);
    assert_int_equal(n, 2);
    assert_int_equal(s.n_refined, 2);
    assert_int_equal(s.n_refine_gated, 2);
    assert_int_equal(s.refine_evals, 0);
    for (k = 0; k < n; k++) {
        const good_box3d_t *d = &b3[out[k].idx_3d];
        assert_int_equal(out[k].refine_status, 3);
        assert_int_equal(out[k].provenance, GOOD_PROV_REFINED);
        assert_memory_equal(out[k].box.center, d->center, sizeof d->center);
        assert_memory_equal(out[k].box.size_m, d->size_m, sizeof d->size_m);
        assert_true(out[k].box.yaw == d->yaw);
    }
    /* the border gate alone: the agreeing box is refined again, the truncated one is not */
    cfg.refine_gate_iou2d_max = 1.0f;
    step_with(&f, &cfg, &fr, out, 4, &n, &s);
    assert_int_equal(s.n_refine_gated, 1);
    for (k = 0; k < n; k++) {
        assert_int_equal(out[k].refine_status, out[k].idx_3d == 1 ? 3 : 1);
    }
    /* a counter past its whole is caught */
    s.n_refine_gated = s.n_refined + 1u;
    assert_false(good_fuser_stats_consistent(&s));
    /* out-of-range gates are refused */
    cfg.refine_gate_iou2d_max = 0.0f;
    assert_int_equal(good_fuser_init(&f, &cfg, &g_calib), GOOD_ERR_INVAL);
    cfg.refine_gate_iou2d_max = 1.0f;
    cfg.refine_gate_iou2d_min = 1.5f;
    assert_int_equal(good_fuser_init(&f, &cfg, &g_calib), GOOD_ERR_INVAL);
    cfg.refine_gate_iou2d_min = 0.0f;
    cfg.refine_gate_border_px = NAN;
    assert_int_equal(good_fuser_init(&f, &cfg, &g_calib), GOOD_ERR_INVAL);
    /* the shared workspace is g_fuser's again */
    assert_int_equal(good_fuser_set_workspace(&g_fuser, g_ws, sizeof g_ws), GOOD_OK);
}

/* good_fuser_track_step is good_fuser_step then good_track_step, with the tracked boxes as the output: the
 * same objects as the two steps called by hand, over frames, with and without a tracker; notes pass on. */
static void test_fuser_fuse_track_step_is_the_two_steps(void **state)
{
    static good_track_state_t trk_hand, trk_glue;
    static good_track_config_t tcfg;
    static good_object_t fused_hand[8], fused_glue[8], out_hand[GOOD_MAX_TRACKS + 8], out_glue[GOOD_MAX_TRACKS + 8];
    good_box3d_t b3[3];
    good_box2d_t b2[1];
    good_frame_t fr;
    good_fuser_stats_t s_hand, s_glue;
    good_track_stats_t t_hand, t_glue;
    good_fuser_track_result_t res;
    size_t n_hand, n_out_hand;
    int k;
    (void)state;
    good_track_config_default(&tcfg);
    assert_int_equal(good_track_init(&trk_hand, &tcfg), GOOD_OK);
    assert_int_equal(good_track_init(&trk_glue, &tcfg), GOOD_OK);
    for (k = 0; k < 4; k++) {
        b3[0] = car(15.0f + 0.5f * (float)k, 1, 8.0f);
        b3[1] = car(25, -3, -1.0f);
        b3[2] = car(-20, 0, -1.0f);
        b2[0] = seen(0, &b3[0]);
        memset(&fr, 0, sizeof fr);
        fr.t_us = 100000 * (int64_t)k;
        fr.boxes3d = b3;
        fr.n_boxes3d = 3;
        fr.cam[0].boxes = b2;
        fr.cam[0].n_boxes = 1;
        fr.cam[0].present = fr.cam[1].present = true;
        /* by hand */
        assert_true(good_fuser_step(&g_fuser, &fr, fused_hand, 8, &n_hand, &s_hand) >= 0);
        assert_true(good_track_step(&trk_hand, fr.t_us, fused_hand, n_hand, NULL, out_hand,
                                    sizeof out_hand / sizeof out_hand[0], &n_out_hand, &t_hand) >= 0);
        /* the glue */
        assert_true(good_fuser_track_step(&g_fuser, &trk_glue, &fr, NULL, fused_glue, 8, out_glue,
                                          sizeof out_glue / sizeof out_glue[0], &res, &s_glue, &t_glue) >= 0);
        assert_true(res.tracked);
        assert_ptr_equal(res.objs, out_glue);
        assert_int_equal(res.n_fused, n_hand);
        assert_int_equal(res.n_objs, n_out_hand);
        assert_memory_equal(fused_glue, fused_hand, n_hand * sizeof fused_hand[0]);
        assert_memory_equal(out_glue, out_hand, n_out_hand * sizeof out_hand[0]);
        assert_int_equal(t_glue.n_in, t_hand.n_in);
        assert_int_equal(s_glue.n_out, s_hand.n_out);
        assert_int_equal(res.t_track_us, 0); /* no clock in this config */
    }
    /* no tracker: the fused objects are the output, the tracker's counters zero */
    assert_int_equal(good_fuser_track_step(&g_fuser, NULL, &fr, NULL, fused_glue, 8, NULL, 0, &res, &s_glue, &t_glue),
                     GOOD_OK);
    assert_false(res.tracked);
    assert_ptr_equal(res.objs, fused_glue);
    assert_int_equal(res.n_objs, res.n_fused);
    assert_int_equal(res.n_objs, s_glue.n_out);
    assert_int_equal(t_glue.n_in, 0);
    /* the fuser's note comes first: an output capacity of 1 truncates (2 objects) */
    assert_int_equal(good_fuser_track_step(&g_fuser, &trk_glue, &fr, NULL, fused_glue, 1, out_glue,
                                           sizeof out_glue / sizeof out_glue[0], &res, &s_glue, &t_glue),
                     GOOD_NOTE_TRUNCATED);
    assert_int_equal(res.fuse_status, GOOD_NOTE_TRUNCATED);
    assert_int_equal(res.n_fused, 1);
    assert_true(res.tracked);
    /* then the tracker's: no room for its output */
    assert_int_equal(good_fuser_track_step(&g_fuser, &trk_glue, &fr, NULL, fused_glue, 8, out_glue, 0, &res,
                                           &s_glue, &t_glue),
                     GOOD_NOTE_TRUNCATED);
    assert_int_equal(res.fuse_status, GOOD_OK);
    assert_int_equal(res.track_status, GOOD_NOTE_TRUNCATED);
    assert_int_equal(res.n_objs, 0);
}

/* A car 30 degrees to the left is in both cameras' views: matched once. */
static void test_fuser_two_cameras_match_once(void **state)
{
    good_box3d_t b3 = car(14, 8, 8.0f);
    good_box2d_t b2a = seen(0, &b3), b2b = seen(1, &b3);
    good_frame_t fr;
    good_object_t out[4];
    good_fuser_stats_t s;
    size_t n;
    (void)state;
    memset(&fr, 0, sizeof fr);
    fr.boxes3d = &b3;
    fr.n_boxes3d = 1;
    fr.cam[0].boxes = &b2a;
    fr.cam[0].n_boxes = 1;
    fr.cam[0].present = true;
    fr.cam[1].boxes = &b2b;
    fr.cam[1].n_boxes = 1;
    fr.cam[1].present = true;
    assert_int_equal(good_fuser_step(&g_fuser, &fr, out, 4, &n, &s), GOOD_OK);
    check_identity(&s);
    assert_int_equal(n, 1);
    assert_int_equal(s.n_matched, 1);
    assert_int_equal(s.n_matched_2d, 1);
    assert_int_equal(s.n_unmatched_2d, 1); /* the other camera's box is left for the add stage */
    assert_true(out[0].score_2d == 0.9f);

    /* GOOD_MULTICAM_BOTH: both cameras' boxes are the object's (none left for add), the highest 2D score */
    good_fuser_deinit(&g_fuser);
    g_cfg.multicam = GOOD_MULTICAM_BOTH;
    assert_int_equal(good_fuser_init(&g_fuser, &g_cfg, &g_calib), GOOD_OK);
    assert_int_equal(good_fuser_set_workspace(&g_fuser, g_ws, sizeof g_ws), GOOD_OK);
    b2a.score = 0.6f;
    b2b.score = 0.8f;
    assert_int_equal(good_fuser_step(&g_fuser, &fr, out, 4, &n, &s), GOOD_OK);
    check_identity(&s);
    assert_int_equal(n, 1);
    assert_int_equal(s.n_matched, 1);
    assert_int_equal(s.n_matched_2d, 2);
    assert_int_equal(s.n_unmatched_2d, 0);
    assert_true(out[0].score_2d == 0.8f);
    g_cfg.multicam = GOOD_MULTICAM_BEST;
    assert_int_equal(good_fuser_step(&g_fuser, &fr, out, 4, &n, &s), GOOD_OK); /* the config is by pointer */
    assert_int_equal(s.n_matched_2d, 1);
    g_cfg.multicam = 2;
    good_fuser_deinit(&g_fuser);
    assert_int_equal(good_fuser_init(&g_fuser, &g_cfg, &g_calib), GOOD_ERR_INVAL);
    g_cfg.multicam = GOOD_MULTICAM_BEST;
    assert_int_equal(good_fuser_init(&g_fuser, &g_cfg, &g_calib), GOOD_OK);
    assert_int_equal(good_fuser_set_workspace(&g_fuser, g_ws, sizeof g_ws), GOOD_OK);
}

static void test_fuser_bad_input_is_counted(void **state)
{
    static good_box3d_t b3[300];
    static good_box2d_t b2[100];
    good_frame_t fr;
    static good_object_t out[GOOD_MAX_OBJECTS];
    good_fuser_stats_t s;
    size_t n, i;
    good_status_t st;
    (void)state;
    for (i = 0; i < 300; i++) {
        b3[i] = car(10.0f + (float)(i % 30), -10.0f + (float)(i / 30) * 2.0f, 10.0f + (float)i * 0.01f);
    }
    b3[0].center[0] = NAN;
    b3[1].size_m[1] = -1.0f;
    b3[2].size_m[2] = 0.0f;
    b3[3].yaw = INFINITY;
    b3[4].class_id = 99;
    b3[5].class_id = -1;
    b3[6].score = NAN;
    for (i = 0; i < 100; i++) {
        good_box2d_t b = {(float)i * 10.0f, 100, (float)i * 10.0f + 30.0f, 160, 0.5f, GOOD_CLASS_CAR};
        b2[i] = b;
    }
    b2[0].u_max = -5.0f;                         /* inverted */
    b2[1].v_min = NAN;                           /* NaN */
    b2[2].class_id = 77;                         /* unknown class */
    b2[3].u_min = 5000.0f, b2[3].u_max = 5100.0f; /* outside the image */
    memset(&fr, 0, sizeof fr);
    fr.boxes3d = b3;
    fr.n_boxes3d = 300; /* over GOOD_MAX_BOXES_3D */
    fr.cam[0].boxes = b2;
    fr.cam[0].n_boxes = 100; /* over GOOD_MAX_BOXES_2D */
    fr.cam[0].present = true;
    fr.cam[1].present = true;
    fr.cam[2].boxes = b2; /* camera 2 is not in the calibration */
    fr.cam[2].n_boxes = 5;
    st = good_fuser_step(&g_fuser, &fr, out, GOOD_MAX_OBJECTS, &n, &s);
    assert_int_equal(st, GOOD_NOTE_TRUNCATED);
    check_identity(&s);
    assert_int_equal(s.drop_3d_invalid, 5);
    assert_int_equal(s.drop_3d_class, 2);
    assert_int_equal(s.drop_3d_capacity, 300 - 7 - GOOD_MAX_BOXES_3D);
    assert_int_equal(s.drop_2d_invalid, 2);
    assert_int_equal(s.drop_2d_class, 1);
    assert_int_equal(s.drop_2d_outside, 1);
    assert_int_equal(s.drop_2d_camera, 5);
    print_message("300 3D / 105 2D in: %u matched, %u kept, %u deleted, %u out, %u 2D unmatched\n", s.n_matched,
                  s.n_kept, s.n_deleted, s.n_out, s.n_unmatched_2d);
    /* the highest scores were kept: every output's input index is >= 300 - capacity - 1 */
    for (i = 0; i < n; i++) {
        assert_true(out[i].idx_3d >= 300 - GOOD_MAX_BOXES_3D - 7);
        assert_true(isfinite(out[i].box.center[0]) && out[i].box.size_m[0] > 0.0f);
    }
    /* a small output array: the rest is counted, not lost */
    st = good_fuser_step(&g_fuser, &fr, out, 3, &n, &s);
    assert_int_equal(st, GOOD_NOTE_TRUNCATED);
    assert_int_equal(n, 3);
    check_identity(&s);
    assert_true(s.drop_3d_output > 0u);
}

static void test_fuser_bad_calibration_rejected(void **state)
{
    good_calib_t c = g_calib;
    good_fuser_t f;
    good_fuser_config_t cfg;
    (void)state;
    good_fuser_config_default(&cfg);
    c.cam[1].P[0] = 0.0f;
    c.cam[1].P[5] = 0.0f; /* singular intrinsics */
    assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_ERR_RANGE);
    c = g_calib;
    c.cam[0].T_cam_lidar.t[1] = NAN;
    assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_ERR_RANGE);
    {
        int e;
        c = g_calib; /* an extrinsic "rotation" scaled by 2 (replay fault calib-bad) */
        for (e = 0; e < 9; e++) c.cam[1].T_cam_lidar.R[e] *= 2.0f;
        assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_ERR_RANGE);
        c = g_calib; /* mirrored: orthonormal, det -1 */
        for (e = 0; e < 3; e++) c.cam[0].T_cam_lidar.R[3 + e] = -c.cam[0].T_cam_lidar.R[3 + e];
        assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_ERR_RANGE);
        c = g_calib; /* 5e-4 off orthonormal still passes (float round-off of composed transforms) */
        c.cam[0].T_cam_lidar.R[0] *= 1.0005f;
        assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_OK);
        good_fuser_deinit(&f);
    }
    c = g_calib;
    c.n_cameras = GOOD_MAX_CAMERAS + 1;
    assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_ERR_CAPACITY);
    c = g_calib;
    cfg.max_boxes_3d = GOOD_MAX_BOXES_3D + 1;
    assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_ERR_CAPACITY);
}

/* The ground plane has one source of truth, ground.plane: ground_plane (its old copy) must agree. */
static void test_fuser_ground_plane_copies_must_agree(void **state)
{
    good_fuser_t f;
    good_fuser_config_t cfg;
    (void)state;
    good_fuser_config_default(&cfg);
    assert_float_equal(cfg.ground_plane[0], cfg.ground.plane[0], 0.0f); /* the defaults agree */
    assert_float_equal(cfg.ground_plane[2], cfg.ground.plane[2], 0.0f);
    cfg.ground.plane[0] = -1.5f; /* one copy changed */
    assert_int_equal(good_fuser_init(&f, &cfg, &g_calib), GOOD_ERR_INVAL);
    cfg.ground.plane[0] = cfg.ground_plane[0];
    cfg.ground_plane[1] = 0.01f;
    assert_int_equal(good_fuser_init(&f, &cfg, &g_calib), GOOD_ERR_INVAL);
    cfg.ground.plane[1] = 0.01f; /* both */
    assert_int_equal(good_fuser_init(&f, &cfg, &g_calib), GOOD_OK);
    good_fuser_deinit(&f);
}

/* The grid's area from the cameras' view (ground_view_margin_m): cameras 0 and 1 look forward (41.5 degrees
 * to each side of +x, and 45 degrees left of that) from the LiDAR's origin, so their view starts at x = 0 and
 * spans y; grown by the margin (4 m) and the grid's reach ((8 + 4 + 1) x 0.5 m): x from -10.5 m, cell 79 of
 * the default 200. A margin < 0, a camera looking back, or one looking straight down: the whole grid. */
static void test_fuser_ground_area_from_the_view(void **state)
{
    good_fuser_t f;
    good_fuser_config_t cfg;
    good_calib_t c = g_calib;
    (void)state;
    assert_int_equal(g_fuser.ground.ax0, 79); /* the fixture: the defaults */
    assert_int_equal(g_fuser.ground.ax1, 200);
    assert_int_equal(g_fuser.ground.ay0, 0);
    assert_int_equal(g_fuser.ground.ay1, 200);
    good_fuser_config_default(&cfg);
    cfg.ground_view_margin_m = 0.0f; /* x from -6.5 m: cell 87 */
    assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_OK);
    assert_int_equal(good_fuser_set_workspace(&f, g_ws, sizeof g_ws), GOOD_OK);
    assert_int_equal(f.ground.ax0, 87);
    good_fuser_deinit(&f);
    cfg.ground_view_margin_m = -1.0f;
    assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_OK);
    assert_int_equal(good_fuser_set_workspace(&f, g_ws, sizeof g_ws), GOOD_OK);
    assert_int_equal(f.ground.ax0, 0);
    good_fuser_deinit(&f);
    cfg.ground_view_margin_m = NAN;
    assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_ERR_INVAL);
    cfg.ground_view_margin_m = 4.0f;
    camera_along(&c.cam[2], GOOD_PI_F); /* a third camera, looking back */
    c.n_cameras = 3;
    assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_OK);
    assert_int_equal(good_fuser_set_workspace(&f, g_ws, sizeof g_ws), GOOD_OK);
    assert_int_equal(f.ground.ax0, 0);
    assert_int_equal(f.ground.ax1, 200);
    good_fuser_deinit(&f);
    {
        /* the third camera looks straight down: its view on the ground is not a wedge */
        static const float down[9] = {0, -1, 0, -1, 0, 0, 0, 0, -1};
        memcpy(c.cam[2].T_cam_lidar.R, down, sizeof down);
        assert_int_equal(good_fuser_init(&f, &cfg, &c), GOOD_OK);
        assert_int_equal(good_fuser_set_workspace(&f, g_ws, sizeof g_ws), GOOD_OK);
        assert_int_equal(f.ground.ax0, 0);
        good_fuser_deinit(&f);
    }
}

/* a scan: ground at -1.73 m and returns from the near faces of the boxes */
static size_t scan(float *pts, size_t cap, const good_box3d_t *b, size_t nb, good_rng_t *r)
{
    size_t n = 0, i;
    while (n < cap / 2) {
        pts[4 * n] = (float)good_rng_uniform(r, -50, 50);
        pts[4 * n + 1] = (float)good_rng_uniform(r, -50, 50);
        pts[4 * n + 2] = -1.73f + (float)good_rng_uniform(r, -0.02, 0.02);
        pts[4 * n + 3] = 0.0f;
        n++;
    }
    for (i = 0; n < cap && nb > 0; n++, i = (i + 1) % nb) {
        pts[4 * n] = b[i].center[0] - 0.4f * b[i].size_m[0] + (float)good_rng_uniform(r, -0.1, 0.1);
        pts[4 * n + 1] = b[i].center[1] + (float)good_rng_uniform(r, -0.5, 0.5) * b[i].size_m[1];
        pts[4 * n + 2] = b[i].center[2] + (float)good_rng_uniform(r, -0.3, 0.5) * b[i].size_m[2];
        pts[4 * n + 3] = 0.0f;
    }
    return n;
}

static void test_fuser_zero_heap_per_frame(void **state)
{
    static float pts[4 * 30000];
    static good_box3d_t b3[40];
    static good_box2d_t b2[40];
    static good_object_t out[GOOD_MAX_OBJECTS];
    good_rng_t r = {5u};
    good_heap_counts_t c;
    good_fuser_stats_t s;
    unsigned long matched = 0, added = 0;
    int f, i;
    (void)state;
    good_heap_guard_begin();
    for (f = 0; f < 200; f++) {
        good_frame_t fr;
        size_t n, n2 = 0;
        memset(&fr, 0, sizeof fr);
        for (i = 0; i < 40; i++) {
            b3[i] = car((float)good_rng_uniform(&r, 5, 50), (float)good_rng_uniform(&r, -8, 8),
                        (float)good_rng_uniform(&r, -1, 12));
            if (i % 2 == 0) {
                float M[12];
                uint32_t fl;
                good_camera_matrix(&g_calib.cam[0], M);
                if (good_project_box3d(M, 0.1f, &b3[i], 1240, 380, &b2[n2], &fl) == GOOD_OK &&
                    (fl & GOOD_PROJ_IN_IMAGE)) {
                    b2[n2].u_min += (float)good_rng_uniform(&r, -5, 5);
                    b2[n2].score = 0.8f;
                    b2[n2].class_id = GOOD_CLASS_CAR;
                    n2++;
                }
            }
        }
        fr.boxes3d = b3;
        fr.n_boxes3d = 30; /* the last 10 boxes are seen by the camera and the LiDAR points only */
        fr.points = pts;
        fr.n_points = scan(pts, 30000, b3, 40, &r);
        fr.cam[0].boxes = b2;
        fr.cam[0].n_boxes = n2;
        fr.cam[0].present = true;
        fr.cam[1].present = true;
        (void)good_fuser_step(&g_fuser, &fr, out, GOOD_MAX_OBJECTS, &n, &s);
        matched += s.n_matched;
        added += s.n_added;
        check_identity(&s);
    }
    c = good_heap_guard_end();
    print_message("200 frames of 30 boxes + 30k points: %lu matched, %lu added, %zu heap calls\n", matched, added,
                  good_heap_calls(&c));
    assert_int_equal(good_heap_calls(&c), 0);
    assert_true(matched > 500u);
    assert_true(added > 50u);
}

/* Point clouds: empty, over max_points (subsampled evenly, counted, noted), all NaN */
static void test_fuser_point_clouds(void **state)
{
    static float pts[4 * 200000];
    static good_object_t out[GOOD_MAX_OBJECTS];
    good_box3d_t b3[1] = {car(20.0f, 0.0f, 5.0f)};
    good_frame_t fr;
    good_fuser_stats_t s;
    good_rng_t r = {77u};
    size_t n, i;
    (void)state;
    memset(&fr, 0, sizeof fr);
    fr.boxes3d = b3;
    fr.n_boxes3d = 1;
    fr.cam[0].present = true;
    fr.points = pts;
    fr.n_points = 0; /* empty scan: the plane, nothing added */
    assert_int_equal(good_fuser_step(&g_fuser, &fr, out, GOOD_MAX_OBJECTS, &n, &s), GOOD_OK);
    assert_int_equal(s.n_points_in, 0);
    fr.n_points = scan(pts, 200000, b3, 1, &r); /* over max_points = 150000: every 2nd point */
    assert_int_equal(good_fuser_step(&g_fuser, &fr, out, GOOD_MAX_OBJECTS, &n, &s), GOOD_NOTE_TRUNCATED);
    assert_int_equal(s.n_points_in, 200000);
    assert_int_equal(s.points_subsampled, 100000);
    check_identity(&s);
    for (i = 0; i < 4 * 200000; i++) {
        pts[i] = NAN;
    }
    fr.n_points = 150000; /* every point NaN: all rejected, nothing crashes */
    assert_int_equal(good_fuser_step(&g_fuser, &fr, out, GOOD_MAX_OBJECTS, &n, &s), GOOD_OK);
    assert_int_equal(s.points_rejected, 150000);
    assert_int_equal(n, 1);
    check_identity(&s);
}

/* Random garbage: every field drawn from normal values, extremes, NaN and Inf;
 * counts up to twice the capacity; cameras present or not. Nothing crashes
 * (ASan + UBSan in CI), every input is accounted for, every output is finite. */
static float wild(good_rng_t *r, float lo, float hi)
{
    const double p = good_rng_uniform(r, 0, 1);
    if (p < 0.03) return NAN;
    if (p < 0.05) return INFINITY;
    if (p < 0.07) return -INFINITY;
    if (p < 0.09) return 1e30f;
    if (p < 0.11) return -1e30f;
    if (p < 0.13) return 1e-40f; /* denormal */
    if (p < 0.15) return 0.0f;
    return (float)good_rng_uniform(r, lo, hi);
}

static void test_fuser_random_garbage_accounted(void **state)
{
    static good_box3d_t b3[2 * GOOD_MAX_BOXES_3D];
    static good_box2d_t b2[2][2 * GOOD_MAX_BOXES_2D];
    static good_object_t out[GOOD_MAX_OBJECTS];
    static float pts[4 * 4000];
    good_rng_t r = {2024u};
    int t;
    (void)state;
    for (t = 0; t < 1500; t++) {
        good_frame_t fr;
        good_fuser_stats_t s;
        size_t n3 = (size_t)good_rng_uniform(&r, 0, 2 * GOOD_MAX_BOXES_3D), n, i, c;
        memset(&fr, 0, sizeof fr);
        for (i = 0; i < n3; i++) {
            good_box3d_t *b = &b3[i];
            b->center[0] = wild(&r, -80, 80);
            b->center[1] = wild(&r, -40, 40);
            b->center[2] = wild(&r, -3, 2);
            b->size_m[0] = wild(&r, -1, 6);
            b->size_m[1] = wild(&r, -1, 3);
            b->size_m[2] = wild(&r, -1, 3);
            b->yaw = wild(&r, -10, 10);
            b->score = wild(&r, -5, 20);
            b->class_id = (int16_t)good_rng_uniform(&r, -2, 10);
        }
        for (c = 0; c < 2; c++) {
            const size_t n2 = (size_t)good_rng_uniform(&r, 0, 2 * GOOD_MAX_BOXES_2D);
            for (i = 0; i < n2; i++) {
                good_box2d_t *b = &b2[c][i];
                b->u_min = wild(&r, -100, 1300);
                b->v_min = wild(&r, -100, 400);
                b->u_max = b->u_min + wild(&r, -20, 300);
                b->v_max = b->v_min + wild(&r, -20, 200);
                b->score = wild(&r, -1, 2);
                b->class_id = (int16_t)good_rng_uniform(&r, -2, 10);
            }
            fr.cam[c].boxes = b2[c];
            fr.cam[c].n_boxes = n2;
            fr.cam[c].present = good_rng_uniform(&r, 0, 1) < 0.8;
        }
        fr.boxes3d = b3;
        fr.n_boxes3d = n3;
        if (good_rng_uniform(&r, 0, 1) < 0.15) { /* points: normal, NaN, Inf, huge; or none */
            fr.n_points = (size_t)good_rng_uniform(&r, 0, 4000);
            for (i = 0; i < 4 * fr.n_points; i++) {
                pts[i] = wild(&r, -60, 60);
            }
            fr.points = pts;
        }
        assert_true(good_fuser_step(&g_fuser, &fr, out, GOOD_MAX_OBJECTS, &n, &s) >= 0);
        check_identity(&s);
        for (i = 0; i < n; i++) {
            const good_box3d_t *o = &out[i].box;
            assert_true(isfinite(o->center[0]) && isfinite(o->center[1]) && isfinite(o->center[2]));
            assert_true(o->size_m[0] > 0.0f && o->size_m[1] > 0.0f && o->size_m[2] > 0.0f);
            assert_true(o->yaw >= -GOOD_PI_F && o->yaw < GOOD_PI_F);
            assert_true(o->score >= 0.0f && o->score <= 1.0f);
            if (out[i].provenance == GOOD_PROV_ADDED) {
                assert_true(out[i].idx_3d == -1 && out[i].idx_2d >= 0 && out[i].camera >= 0);
            } else {
                assert_true(out[i].idx_3d >= 0 && (size_t)out[i].idx_3d < n3);
            }
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fuser_empty_frame_is_fine),
        cmocka_unit_test(test_fuser_match_refine_keep_delete),
        cmocka_unit_test(test_fuser_refine_gates),
        cmocka_unit_test(test_fuser_fuse_track_step_is_the_two_steps),
        cmocka_unit_test(test_fuser_two_cameras_match_once),
        cmocka_unit_test(test_fuser_bad_input_is_counted),
        cmocka_unit_test(test_fuser_bad_calibration_rejected),
        cmocka_unit_test(test_fuser_ground_area_from_the_view),
        cmocka_unit_test(test_fuser_ground_plane_copies_must_agree),
        cmocka_unit_test(test_fuser_zero_heap_per_frame),
        cmocka_unit_test(test_fuser_point_clouds),
        cmocka_unit_test(test_fuser_random_garbage_accounted),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
