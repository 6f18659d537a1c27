/* SPDX-License-Identifier: MIT */
/*
 * The tracker's Kalman filter (docs/stages/track.md): AB3DMOT's 10-state constant-velocity filter,
 * the predict and update phases of good_track_step. Plain C99, no heap.
 */
#include <math.h>
#include <string.h>

#include "good/good_geometry.h"
#include "track_internal.h"

#define NX GOOD_TRACK_NX

void good_track_kf_box(const good_track_t *t, good_box3d_t *b)
{
    int i;
    for (i = 0; i < 3; i++) {
        b->center[i] = t->x[i];
        b->size_m[i] = t->x[4 + i] > 1e-3f ? t->x[4 + i] : 1e-3f;
    }
    b->yaw = good_wrap_pi(t->x[3]);
    b->score = t->last.box.score;
    b->class_id = t->class_id;
}

void good_track_kf_init(const good_track_config_t *cfg, good_track_t *t, const good_box3d_t *b)
{
    const float p0v = cfg->cls[b->class_id].p0_vel_m2s2 > 0.0f ? cfg->cls[b->class_id].p0_vel_m2s2 : cfg->p0_vel_m2s2;
    int i;
    (void)memset(t->x, 0, sizeof t->x);
    (void)memset(t->P, 0, sizeof t->P);
    t->x[0] = b->center[0];
    t->x[1] = b->center[1];
    t->x[2] = b->center[2];
    t->x[3] = b->yaw;
    t->x[4] = b->size_m[0];
    t->x[5] = b->size_m[1];
    t->x[6] = b->size_m[2];
    for (i = 0; i < 3; i++) {
        t->P[i * NX + i] = cfg->p0_pos_m2;
        t->P[(4 + i) * NX + 4 + i] = cfg->p0_size_m2;
        t->P[(7 + i) * NX + 7 + i] = p0v;
    }
    t->P[3 * NX + 3] = cfg->p0_yaw_rad2;
}

/*
 * The filter is AB3DMOT's 10-state constant-velocity Kalman filter. With P0, Q and R diagonal and F
 * coupling only each position with its velocity, P stays block-diagonal for ever: three 2x2 blocks
 * (x, vx), (y, vy), (z, vz) and four scalars (yaw, l, w, h). The code below is that same filter written
 * per block (exact, not an approximation; tests/test_track.c checks it against a dense 10x10 filter):
 * about 60 flops per update instead of about 3000. P is kept in the dense row-major layout, zeros
 * outside the blocks.
 */
#define PIJ(P, i, j) ((P)[(i) * NX + (j)])

/* x += v dt; P = F P F^T + Q dt */
static void kf_predict(const good_track_config_t *cfg, good_track_t *t, float dt)
{
    float *P = t->P;
    int i;
    for (i = 0; i < 3; i++) {
        t->x[i] += dt * t->x[7 + i];
    }
    t->x[3] = good_wrap_pi(t->x[3]);
    if (!(dt > 0.0f)) {
        return;
    }
    for (i = 0; i < 3; i++) {
        const int v = 7 + i;
        const float pv = PIJ(P, i, v), vv = PIJ(P, v, v);
        PIJ(P, i, i) += dt * (2.0f * pv + dt * vv) + cfg->q_pos_m2_per_s * dt;
        PIJ(P, i, v) = PIJ(P, v, i) = pv + dt * vv;
        PIJ(P, v, v) = vv + cfg->q_vel_m2s2_per_s * dt;
        PIJ(P, 4 + i, 4 + i) += cfg->q_size_m2_per_s * dt;
    }
    PIJ(P, 3, 3) += cfg->q_yaw_rad2_per_s * dt;
}

/* scalar measurement of state i (with velocity state v >= 0 coupled to it, or -1) */
static void kf_update_1(float *x, float *P, int i, int v, float y, float r)
{
    const float pii = PIJ(P, i, i);
    const float S = pii + r;
    const float k = pii / S;
    x[i] += k * y;
    if (v >= 0) {
        const float piv = PIJ(P, i, v);
        const float kv = piv / S;
        x[v] += kv * y;
        PIJ(P, v, v) -= kv * piv;
        PIJ(P, i, v) = PIJ(P, v, i) = piv - k * piv;
    }
    PIJ(P, i, i) = pii - k * pii;
}

/* Update with z = (x, y, z, yaw, l, w, h); H = [I7 0]. The yaw follows AB3DMOT's orientation
 * correction: when the detection's heading is more than 90 degrees from the track's, the track
 * is turned by pi first (the detector's 180-degree flip), so the residual is always acute.
 * Returns false on a non-finite result (the caller re-initialises the track). */
static bool kf_update(const good_track_config_t *cfg, good_track_t *t, const good_box3d_t *b)
{
    float d;
    int i;
    d = good_wrap_pi(b->yaw - t->x[3]);
    if (fabsf(d) > 0.5f * GOOD_PI_F) {
        t->x[3] = good_wrap_pi(t->x[3] + GOOD_PI_F);
        d = good_wrap_pi(b->yaw - t->x[3]);
    }
    for (i = 0; i < 3; i++) {
        kf_update_1(t->x, t->P, i, 7 + i, b->center[i] - t->x[i], cfg->r_pos_m2);
        kf_update_1(t->x, t->P, 4 + i, -1, b->size_m[i] - t->x[4 + i], cfg->r_size_m2);
    }
    kf_update_1(t->x, t->P, 3, -1, d, cfg->r_yaw_rad2);
    t->x[3] = good_wrap_pi(t->x[3]);
    for (i = 0; i < NX; i++) {
        if (!isfinite(t->x[i])) {
            return false;
        }
    }
    return true;
}

float good_track_speed_limit(const good_track_state_t *st, const good_track_class_config_t *k)
{
    if (!(k->max_speed_mps > 0.0f)) {
        return 0.0f;
    }
    return k->max_speed_mps + (st->had_pose ? 0.0f : st->cfg->ego_speed_max_mps);
}

void good_track_note_hit(good_track_t *t, const good_box3d_t *b, int64_t t_us)
{
    /* running mean over the first 10 hits, then exponential with weight 0.1 */
    const float w = 1.0f / (float)(t->hits < 10u ? (t->hits > 0u ? t->hits : 1u) : 10u);
    int i;
    if (t->hits <= 1u) {
        t->score_mean = b->score;
        t->score_peak = b->score;
    } else {
        t->score_mean += w * (b->score - t->score_mean);
        t->score_peak = fmaxf(b->score, t->score_peak);
    }
    for (i = 0; i < 3; i++) {
        if (t->hits <= 1u) {
            t->size_mean[i] = b->size_m[i];
        } else {
            t->size_mean[i] += w * (b->size_m[i] - t->size_mean[i]);
        }
        t->hit_pos[i] = b->center[i];
    }
    t->hit_t_us = t_us;
}

void good_track_predict(good_track_state_t *st, float dt)
{
    const good_track_config_t *cfg = st->cfg;
    int i;
    for (i = 0; i < st->n_tracks; i++) {
        good_track_t *t = &st->tracks[i];
        kf_predict(cfg, t, dt);
        if (t->age < UINT16_MAX) {
            t->age++;
        }
        if (t->misses < UINT16_MAX) {
            t->misses++;
        }
        st->trk_det[i] = -1;
    }
}

void good_track_update(good_track_state_t *st, const good_object_t *in)
{
    const good_track_config_t *cfg = st->cfg;
    int i;
    for (i = 0; i < st->n_tracks; i++) {
        good_track_t *t = &st->tracks[i];
        const int d = st->trk_det[i];
        if (d < 0) {
            continue;
        }
        if (!kf_update(cfg, t, &st->det[d])) {
            good_track_kf_init(cfg, t, &st->det[d]);
        }
        if (t->hits < UINT16_MAX) {
            t->hits++;
        }
        good_track_note_hit(t, &st->det[d], st->t_last_us);
        t->misses = 0;
        t->last = in[st->det_src[d]];
        t->confirmed = t->confirmed || t->hits >= cfg->cls[t->class_id].min_hits ||
                       st->det[d].score >= cfg->cls[t->class_id].confirm_score;
    }
}
