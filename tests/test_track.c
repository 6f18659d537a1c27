/* SPDX-License-Identifier: MIT */
/*
 * Tracker: constant velocity with dt from timestamps, ids, birth / death,
 * yaw across +-pi and the 180-degree flip, ego-motion, the assignment
 * solvers against brute force, bad input (time backwards, repeated
 * timestamp, gap, NaN, bursts over capacity), accounting, no heap.
 */
#include "good_test.h"

#include <string.h>

#include "good/good_geometry.h"
#include "good/good_track.h"
#include "heap_guard.h"
#include "track_internal.h"

static good_track_config_t g_cfg;
static good_track_state_t g_st;
static good_object_t g_out[GOOD_TRACK_MAX_DETS + GOOD_MAX_TRACKS];
static good_object_t g_in[400];

static int setup(void **state)
{
    (void)state;
    good_track_config_default(&g_cfg);
    return good_track_init(&g_st, &g_cfg) == GOOD_OK ? 0 : -1;
}

static good_object_t obj(float x, float y, float yaw, int16_t cls, float score)
{
    good_object_t o;
    memset(&o, 0, sizeof o);
    o.box.center[0] = x;
    o.box.center[1] = y;
    o.box.center[2] = cls == GOOD_CLASS_CAR ? 0.8f : 0.9f;
    o.box.size_m[0] = cls == GOOD_CLASS_CAR ? 4.0f : 0.8f;
    o.box.size_m[1] = cls == GOOD_CLASS_CAR ? 1.7f : 0.6f;
    o.box.size_m[2] = cls == GOOD_CLASS_CAR ? 1.6f : 1.8f;
    o.box.yaw = yaw;
    o.box.score = score;
    o.box.class_id = cls;
    o.camera = -1;
    o.idx_3d = 3;
    o.idx_2d = -1;
    return o;
}

/* the accounting identity of good_track.h */
static void check_accounting(const good_track_stats_t *s, size_t n_out)
{
    assert_int_equal(s->n_in, s->drop_invalid + s->drop_class + s->drop_capacity + s->drop_output +
                                  s->n_out_confirmed + s->n_out_tentative + s->n_out_untracked);
    assert_int_equal(n_out, s->n_out_confirmed + s->n_out_tentative + s->n_out_untracked + s->n_out_coast);
    /* the library's own check agrees, and fails on a counter one off */
    assert_true(good_track_stats_consistent(s, n_out));
    assert_false(good_track_stats_consistent(s, n_out + 1u));
    {
        good_track_stats_t t = *s;
        t.n_out_confirmed++;
        assert_false(good_track_stats_consistent(&t, n_out));
    }
}

static good_status_t step(int64_t t_us, const good_object_t *in, size_t n, const good_pose3_t *T, size_t *n_out,
                          good_track_stats_t *s)
{
    good_status_t r = good_track_step(&g_st, t_us, in, n, T, g_out, sizeof g_out / sizeof g_out[0], n_out, s);
    if (r >= 0) {
        check_accounting(s, *n_out);
    }
    return r;
}

static void test_track_constant_velocity_id_and_velocity_from_timestamps(void **state)
{
    const double periods_s[2] = {0.1, 0.05}; /* 10 Hz and 20 Hz: the same speed in m/s */
    good_track_config_t cfg = g_cfg;
    int p, f;
    (void)state;
    cfg.cls[GOOD_CLASS_CAR].tentative_score_scale = 0.25f;
    for (p = 0; p < 2; p++) {
        uint32_t id = 0;
        assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
        for (f = 0; f < 30; f++) {
            const double t = f * periods_s[p];
            good_object_t o = obj((float)(5.0 + 10.0 * t), 2.0f, 0.0f, GOOD_CLASS_CAR, 0.8f);
            good_track_stats_t s;
            size_t n;
            assert_int_equal(step((int64_t)(t * 1e6 + 0.5), &o, 1, NULL, &n, &s), GOOD_OK);
            assert_int_equal(n, 1);
            if (f < 2) { /* min_hits 3: tentative, id 0, scaled score */
                assert_int_equal(g_out[0].track_id, 0);
                assert_float_equal(g_out[0].box.score, 0.8f * 0.25f, 1e-6f);
            } else {
                assert_true(g_out[0].track_id != 0);
                if (id == 0) id = g_out[0].track_id;
                assert_int_equal(g_out[0].track_id, id);
                assert_float_equal(g_out[0].box.score, 0.8f, 1e-6f);
                assert_int_equal(g_out[0].age, f);
            }
            /* the detection's box is emitted (default box_output) */
            assert_float_equal(g_out[0].box.center[0], o.box.center[0], 1e-6f);
        }
        assert_float_equal(g_out[0].velocity[0], 10.0f, 0.2f);
        assert_float_equal(g_out[0].velocity[1], 0.0f, 0.05f);
    }
}

static void test_track_confident_detection_confirms_at_once(void **state)
{
    good_track_stats_t s;
    size_t n;
    good_object_t o[2];
    (void)state;
    assert_int_equal(good_track_init(&g_st, &g_cfg), GOOD_OK);
    o[0] = obj(10.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, g_cfg.cls[GOOD_CLASS_CAR].confirm_score);
    o[1] = obj(30.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.5f * g_cfg.cls[GOOD_CLASS_CAR].confirm_score);
    assert_int_equal(step(0, o, 2, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.n_out_confirmed, 1);
    assert_int_equal(s.n_out_tentative, 1);
    assert_true(g_out[0].track_id != 0);
    assert_int_equal(g_out[1].track_id, 0);
}

static void test_track_filtered_box_smooths_noise(void **state)
{
    good_track_config_t cfg = g_cfg;
    good_rng_t r = {12345};
    double err_det = 0.0, err_out = 0.0;
    int f;
    (void)state;
    cfg.cls[GOOD_CLASS_CAR].box_output = GOOD_TRACK_BOX_FILTERED;
    cfg.q_pos_m2_per_s = 0.1f; /* a smooth target and a known measurement noise */
    cfg.q_vel_m2s2_per_s = 0.1f;
    cfg.r_pos_m2 = 0.05f;
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    for (f = 0; f < 60; f++) {
        const float x_true = 5.0f + 1.0f * (float)f; /* 10 m/s at 10 Hz */
        good_object_t o = obj(x_true + (float)good_rng_uniform(&r, -0.3, 0.3), 0.0f, 0.0f, GOOD_CLASS_CAR, 0.9f);
        good_track_stats_t s;
        size_t n;
        assert_int_equal(step((int64_t)f * 100000, &o, 1, NULL, &n, &s), GOOD_OK);
        if (f >= 20) {
            err_det += fabs((double)(o.box.center[0] - x_true));
            err_out += fabs((double)(g_out[0].box.center[0] - x_true));
        }
    }
    assert_true(err_out < 0.8 * err_det); /* the filter removes a real share of the noise */
}

/* A dense 10x10 Kalman filter in double (the textbook equations, no structure used): the reference
 * for the tracker's per-block filter. */
typedef struct dense_kf {
    double x[10], P[100];
} dense_kf_t;

static void dense_predict(dense_kf_t *k, const good_track_config_t *c, double dt)
{
    double F[100] = {0}, FP[100], q[10];
    int i, j, m;
    for (i = 0; i < 10; i++) F[i * 10 + i] = 1.0;
    for (i = 0; i < 3; i++) F[i * 10 + 7 + i] = dt;
    {
        double x2[10] = {0};
        for (i = 0; i < 10; i++)
            for (j = 0; j < 10; j++) x2[i] += F[i * 10 + j] * k->x[j];
        memcpy(k->x, x2, sizeof x2);
    }
    for (i = 0; i < 10; i++)
        for (j = 0; j < 10; j++) {
            FP[i * 10 + j] = 0.0;
            for (m = 0; m < 10; m++) FP[i * 10 + j] += F[i * 10 + m] * k->P[m * 10 + j];
        }
    for (i = 0; i < 10; i++)
        for (j = 0; j < 10; j++) {
            k->P[i * 10 + j] = 0.0;
            for (m = 0; m < 10; m++) k->P[i * 10 + j] += FP[i * 10 + m] * F[j * 10 + m];
        }
    for (i = 0; i < 3; i++) {
        q[i] = c->q_pos_m2_per_s;
        q[4 + i] = c->q_size_m2_per_s;
        q[7 + i] = c->q_vel_m2s2_per_s;
    }
    q[3] = c->q_yaw_rad2_per_s;
    for (i = 0; i < 10; i++) k->P[i * 10 + i] += q[i] * dt;
}

static void dense_update(dense_kf_t *k, const good_track_config_t *c, const double z[7])
{
    double S[49], Sinv[49], K[70], y[7], r[7], newP[100];
    int i, j, m;
    for (i = 0; i < 3; i++) {
        r[i] = c->r_pos_m2;
        r[4 + i] = c->r_size_m2;
    }
    r[3] = c->r_yaw_rad2;
    for (i = 0; i < 7; i++) {
        y[i] = z[i] - k->x[i];
        for (j = 0; j < 7; j++) S[i * 7 + j] = k->P[i * 10 + j] + (i == j ? r[i] : 0.0);
    }
    /* Gauss-Jordan inverse of S */
    for (i = 0; i < 49; i++) Sinv[i] = (i % 8 == 0) ? 1.0 : 0.0;
    for (i = 0; i < 7; i++) {
        const double piv = S[i * 7 + i];
        for (j = 0; j < 7; j++) {
            S[i * 7 + j] /= piv;
            Sinv[i * 7 + j] /= piv;
        }
        for (m = 0; m < 7; m++) {
            if (m != i) {
                const double f = S[m * 7 + i];
                for (j = 0; j < 7; j++) {
                    S[m * 7 + j] -= f * S[i * 7 + j];
                    Sinv[m * 7 + j] -= f * Sinv[i * 7 + j];
                }
            }
        }
    }
    for (i = 0; i < 10; i++)
        for (j = 0; j < 7; j++) {
            K[i * 7 + j] = 0.0;
            for (m = 0; m < 7; m++) K[i * 7 + j] += k->P[i * 10 + m] * Sinv[m * 7 + j];
        }
    for (i = 0; i < 10; i++)
        for (j = 0; j < 7; j++) k->x[i] += K[i * 7 + j] * y[j];
    for (i = 0; i < 10; i++)
        for (j = 0; j < 10; j++) {
            newP[i * 10 + j] = k->P[i * 10 + j];
            for (m = 0; m < 7; m++) newP[i * 10 + j] -= K[i * 7 + m] * k->P[m * 10 + j];
        }
    memcpy(k->P, newP, sizeof newP);
}

static void test_track_filter_equals_dense_kalman(void **state)
{
    good_track_config_t cfg = g_cfg;
    good_rng_t r = {99};
    dense_kf_t ref;
    int64_t t_us = 0;
    int f, i;
    (void)state;
    cfg.cls[GOOD_CLASS_CAR].min_hits = 1;
    cfg.cls[GOOD_CLASS_CAR].box_output = GOOD_TRACK_BOX_FILTERED;
    cfg.q_pos_m2_per_s = 0.5f; /* distinct noises, so that a mixed-up term shows */
    cfg.q_yaw_rad2_per_s = 0.2f;
    cfg.q_size_m2_per_s = 0.05f;
    cfg.q_vel_m2s2_per_s = 3.0f;
    cfg.r_pos_m2 = 0.3f;
    cfg.r_yaw_rad2 = 0.1f;
    cfg.r_size_m2 = 0.2f;
    cfg.p0_vel_m2s2 = 100.0f;
    cfg.cls[GOOD_CLASS_CAR].p0_vel_m2s2 = 0.0f; /* the global one */
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    memset(&ref, 0, sizeof ref);
    for (f = 0; f < 40; f++) {
        const double tt = (double)t_us * 1e-6;
        good_object_t o = obj((float)(10.0 + 8.0 * tt + good_rng_uniform(&r, -0.3, 0.3)),
                              (float)(2.0 - 1.5 * tt + good_rng_uniform(&r, -0.3, 0.3)),
                              (float)good_rng_uniform(&r, 0.1, 0.4), GOOD_CLASS_CAR, 0.5f);
        good_track_stats_t s;
        size_t n, nt;
        const good_track_t *t;
        double z[7];
        o.box.size_m[0] = (float)good_rng_uniform(&r, 3.8, 4.2);
        z[0] = o.box.center[0];
        z[1] = o.box.center[1];
        z[2] = o.box.center[2];
        z[3] = o.box.yaw;
        z[4] = o.box.size_m[0];
        z[5] = o.box.size_m[1];
        z[6] = o.box.size_m[2];
        if (f == 0) {
            for (i = 0; i < 7; i++) ref.x[i] = z[i];
            for (i = 0; i < 3; i++) {
                ref.P[i * 11] = cfg.p0_pos_m2;
                ref.P[(4 + i) * 11] = cfg.p0_size_m2;
                ref.P[(7 + i) * 11] = cfg.p0_vel_m2s2;
            }
            ref.P[3 * 11] = cfg.p0_yaw_rad2;
        } else {
            const int64_t step_us = 50000 + (int64_t)good_rng_uniform(&r, 0, 100000); /* 0.05 .. 0.15 s */
            t_us += step_us;
            o.box.center[0] += (float)(8.0 * (double)step_us * 1e-6);
            z[0] = o.box.center[0];
            dense_predict(&ref, &cfg, (double)step_us * 1e-6);
            dense_update(&ref, &cfg, z);
        }
        assert_int_equal(step(t_us, &o, 1, NULL, &n, &s), GOOD_OK);
        assert_int_equal(s.n_matched, f == 0 ? 0 : 1);
        t = good_track_tracks(&g_st, &nt);
        for (i = 0; i < 10; i++) good_assert_near_d(t[0].x[i], ref.x[i], 2e-4 * (1.0 + fabs(ref.x[i])));
        for (i = 0; i < 100; i++) good_assert_near_d(t[0].P[i], ref.P[i], 2e-4 * (1.0 + fabs(ref.P[i])));
        good_assert_near_d(g_out[0].box.center[0], ref.x[0], 1e-3);
        if (f + 1 >= (int)cfg.cls[GOOD_CLASS_CAR].vel_min_hits) { /* reported once it has enough detections */
            assert_int_equal(g_out[0].velocity_valid, 1);
            good_assert_near_d(g_out[0].velocity[1], ref.x[8], 1e-3);
        } else {
            assert_int_equal(g_out[0].velocity_valid, 0);
            assert_true(g_out[0].velocity[1] == 0.0f);
        }
        good_assert_near_d(g_out[0].velocity_var, 0.5 * (ref.P[77] + ref.P[88]), 2e-4 * (1.0 + ref.P[77]));
    }
}

static void test_track_two_objects_keep_their_ids(void **state)
{
    uint32_t ida = 0, idb = 0;
    int f;
    (void)state;
    assert_int_equal(good_track_init(&g_st, &g_cfg), GOOD_OK);
    for (f = 0; f < 20; f++) {
        good_object_t o[2];
        good_track_stats_t s;
        size_t n, k;
        o[0] = obj(10.0f + 0.8f * (float)f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.8f);  /* same lane, 3 m apart */
        o[1] = obj(14.0f + 0.8f * (float)f, 3.0f, 0.0f, GOOD_CLASS_CAR, 0.7f);
        /* input order swaps every frame: ids must follow the objects, not the order */
        if (f & 1) {
            good_object_t tmp = o[0];
            o[0] = o[1];
            o[1] = tmp;
        }
        assert_int_equal(step((int64_t)f * 100000, o, 2, NULL, &n, &s), GOOD_OK);
        assert_int_equal(n, 2);
        for (k = 0; k < 2 && f >= 2; k++) {
            uint32_t *id = g_out[k].box.center[1] < 1.0f ? &ida : &idb;
            if (*id == 0) *id = g_out[k].track_id;
            assert_int_equal(g_out[k].track_id, *id);
        }
    }
    assert_true(ida != 0 && idb != 0 && ida != idb);
}

static void test_track_birth_death_and_new_id(void **state)
{
    good_track_stats_t s;
    size_t n, nt;
    uint32_t id1, id2;
    int f;
    (void)state;
    assert_int_equal(good_track_init(&g_st, &g_cfg), GOOD_OK);
    for (f = 0; f < 5; f++) {
        good_object_t o = obj(10.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.9f);
        assert_int_equal(step((int64_t)f * 100000, &o, 1, NULL, &n, &s), GOOD_OK);
    }
    id1 = g_out[0].track_id;
    assert_true(id1 != 0);
    /* missed frames: max_age 2 for Car: alive after one miss, dead after the second */
    assert_int_equal(step(500000, NULL, 0, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.n_tracks, 1);
    assert_int_equal(n, 0); /* emit_coast_frames 0 by default for Car */
    assert_int_equal(step(600000, NULL, 0, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.n_deaths, 1);
    assert_int_equal(s.n_tracks, 0);
    assert_non_null(good_track_tracks(&g_st, &nt));
    assert_int_equal(nt, 0);
    for (f = 7; f < 10; f++) {
        good_object_t o = obj(10.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.9f);
        assert_int_equal(step((int64_t)f * 100000, &o, 1, NULL, &n, &s), GOOD_OK);
    }
    id2 = g_out[0].track_id;
    assert_true(id2 != 0 && id2 != id1);
}

static void test_track_coast_emitted_decayed_and_bounded(void **state)
{
    good_track_config_t cfg = g_cfg;
    good_track_stats_t s;
    size_t n;
    int f;
    (void)state;
    cfg.cls[GOOD_CLASS_CAR].emit_coast_frames = 1;
    cfg.cls[GOOD_CLASS_CAR].max_age = 4;
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    for (f = 0; f < 5; f++) {
        good_object_t o = obj(10.0f + (float)f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.8f);
        assert_int_equal(step((int64_t)f * 100000, &o, 1, NULL, &n, &s), GOOD_OK);
    }
    assert_int_equal(step(500000, NULL, 0, NULL, &n, &s), GOOD_OK);
    assert_int_equal(n, 1);
    assert_int_equal(s.n_out_coast, 1);
    assert_int_equal(g_out[0].provenance, GOOD_PROV_TRACKED);
    assert_int_equal(g_out[0].idx_3d, -1);
    assert_float_equal(g_out[0].box.score, 0.8f * cfg.coast_decay, 1e-6f);
    assert_float_equal(g_out[0].box.center[0], 15.0f, 0.2f); /* predicted on */
    assert_int_equal(step(600000, NULL, 0, NULL, &n, &s), GOOD_OK);
    assert_int_equal(n, 0); /* the second miss is beyond emit_coast_frames */
    assert_int_equal(s.n_tracks, 1);
}

static void test_track_yaw_across_pi_and_heading_flip(void **state)
{
    uint32_t id = 0;
    int f;
    (void)state;
    assert_int_equal(good_track_init(&g_st, &g_cfg), GOOD_OK);
    for (f = 0; f < 40; f++) {
        /* heading about pi, alternating sides of the wrap; every 5th detection flipped by 180 degrees */
        float yaw = (f & 1) ? 3.13f : -3.13f;
        good_object_t o;
        good_track_stats_t s;
        size_t n, nt;
        const good_track_t *t;
        float d;
        if (f % 5 == 4) yaw = good_wrap_pi(yaw + GOOD_PI_F);
        o = obj(20.0f - 0.5f * (float)f, 0.0f, yaw, GOOD_CLASS_CAR, 0.9f); /* moving along -x */
        assert_int_equal(step((int64_t)f * 100000, &o, 1, NULL, &n, &s), GOOD_OK);
        assert_int_equal(s.n_tracks, 1);
        if (f >= 2) {
            if (id == 0) id = g_out[0].track_id;
            assert_int_equal(g_out[0].track_id, id);
        }
        t = good_track_tracks(&g_st, &nt);
        assert_true(t[0].x[3] >= -GOOD_PI_F && t[0].x[3] < GOOD_PI_F);
        d = good_wrap_pi(t[0].x[3] - GOOD_PI_F);
        d = fabsf(d) > 0.5f * GOOD_PI_F ? fabsf(good_wrap_pi(d + GOOD_PI_F)) : fabsf(d);
        assert_true(d < 0.1f); /* the heading stays near pi modulo the flip: no excursion through 0 */
    }
    assert_float_equal(g_out[0].velocity[0], -5.0f, 0.3f);
}

static void test_track_ego_motion_fixed_frame(void **state)
{
    int pass, f;
    (void)state;
    for (pass = 0; pass < 2; pass++) {
        assert_int_equal(good_track_init(&g_st, &g_cfg), GOOD_OK);
        for (f = 0; f < 30; f++) {
            /* ego drives along +x at 10 m/s, turned by 90 degrees (its +x is the fixed +y); a parked
             * car at fixed (3, 40) is seen at sensor x = 40 - 10 t, y = -3 */
            const float t = 0.1f * (float)f;
            good_pose3_t T;
            good_object_t o = obj(40.0f - 10.0f * t, -3.0f, 0.3f, GOOD_CLASS_CAR, 0.9f);
            good_track_stats_t s;
            size_t n;
            memset(&T, 0, sizeof T);
            T.R[1] = -1.0f; /* p_fixed = R p + t, R = rot(+90 deg) */
            T.R[3] = 1.0f;
            T.R[8] = 1.0f;
            T.t[1] = 10.0f * t;
            assert_int_equal(step((int64_t)f * 100000, &o, 1, pass ? &T : NULL, &n, &s), GOOD_OK);
            assert_int_equal(n, 1);
            if (f > 2) assert_int_equal(s.n_resets, 0);
        }
        {
            size_t nt;
            const good_track_t *tr = good_track_tracks(&g_st, &nt);
            assert_int_equal(nt, 1);
            if (pass) { /* fixed frame: parked, at (3, 40), velocity 0 over ground on the sensor axes too */
                assert_float_equal(tr[0].x[0], 3.0f, 0.05f);
                assert_float_equal(tr[0].x[1], 40.0f, 0.05f);
                assert_float_equal(g_out[0].velocity[0], 0.0f, 0.2f);
                assert_float_equal(good_wrap_pi(tr[0].x[3] - (0.3f + 0.5f * GOOD_PI_F)), 0.0f, 1e-3f);
            } else { /* sensor frame: closing at 10 m/s */
                assert_float_equal(g_out[0].velocity[0], -10.0f, 0.2f);
            }
            assert_float_equal(g_out[0].box.center[0], 40.0f - 10.0f * 2.9f, 1e-3f); /* output: sensor frame */
        }
    }
}

static void test_track_bad_time_and_values(void **state)
{
    good_object_t o[3];
    good_track_stats_t s;
    size_t n, nt;
    const good_track_t *t;
    float x_before;
    int f;
    (void)state;
    assert_int_equal(good_track_init(&g_st, &g_cfg), GOOD_OK);
    for (f = 0; f < 5; f++) {
        o[0] = obj(10.0f + (float)f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.9f);
        assert_int_equal(step((int64_t)f * 100000, o, 1, NULL, &n, &s), GOOD_OK);
    }
    /* repeated timestamp: dt = 0, no motion predicted, same track */
    t = good_track_tracks(&g_st, &nt);
    x_before = t[0].x[0];
    o[0] = obj(14.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.9f);
    assert_int_equal(step(400000, o, 1, NULL, &n, &s), GOOD_OK);
    assert_true(s.dt_zero);
    assert_int_equal(s.n_resets, 0);
    assert_int_equal(s.n_matched, 1);
    assert_float_equal(good_track_tracks(&g_st, &nt)[0].x[0], x_before, 0.05f);
    /* a NaN box, an Inf score, a negative size and a bad class next to a good one */
    o[0] = obj(15.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.9f);
    o[1] = obj(NAN, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.9f);
    o[2] = obj(30.0f, 5.0f, 0.0f, GOOD_CLASS_CAR, INFINITY);
    assert_int_equal(step(500000, o, 3, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.drop_invalid, 2);
    assert_int_equal(n, 1);
    assert_true(g_out[0].track_id != 0);
    o[1] = obj(30.0f, 5.0f, 0.0f, GOOD_CLASS_CAR, 0.5f);
    o[1].box.size_m[0] = -1.0f;
    o[2] = obj(30.0f, 5.0f, 0.0f, GOOD_CLASS_CAR, 0.5f);
    o[2].box.class_id = GOOD_MAX_CLASSES;
    assert_int_equal(step(600000, o, 3, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.drop_invalid, 1);
    assert_int_equal(s.drop_class, 1);
    for (nt = 0; nt < g_st.n_tracks; nt++) { /* no NaN reached a track */
        for (f = 0; f < GOOD_TRACK_NX; f++) assert_true(isfinite(g_st.tracks[nt].x[f]));
    }
    /* time backwards: reset, the frame starts new tracks (tentative: a score below confirm_score) */
    o[0].box.score = 0.8f;
    assert_int_equal(step(300000, o, 1, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.n_resets, 1);
    assert_int_equal(s.reset_reason, 1);
    assert_int_equal(s.n_births, 1);
    assert_int_equal(g_out[0].track_id, 0);
    /* a gap of 5 s: reset */
    assert_int_equal(step(5300000, o, 1, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.reset_reason, 2);
    assert_int_equal(s.n_tracks, 1);
    /* a non-finite pose: the frame runs in the sensor frame, after a reset */
    {
        good_pose3_t T;
        memset(&T, 0, sizeof T);
        T.R[0] = NAN;
        assert_int_equal(step(5400000, o, 1, &T, &n, &s), GOOD_OK);
        assert_true(s.pose_invalid);
        assert_int_equal(s.reset_reason, 3);
        assert_int_equal(n, 1);
        assert_float_equal(g_out[0].box.center[0], 15.0f, 0.0f);
    }
}

static void test_track_burst_over_capacity(void **state)
{
    good_track_config_t cfg = g_cfg;
    good_track_stats_t s;
    size_t n, k;
    int i, f;
    (void)state;
    cfg.cls[GOOD_CLASS_CAR].tentative_score_scale = 1.0f; /* the scores out are the scores in */
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    /* 400 well separated cars (more than GOOD_TRACK_MAX_DETS inputs and GOOD_MAX_TRACKS tracks) */
    for (i = 0; i < 400; i++) {
        g_in[i] = obj(10.0f * (float)(i % 20), 10.0f * (float)(i / 20), 0.0f, GOOD_CLASS_CAR,
                      (float)((i * 37) % 400) / 400.0f);
    }
    assert_int_equal(step(0, g_in, 400, NULL, &n, &s), GOOD_NOTE_TRUNCATED);
    assert_int_equal(s.drop_capacity, 400 - GOOD_TRACK_MAX_DETS);
    assert_int_equal(n, GOOD_TRACK_MAX_DETS);
    assert_int_equal(s.n_births, GOOD_MAX_TRACKS);
    assert_int_equal(s.n_birth_refused, GOOD_TRACK_MAX_DETS - GOOD_MAX_TRACKS);
    assert_int_equal(s.n_out_untracked, GOOD_TRACK_MAX_DETS - GOOD_MAX_TRACKS);
    assert_int_equal(s.n_tracks, GOOD_MAX_TRACKS);
    /* the highest scores were kept, in input order */
    for (k = 0; k < n; k++) {
        assert_true(g_out[k].box.score >= (float)(400 - GOOD_TRACK_MAX_DETS) / 400.0f);
        if (k > 0) assert_true(g_out[k].box.center[1] * 1000.0f + g_out[k].box.center[0] >
                               g_out[k - 1].box.center[1] * 1000.0f + g_out[k - 1].box.center[0]);
    }
    /* the tracks got the highest scores among those kept */
    {
        size_t nt;
        const good_track_t *t = good_track_tracks(&g_st, &nt);
        assert_int_equal(nt, GOOD_MAX_TRACKS);
        for (k = 0; k < nt; k++) assert_true(t[k].last.box.score >= (float)(400 - GOOD_MAX_TRACKS) / 400.0f);
    }
    /* next frame: a new set far away while the old tracks miss: the missed ones are evicted */
    for (i = 0; i < 10; i++) g_in[i] = obj(-500.0f - 10.0f * (float)i, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.5f);
    assert_int_equal(step(100000, g_in, 10, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.n_evicted, 10);
    assert_int_equal(s.n_births, 10);
    assert_int_equal(s.n_tracks, GOOD_MAX_TRACKS);
    /* output capacity: the lowest scores are dropped and counted */
    for (f = 0; f < 5; f++) g_in[f] = obj(-500.0f - 10.0f * (float)f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.1f * (float)(f + 1));
    {
        size_t cap = 3;
        assert_int_equal(good_track_step(&g_st, 200000, g_in, 5, NULL, g_out, cap, &n, &s), GOOD_NOTE_TRUNCATED);
        check_accounting(&s, n);
        assert_int_equal(n, 3);
        assert_int_equal(s.drop_output, 2);
        for (k = 0; k < n; k++) assert_true(g_out[k].box.score > 0.25f); /* 0.3, 0.4, 0.5 kept */
    }
}

static void test_track_small_capacity_evicts_weakest(void **state)
{
    good_track_config_t cfg = g_cfg;
    good_track_stats_t s;
    size_t n, nt, k;
    const good_track_t *t;
    good_object_t o[4];
    (void)state;
    cfg.max_tracks = 3;
    cfg.cls[GOOD_CLASS_CAR].max_age = 10;
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    o[0] = obj(0.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.9f);
    o[1] = obj(20.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.3f);
    o[2] = obj(40.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.6f);
    assert_int_equal(step(0, o, 3, NULL, &n, &s), GOOD_OK);
    /* all three miss; a new object: the weakest (lowest score among equal misses) goes */
    o[3] = obj(60.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.5f);
    assert_int_equal(step(100000, &o[3], 1, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.n_evicted, 1);
    t = good_track_tracks(&g_st, &nt);
    assert_int_equal(nt, 3);
    for (k = 0; k < nt; k++) assert_true(t[k].x[0] != 20.0f);
    /* every track matched this frame: a newcomer is refused, not a matched track evicted */
    o[0].box.center[0] = 0.1f;
    o[1] = obj(100.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.99f);
    o[2].box.center[0] = 40.1f;
    {
        good_object_t in4[4] = {o[0], o[2], o[3], o[1]};
        assert_int_equal(step(200000, in4, 4, NULL, &n, &s), GOOD_OK);
    }
    assert_int_equal(s.n_matched, 3);
    assert_int_equal(s.n_birth_refused, 1);
    assert_int_equal(s.n_out_untracked, 1);
}

static void test_track_hungarian_and_greedy_against_brute_force(void **state)
{
    good_rng_t r = {777};
    int trial;
    (void)state;
    for (trial = 0; trial < 300; trial++) {
        const int nr = 1 + (int)good_rng_uniform(&r, 0, 5), nc = 1 + (int)good_rng_uniform(&r, 0, 5);
        float A[36];
        int16_t r2c[6];
        int perm[6], i, j;
        double best = -1e9, got = 0.0;
        for (i = 0; i < nr * nc; i++) A[i] = (float)good_rng_uniform(&r, -1, 1);
        good_track_solve(&g_st, A, nr, nc, -2.0f, GOOD_TRACK_HUNGARIAN, r2c);
        /* with thr below every entry the Hungarian assigns min(nr, nc) pairs of maximum total */
        {
            int used[6] = {0}, cnt = 0;
            for (i = 0; i < nr; i++) {
                if (r2c[i] >= 0) {
                    assert_true(r2c[i] < nc && !used[r2c[i]]);
                    used[r2c[i]] = 1;
                    got += (double)A[i * nc + r2c[i]];
                    cnt++;
                }
            }
            assert_int_equal(cnt, nr < nc ? nr : nc);
        }
        /* brute force over injective maps of the smaller side */
        {
            const int n = nr < nc ? nr : nc, m = nr < nc ? nc : nr;
            int idx[6] = {0};
            for (i = 0; i < m; i++) perm[i] = i;
            /* enumerate all n-permutations of m (m <= 6) */
            for (idx[0] = 0; idx[0] < m; idx[0]++)
            for (idx[1] = 0; idx[1] < (n > 1 ? m : 1); idx[1]++)
            for (idx[2] = 0; idx[2] < (n > 2 ? m : 1); idx[2]++)
            for (idx[3] = 0; idx[3] < (n > 3 ? m : 1); idx[3]++)
            for (idx[4] = 0; idx[4] < (n > 4 ? m : 1); idx[4]++) {
                int ok = 1, a, b;
                double tot = 0.0;
                for (a = 0; a < n && ok; a++)
                    for (b = 0; b < a; b++)
                        if (idx[a] == idx[b]) ok = 0;
                if (!ok) continue;
                for (a = 0; a < n; a++) tot += (double)(nr < nc ? A[a * nc + idx[a]] : A[idx[a] * nc + a]);
                if (tot > best) best = tot;
            }
            (void)perm;
        }
        good_assert_near_d(got, best, 1e-5);
        /* greedy: takes the global maximum first, never an entry below thr, one per row and column */
        good_track_solve(&g_st, A, nr, nc, 0.0f, GOOD_TRACK_GREEDY, r2c);
        {
            float mx = -2.0f;
            int mi = -1, mj = -1, used[6] = {0};
            for (i = 0; i < nr; i++)
                for (j = 0; j < nc; j++)
                    if (A[i * nc + j] > mx) { mx = A[i * nc + j]; mi = i; mj = j; }
            if (mx >= 0.0f) assert_int_equal(r2c[mi], mj);
            for (i = 0; i < nr; i++) {
                if (r2c[i] >= 0) {
                    assert_true(A[i * nc + r2c[i]] >= 0.0f && !used[r2c[i]]);
                    used[r2c[i]] = 1;
                }
            }
        }
    }
    /* the case where they differ: greedy takes 0.9 and leaves 0.1; the optimum is 0.8 + 0.8 */
    {
        const float A[4] = {0.9f, 0.8f, 0.8f, 0.1f};
        int16_t g[2], h[2];
        good_track_solve(&g_st, A, 2, 2, 0.05f, GOOD_TRACK_GREEDY, g);
        good_track_solve(&g_st, A, 2, 2, 0.05f, GOOD_TRACK_HUNGARIAN, h);
        assert_int_equal(g[0], 0);
        assert_int_equal(g[1], 1);
        assert_int_equal(h[0], 1);
        assert_int_equal(h[1], 0);
    }
}

/* the fast paths of the affinity: a pair that can reach the threshold gets its exact value, and a pair
 * given the floor is truly below the threshold */
static void test_track_affinity_bounds_exact_where_it_matters(void **state)
{
    const float thr[4] = {-0.6f, -0.4f, -0.2f, 0.0f};
    good_rng_t r = {4242};
    unsigned long floored = 0, exact = 0;
    int i, t;
    (void)state;
    for (i = 0; i < 20000; i++) {
        good_box3d_t a, b;
        const double scale = good_rng_uniform(&r, 0.3, 5.0);
        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        a.center[0] = (float)good_rng_uniform(&r, -2, 2);
        a.center[1] = (float)good_rng_uniform(&r, -2, 2);
        a.center[2] = (float)good_rng_uniform(&r, 0, 1);
        b.center[0] = a.center[0] + (float)(scale * good_rng_uniform(&r, -3, 3));
        b.center[1] = a.center[1] + (float)(scale * good_rng_uniform(&r, -3, 3));
        b.center[2] = a.center[2] + (float)good_rng_uniform(&r, -1, 1);
        a.size_m[0] = (float)(scale * good_rng_uniform(&r, 0.5, 1.5));
        a.size_m[1] = (float)(scale * good_rng_uniform(&r, 0.2, 1.0));
        a.size_m[2] = (float)good_rng_uniform(&r, 0.5, 2.0);
        b.size_m[0] = (float)(scale * good_rng_uniform(&r, 0.2, 1.5));
        b.size_m[1] = (float)(scale * good_rng_uniform(&r, 0.2, 1.5));
        b.size_m[2] = (float)good_rng_uniform(&r, 0.5, 2.0);
        a.yaw = (float)good_rng_uniform(&r, -3.14, 3.14);
        b.yaw = (float)good_rng_uniform(&r, -3.14, 3.14);
        for (t = 0; t < 4; t++) {
            good_track_class_config_t k = g_cfg.cls[GOOD_CLASS_CAR];
            float truth, got;
            k.metric = GOOD_TRACK_GIOU_3D;
            k.threshold = thr[t];
            k.gate_m = 1000.0f;
            assert_int_equal(good_giou_3d(&a, &b, &truth), GOOD_OK);
            got = good_track_affinity(&k, &a, &b);
            if (truth >= thr[t]) {
                assert_float_equal(got, truth, 1e-6f);
                exact++;
            } else {
                assert_true(got < thr[t]);
                floored += got != truth;
            }
            k.metric = GOOD_TRACK_IOU_3D;
            k.threshold = 0.0f;
            assert_int_equal(good_iou_3d(&a, &b, &truth), GOOD_OK);
            assert_float_equal(good_track_affinity(&k, &a, &b), truth, 1e-6f);
        }
    }
    print_message("%lu pairs at or above the threshold (exact), %lu below given the floor\n", exact, floored);
    assert_true(floored > 1000u && exact > 1000u); /* both paths ran */
}

static void test_track_fallback_pairs_small_objects(void **state)
{
    good_track_config_t cfg = g_cfg;
    good_track_stats_t s;
    size_t n;
    int f;
    (void)state;
    /* pedestrians moving 1.2 m per frame (no overlap frame to frame; GIoU below its threshold) */
    cfg.cls[GOOD_CLASS_PEDESTRIAN].metric = GOOD_TRACK_IOU_3D;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].threshold = 0.01f;
    for (f = 0; f < 2; f++) {
        uint32_t id = 0;
        int k;
        cfg.cls[GOOD_CLASS_PEDESTRIAN].fallback_m = f ? 2.0f : 0.0f;
        assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
        /* standing for 4 frames, then 1.5 m on (the predicted box no longer overlaps) */
        for (k = 0; k < 5; k++) {
            good_object_t o = obj(k < 4 ? 5.0f : 6.5f, 0.0f, 0.0f, GOOD_CLASS_PEDESTRIAN, 0.9f);
            assert_int_equal(step((int64_t)k * 100000, &o, 1, NULL, &n, &s), GOOD_OK);
            if (k == 1) id = g_out[0].track_id;
        }
        assert_true(id != 0);
        if (f) {
            assert_int_equal(g_out[0].track_id, id);
            assert_int_equal(s.n_matched_fallback, 1);
            assert_int_equal(s.n_births, 0);
        } else {
            assert_true(g_out[0].track_id != id); /* without the fallback: a new track */
            assert_int_equal(s.n_births, 1);
        }
    }
}

/* A pair far beyond the distance gate is never associated (the floor of the distance metric is below its
 * threshold; it was equal for Cyclist, 6 m, and a 15 m jump was kept); the speed gate refuses a detection
 * farther from the track's last detection than max_speed * elapsed + slack, over ground with a pose. */
static void test_track_speed_gate_and_far_pairs(void **state)
{
    good_track_config_t cfg = g_cfg;
    good_pose3_t T;
    good_object_t o;
    good_track_stats_t s;
    size_t n;
    (void)state;
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    o = obj(10.0f, 0.0f, 0.0f, GOOD_CLASS_CYCLIST, 0.9f);
    assert_int_equal(step(0, &o, 1, NULL, &n, &s), GOOD_OK);
    o.box.center[0] = 25.0f; /* 15 m in 0.1 s */
    assert_int_equal(step(100000, &o, 1, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.n_matched, 0);
    assert_int_equal(s.n_births, 1);

    /* Pedestrian, no pose: limit 10 + 20 (ego) m/s, 0.1 s: 3 m + 1 m slack; gate_m 5 lets 4.5 m through */
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    o = obj(5.0f, 0.0f, 0.0f, GOOD_CLASS_PEDESTRIAN, 0.9f);
    o.box.size_m[0] = o.box.size_m[1] = 3.0f; /* large enough that GIoU keeps the pair above its threshold */
    assert_int_equal(step(0, &o, 1, NULL, &n, &s), GOOD_OK);
    o.box.center[0] = 9.5f;
    assert_int_equal(step(100000, &o, 1, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.n_speed_gated, 1);
    assert_int_equal(s.n_matched, 0);
    o.box.center[0] = 13.0f; /* 3.5 m from the new track's detection: within 4 m */
    assert_int_equal(step(200000, &o, 1, NULL, &n, &s), GOOD_OK);
    assert_int_equal(s.n_speed_gated, 0);
    assert_int_equal(s.n_matched, 1);

    /* with a pose the limit is over ground: 10 m/s * 0.1 s + 1 m = 2 m */
    memset(&T, 0, sizeof T);
    T.R[0] = T.R[4] = T.R[8] = 1.0f;
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    o.box.center[0] = 5.0f;
    assert_int_equal(step(0, &o, 1, &T, &n, &s), GOOD_OK);
    o.box.center[0] = 7.5f;
    assert_int_equal(step(100000, &o, 1, &T, &n, &s), GOOD_OK);
    assert_int_equal(s.n_speed_gated, 1);
    o.box.center[0] = 9.0f; /* 1.5 m from the track born at 7.5: matched; 4 m in 0.2 s from the first (> 3 m) */
    assert_int_equal(step(200000, &o, 1, &T, &n, &s), GOOD_OK);
    assert_int_equal(s.n_speed_gated, 1);
    assert_int_equal(s.n_matched, 1);
}

/* The velocity is reported (velocity_valid) once the confirmed track has vel_min_hits detections, 0 before
 * with its variance; above the class's limit it is clamped and counted. */
static void test_track_velocity_valid_and_clamped(void **state)
{
    good_track_config_t cfg = g_cfg;
    good_object_t o;
    good_track_stats_t s;
    size_t n;
    int f;
    (void)state;
    cfg.cls[GOOD_CLASS_CAR].min_hits = 1;
    cfg.cls[GOOD_CLASS_CAR].vel_min_hits = 3;
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    for (f = 0; f < 8; f++) {
        o = obj(10.0f + 1.0f * (float)f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.9f); /* 10 m/s */
        assert_int_equal(step((int64_t)f * 100000, &o, 1, NULL, &n, &s), GOOD_OK);
        assert_int_equal(n, 1);
        assert_true(g_out[0].velocity_var > 0.0f);
        if (f < 2) {
            assert_int_equal(g_out[0].velocity_valid, 0);
            assert_true(g_out[0].velocity[0] == 0.0f && g_out[0].velocity[1] == 0.0f);
            assert_int_equal(s.n_vel_valid, 0);
        } else {
            assert_int_equal(g_out[0].velocity_valid, 1);
            assert_int_equal(s.n_vel_valid, 1);
            assert_int_equal(s.n_vel_clamped, 0);
        }
    }
    good_assert_near_d(g_out[0].velocity[0], 10.0, 1.0);
    /* the variance falls as detections come */
    {
        const float v7 = g_out[0].velocity_var;
        o = obj(18.0f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.9f);
        assert_int_equal(step(800000, &o, 1, NULL, &n, &s), GOOD_OK);
        assert_true(g_out[0].velocity_var < v7);
    }
    /* limit 2 m/s over ground + 5 m/s for the sensor's own motion: 10 m/s is clamped to 7 */
    cfg.cls[GOOD_CLASS_CAR].max_speed_mps = 2.0f;
    cfg.ego_speed_max_mps = 5.0f;
    cfg.gate_slack_m = 5.0f; /* the gate lets the 1 m steps through */
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    for (f = 0; f < 6; f++) {
        o = obj(10.0f + 1.0f * (float)f, 0.0f, 0.0f, GOOD_CLASS_CAR, 0.9f);
        assert_int_equal(step((int64_t)f * 100000, &o, 1, NULL, &n, &s), GOOD_OK);
    }
    assert_int_equal(s.n_vel_clamped, 1);
    assert_int_equal(g_out[0].velocity_valid, 1);
    good_assert_near_d(sqrt((double)g_out[0].velocity[0] * (double)g_out[0].velocity[0] +
                            (double)g_out[0].velocity[1] * (double)g_out[0].velocity[1]), 7.0, 1e-4);
}

/* Temporal re-scoring and the track's mean size, by hand: raise (a weak frame of a consistent track lifted to
 * the track's mean, a blip keeps its own score), mix (lowered by the hits ramp), noisy-OR; the mean l, w. */
static void test_track_rescore_and_mean_size(void **state)
{
    good_track_config_t cfg = g_cfg;
    good_object_t o;
    good_track_stats_t s;
    size_t n;
    const float sc[3] = {0.9f, 0.9f, 0.3f};
    const float len[3] = {0.8f, 1.0f, 0.6f};
    int f;
    (void)state;
    /* the defaults: a pedestrian's first detection is tentative (min_hits 2): emitted, without an id, at 0.8
     * of its score; the second one confirms the track, and its score is raised to the track's mean */
    assert_int_equal(good_track_init(&g_st, &g_cfg), GOOD_OK);
    for (f = 0; f < 2; f++) {
        o = obj(5.0f + 0.1f * (float)f, 0.0f, 0.0f, GOOD_CLASS_PEDESTRIAN, f == 0 ? 0.9f : 0.5f);
        assert_int_equal(step((int64_t)f * 100000, &o, 1, NULL, &n, &s), GOOD_OK);
        assert_int_equal(n, 1);
        if (f == 0) {
            assert_int_equal(g_out[0].track_id, 0);
            good_assert_near_d(g_out[0].box.score, 0.8 * 0.9, 1e-6);
        } else {
            assert_true(g_out[0].track_id != 0);
            good_assert_near_d(g_out[0].box.score, 0.7, 1e-6); /* max(0.5, mean(0.9, 0.5)) */
        }
    }
    /* the hand-computed cases below: a track confirmed at its first detection, unscaled */
    cfg.cls[GOOD_CLASS_PEDESTRIAN].min_hits = 1;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].tentative_score_scale = 1.0f;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_w = 1.0f;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_mode = GOOD_TRACK_RESCORE_RAISE;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_hits = 1;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].size_avg = 2;
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    for (f = 0; f < 3; f++) {
        good_object_t in[2];
        in[0] = obj(5.0f + 0.1f * (float)f, 0.0f, 0.0f, GOOD_CLASS_PEDESTRIAN, sc[f]);
        in[0].box.size_m[0] = len[f];
        in[1] = obj(-20.0f + 10.0f * (float)f, 8.0f, 0.0f, GOOD_CLASS_PEDESTRIAN, 0.2f); /* a new blip each frame */
        assert_int_equal(step((int64_t)f * 100000, in, 2, NULL, &n, &s), GOOD_OK);
        assert_int_equal(n, 2);
        good_assert_near_d(g_out[1].box.score, 0.2, 1e-6);
    }
    good_assert_near_d(g_out[0].box.score, 0.7, 1e-5); /* max(0.3, mean(0.9, 0.9, 0.3)) */
    good_assert_near_d(g_out[0].box.size_m[0], 0.8, 1e-5); /* mean of 0.8, 1.0, 0.6 */
    good_assert_near_d(g_out[0].box.size_m[2], 1.8, 1e-6); /* h: the detection's (size_avg 2) */

    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_w = 0.5f;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_mode = GOOD_TRACK_RESCORE_MIX;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_hits = 4;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].size_avg = 0;
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    o = obj(5.0f, 0.0f, 0.0f, GOOD_CLASS_PEDESTRIAN, 0.8f);
    assert_int_equal(step(0, &o, 1, NULL, &n, &s), GOOD_OK);
    good_assert_near_d(g_out[0].box.score, 0.5 * 0.8 + 0.5 * 0.8 * 0.25, 1e-6);
    good_assert_near_d(g_out[0].box.size_m[0], 0.8, 1e-6);

    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_w = 1.0f;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_mode = GOOD_TRACK_RESCORE_NOISY_OR;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_hits = 3;
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    for (f = 0; f < 2; f++) {
        o = obj(5.0f, 0.0f, 0.0f, GOOD_CLASS_PEDESTRIAN, 0.5f);
        assert_int_equal(step((int64_t)f * 100000, &o, 1, NULL, &n, &s), GOOD_OK);
    }
    good_assert_near_d(g_out[0].box.score, 0.75, 1e-6); /* 1 - (1 - 0.5)^2 */

    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_w = 1.0f;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_mode = GOOD_TRACK_RESCORE_RAISE_MAX;
    cfg.cls[GOOD_CLASS_PEDESTRIAN].rescore_hits = 2;
    assert_int_equal(good_track_init(&g_st, &cfg), GOOD_OK);
    for (f = 0; f < 3; f++) {
        const float sp[3] = {0.9f, 0.2f, 0.4f};
        o = obj(5.0f, 0.0f, 0.0f, GOOD_CLASS_PEDESTRIAN, sp[f]);
        assert_int_equal(step((int64_t)f * 100000, &o, 1, NULL, &n, &s), GOOD_OK);
        if (f == 0) {
            good_assert_near_d(g_out[0].box.score, 0.9, 1e-6); /* max(0.9, 0.9 * 1/2) */
        } else {
            good_assert_near_d(g_out[0].box.score, 0.9, 1e-6); /* the peak, in full from the second hit */
        }
    }
}

static void test_track_config_rejected(void **state)
{
    good_track_config_t c;
    (void)state;
    c = g_cfg; c.max_tracks = 0;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.max_tracks = GOOD_MAX_TRACKS + 1;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.cls[1].min_hits = 0;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.cls[0].threshold = NAN;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.cls[0].metric = GOOD_TRACK_IOU_3D; c.cls[0].threshold = -0.2f;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.r_pos_m2 = 0.0f;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.cls[2].tentative_score_scale = 1.5f;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.max_gap_s = -1.0f;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.cls[1].max_speed_mps = NAN;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.cls[1].vel_min_hits = 1;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.cls[0].rescore_w = 1.1f;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.cls[0].rescore_mode = 4;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.cls[0].rescore_hits = 0;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.cls[2].size_avg = 3;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.cls[2].p0_vel_m2s2 = -1.0f;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.gate_slack_m = INFINITY;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    c = g_cfg; c.ego_speed_max_mps = -1.0f;
    assert_int_equal(good_track_init(&g_st, &c), GOOD_ERR_INVAL);
    assert_int_equal(good_track_init(&g_st, &g_cfg), GOOD_OK);
}

static void test_track_null_arguments_asserted(void **state)
{
    size_t n;
    good_track_state_t *st0 = NULL;
    (void)state;
    expect_assert_failure(good_track_step(st0, 0, NULL, 0, NULL, g_out, 1, &n, NULL));
    expect_assert_failure(good_track_step(&g_st, 0, NULL, 3, NULL, g_out, 1, &n, NULL));
    expect_assert_failure(good_track_init(&g_st, NULL));
}

/* a random scene: objects with noise, misses, clutter, classes; all counters consistent, no heap */
static void test_track_random_scene_accounting_zero_heap(void **state)
{
    good_rng_t r = {2024};
    good_heap_counts_t c;
    unsigned long total_out = 0, confirmed = 0;
    int f, i;
    (void)state;
    assert_int_equal(good_track_init(&g_st, &g_cfg), GOOD_OK);
    good_heap_guard_begin();
    for (f = 0; f < 300; f++) {
        good_track_stats_t s;
        size_t n, m = 0;
        for (i = 0; i < 60; i++) {
            const int16_t cls = (int16_t)(i % 3);
            if (good_rng_uniform(&r, 0, 1) < 0.1) continue; /* missed */
            g_in[m] = obj(-40.0f + 1.3f * (float)i + 0.05f * (float)f + (float)good_rng_uniform(&r, -0.2, 0.2),
                          (float)(i % 7) * 4.0f - 12.0f + (float)good_rng_uniform(&r, -0.2, 0.2),
                          (float)good_rng_uniform(&r, -3.2, 3.2), cls, (float)good_rng_uniform(&r, 0, 1));
            m++;
        }
        for (i = 0; i < 10; i++) { /* clutter */
            g_in[m++] = obj((float)good_rng_uniform(&r, -50, 50), (float)good_rng_uniform(&r, -50, 50), 0.0f,
                            GOOD_CLASS_PEDESTRIAN, (float)good_rng_uniform(&r, 0, 0.3));
        }
        /* irregular time steps, 0.05 .. 0.15 s */
        assert_true(step((int64_t)f * 100000 + (int64_t)good_rng_uniform(&r, -50000, 50000) * ((f & 1) ? 1 : 0), g_in,
                         m, NULL, &n, &s) >= 0);
        total_out += n;
        confirmed += s.n_out_confirmed;
        assert_true(s.n_tracks <= GOOD_MAX_TRACKS);
    }
    c = good_heap_guard_end();
    print_message("300 frames, %lu objects out, %lu with a confirmed id: %zu heap calls\n", total_out, confirmed,
                  good_heap_calls(&c));
    assert_int_equal(good_heap_calls(&c), 0);
    assert_true(confirmed > total_out / 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_track_constant_velocity_id_and_velocity_from_timestamps),
        cmocka_unit_test(test_track_confident_detection_confirms_at_once),
        cmocka_unit_test(test_track_filtered_box_smooths_noise),
        cmocka_unit_test(test_track_filter_equals_dense_kalman),
        cmocka_unit_test(test_track_two_objects_keep_their_ids),
        cmocka_unit_test(test_track_birth_death_and_new_id),
        cmocka_unit_test(test_track_coast_emitted_decayed_and_bounded),
        cmocka_unit_test(test_track_yaw_across_pi_and_heading_flip),
        cmocka_unit_test(test_track_ego_motion_fixed_frame),
        cmocka_unit_test(test_track_bad_time_and_values),
        cmocka_unit_test(test_track_burst_over_capacity),
        cmocka_unit_test(test_track_small_capacity_evicts_weakest),
        cmocka_unit_test(test_track_hungarian_and_greedy_against_brute_force),
        cmocka_unit_test(test_track_affinity_bounds_exact_where_it_matters),
        cmocka_unit_test(test_track_fallback_pairs_small_objects),
        cmocka_unit_test(test_track_speed_gate_and_far_pairs),
        cmocka_unit_test(test_track_velocity_valid_and_clamped),
        cmocka_unit_test(test_track_rescore_and_mean_size),
        cmocka_unit_test(test_track_config_rejected),
        cmocka_unit_test(test_track_null_arguments_asserted),
        cmocka_unit_test(test_track_random_scene_accounting_zero_heap),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
