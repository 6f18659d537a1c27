/* SPDX-License-Identifier: MIT */
/*
 * Static-size Kalman tracker (docs/stages/track.md). Plain C99, fixed-size
 * arrays in the caller's state, no heap. Every loop is bounded by
 * GOOD_MAX_TRACKS, GOOD_TRACK_MAX_DETS or GOOD_MAX_CLASSES.
 */
#include "good/good_track.h"

#include <math.h>
#include <string.h>

#include "good/good_geometry.h"
#include "good_core_internal.h"
#include "track_internal.h"

#define NX GOOD_TRACK_NX
#define NZ GOOD_TRACK_NZ
#define AFF_INF 1e30f

void good_track_config_default(good_track_config_t *cfg)
{
    int c;
    if (cfg == NULL) {
        return;
    }
    (void)memset(cfg, 0, sizeof *cfg);
    for (c = 0; c < GOOD_MAX_CLASSES; c++) {
        good_track_class_config_t *k = &cfg->cls[c];
        /* AB3DMOT (v2) KITTI PointRCNN settings: Car hungarian giou_3d -0.2, min_hits 3, max_age 2;
         * Pedestrian greedy giou_3d -0.4, 1, 4; Cyclist hungarian dist_3d 6, 3, 4 */
        k->metric = GOOD_TRACK_GIOU_3D;
        k->assign = GOOD_TRACK_HUNGARIAN;
        k->threshold = -0.2f;
        k->gate_m = 10.0f;
        k->fallback_m = 0.0f;
        k->min_hits = 3;
        k->max_age = 2;
        k->tentative_score_scale = 0.5f; /* measured on the dev sequences: Cyclist 3D mod +0.9 */
        k->confirm_score = 2.0f;         /* off */
        k->emit_coast_frames = 0;
        k->coast_min_hits = 1;
        k->box_output = GOOD_TRACK_BOX_DETECTION;
    }
    cfg->cls[GOOD_CLASS_CAR].tentative_score_scale = 1.0f; /* < 1 cost Car AP (-0.06 at 0.5) */
    cfg->cls[GOOD_CLASS_CAR].confirm_score = 0.9f; /* dev sequences: Car HOTA 74.71 -> 75.98 (IDSW 105 -> 184) */
    cfg->cls[GOOD_CLASS_PEDESTRIAN].tentative_score_scale = 1.0f; /* min_hits 1: never tentative */
    cfg->cls[GOOD_CLASS_PEDESTRIAN].assign = GOOD_TRACK_GREEDY;
    cfg->cls[GOOD_CLASS_PEDESTRIAN].threshold = -0.4f;
    cfg->cls[GOOD_CLASS_PEDESTRIAN].min_hits = 1;
    cfg->cls[GOOD_CLASS_PEDESTRIAN].max_age = 4;
    cfg->cls[GOOD_CLASS_PEDESTRIAN].gate_m = 5.0f;
    cfg->cls[GOOD_CLASS_CYCLIST].metric = GOOD_TRACK_DIST_3D;
    cfg->cls[GOOD_CLASS_CYCLIST].threshold = -6.0f;
    cfg->cls[GOOD_CLASS_CYCLIST].max_age = 4;
    cfg->cls[GOOD_CLASS_CYCLIST].gate_m = 6.0f;
    cfg->max_tracks = GOOD_MAX_TRACKS;
    cfg->coast_decay = 0.5f;
    cfg->max_gap_s = 1.0f;
    /* AB3DMOT at 10 Hz: P0 = 10 (x..h), 10 * 1000 (m/frame)^2 on velocity = 1e6 (m/s)^2;
     * Q = 1 per frame (10 per s), 0.01 (m/frame)^2 per frame on velocity = 1 (m/s)^2 per frame; R = 1 */
    cfg->p0_pos_m2 = 10.0f;
    cfg->p0_yaw_rad2 = 10.0f;
    cfg->p0_size_m2 = 10.0f;
    cfg->p0_vel_m2s2 = 1e6f;
    cfg->q_pos_m2_per_s = 10.0f;
    cfg->q_yaw_rad2_per_s = 10.0f;
    cfg->q_size_m2_per_s = 10.0f;
    cfg->q_vel_m2s2_per_s = 10.0f;
    cfg->r_pos_m2 = 1.0f;
    cfg->r_yaw_rad2 = 1.0f;
    cfg->r_size_m2 = 1.0f;
}

static bool pos_finite(float v)
{
    return isfinite(v) && v > 0.0f;
}

static bool nonneg_finite(float v)
{
    return isfinite(v) && v >= 0.0f;
}

static bool unit_interval(float v)
{
    return isfinite(v) && v >= 0.0f && v <= 1.0f;
}

good_status_t good_track_init(good_track_state_t *st, const good_track_config_t *cfg)
{
    int c;
    GOOD_ASSERT_OR_RETURN(st != NULL && cfg != NULL, GOOD_ERR_INVAL);
    for (c = 0; c < GOOD_MAX_CLASSES; c++) {
        const good_track_class_config_t *k = &cfg->cls[c];
        if (k->metric > GOOD_TRACK_DIST_3D || k->assign > GOOD_TRACK_HUNGARIAN || !isfinite(k->threshold) ||
            !pos_finite(k->gate_m) || !nonneg_finite(k->fallback_m) || k->min_hits < 1 || k->max_age < 1 ||
            !unit_interval(k->tentative_score_scale) || !(k->confirm_score >= 0.0f) || k->coast_min_hits < 1 ||
            k->box_output > GOOD_TRACK_BOX_FILTERED) {
            return GOOD_ERR_INVAL;
        }
        if (k->metric == GOOD_TRACK_IOU_3D && (k->threshold < 0.0f || k->threshold > 1.0f)) {
            return GOOD_ERR_INVAL;
        }
        if (k->metric == GOOD_TRACK_GIOU_3D && (k->threshold < -1.0f || k->threshold > 1.0f)) {
            return GOOD_ERR_INVAL;
        }
        if (k->metric == GOOD_TRACK_DIST_3D && k->threshold > 0.0f) {
            return GOOD_ERR_INVAL;
        }
    }
    if (cfg->max_tracks < 1 || cfg->max_tracks > GOOD_MAX_TRACKS ||
        !unit_interval(cfg->coast_decay) ||
        !pos_finite(cfg->max_gap_s) || !pos_finite(cfg->p0_pos_m2) || !pos_finite(cfg->p0_yaw_rad2) ||
        !pos_finite(cfg->p0_size_m2) || !pos_finite(cfg->p0_vel_m2s2) || !nonneg_finite(cfg->q_pos_m2_per_s) ||
        !nonneg_finite(cfg->q_yaw_rad2_per_s) || !nonneg_finite(cfg->q_size_m2_per_s) ||
        !nonneg_finite(cfg->q_vel_m2s2_per_s) || !pos_finite(cfg->r_pos_m2) || !pos_finite(cfg->r_yaw_rad2) ||
        !pos_finite(cfg->r_size_m2)) {
        return GOOD_ERR_INVAL;
    }
    st->cfg = cfg;
    st->n_tracks = 0;
    st->next_id = 1;
    st->t_last_us = 0;
    st->started = false;
    st->had_pose = false;
    return GOOD_OK;
}

good_status_t good_track_reset(good_track_state_t *st)
{
    GOOD_ASSERT_OR_RETURN(st != NULL, GOOD_ERR_INVAL);
    GOOD_ASSERT_OR_RETURN(st->cfg != NULL, GOOD_ERR_STATE);
    st->n_tracks = 0;
    st->started = false;
    st->had_pose = false;
    return GOOD_OK;
}

const good_track_t *good_track_tracks(const good_track_state_t *st, size_t *n)
{
    if (st == NULL || n == NULL) {
        return NULL;
    }
    *n = st->n_tracks;
    return st->tracks;
}

/* ---- frames ---- */

static bool pose_finite(const good_pose3_t *T)
{
    int i;
    for (i = 0; i < 9; i++) {
        if (!isfinite(T->R[i])) {
            return false;
        }
    }
    return isfinite(T->t[0]) && isfinite(T->t[1]) && isfinite(T->t[2]);
}

/* box (sensor frame) -> tracker frame */
static void box_to_fixed(const good_pose3_t *T, const good_box3d_t *b, good_box3d_t *o)
{
    const float *R = T->R;
    const float c = cosf(b->yaw), s = sinf(b->yaw);
    int i;
    *o = *b;
    for (i = 0; i < 3; i++) {
        o->center[i] = R[3 * i] * b->center[0] + R[3 * i + 1] * b->center[1] + R[3 * i + 2] * b->center[2] + T->t[i];
    }
    o->yaw = good_wrap_pi(atan2f(R[3] * c + R[4] * s, R[0] * c + R[1] * s));
}

/* tracker frame -> sensor frame (R^T (p - t)) */
static void box_to_sensor(const good_pose3_t *T, const good_box3d_t *b, good_box3d_t *o)
{
    const float *R = T->R;
    const float c = cosf(b->yaw), s = sinf(b->yaw);
    const float d[3] = {b->center[0] - T->t[0], b->center[1] - T->t[1], b->center[2] - T->t[2]};
    int i;
    *o = *b;
    for (i = 0; i < 3; i++) {
        o->center[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
    }
    o->yaw = good_wrap_pi(atan2f(R[1] * c + R[4] * s, R[0] * c + R[3] * s));
}

static void vel_to_sensor(const good_pose3_t *T, const float v[3], float o[3])
{
    int i;
    if (T == NULL) {
        o[0] = v[0];
        o[1] = v[1];
        o[2] = v[2];
        return;
    }
    for (i = 0; i < 3; i++) {
        o[i] = T->R[i] * v[0] + T->R[3 + i] * v[1] + T->R[6 + i] * v[2];
    }
}

/* ---- Kalman filter ---- */

static void track_box(const good_track_t *t, good_box3d_t *b)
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

static void kf_init(const good_track_config_t *cfg, good_track_t *t, const good_box3d_t *b)
{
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
        t->P[(7 + i) * NX + 7 + i] = cfg->p0_vel_m2s2;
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

/* ---- association ---- */

/* The metric's floor: what a pair that cannot be associated gets. */
static float floor_of(const good_track_class_config_t *k)
{
    return k->metric == GOOD_TRACK_IOU_3D ? 0.0f : k->metric == GOOD_TRACK_GIOU_3D ? -1.0f : -k->gate_m;
}

/*
 * Affinity of a predicted track box a and a detection b. Pairs that cannot reach the threshold get the
 * floor without the polygon work: beyond gate_m; for IoU, footprints too far apart to touch; for GIoU,
 * disjoint footprints (centre distance d > sum of the half-diagonals, so I = 0 and U = Va + Vb) whose
 * GIoU = U / C - 1 is provably below the threshold: the hull of the footprints contains the trapezoid
 * between the chords through both centres perpendicular to the centre line (each at least the box's
 * smaller side s long) and the far half of each box, so C >= (d (sa + sb) / 2 + (Aa + Ab) / 2) hmax.
 */
float good_track_affinity(const good_track_class_config_t *k, const good_box3d_t *a, const good_box3d_t *b)
{
    const float dx = a->center[0] - b->center[0], dy = a->center[1] - b->center[1];
    const float d2 = dx * dx + dy * dy;
    float v;
    if (d2 > k->gate_m * k->gate_m) {
        return floor_of(k);
    }
    if (k->metric == GOOD_TRACK_DIST_3D) {
        const float dz = a->center[2] - b->center[2];
        return -sqrtf(d2 + dz * dz);
    }
    {
        const float ra2 = 0.25f * (a->size_m[0] * a->size_m[0] + a->size_m[1] * a->size_m[1]);
        const float rb2 = 0.25f * (b->size_m[0] * b->size_m[0] + b->size_m[1] * b->size_m[1]);
        const float rsum = sqrtf(ra2) + sqrtf(rb2);
        if (d2 > rsum * rsum) { /* the footprints are disjoint */
            float c_lb, va, vb;
            if (k->metric == GOOD_TRACK_IOU_3D) {
                return 0.0f;
            }
            va = a->size_m[0] * a->size_m[1] * a->size_m[2];
            vb = b->size_m[0] * b->size_m[1] * b->size_m[2];
            c_lb = (0.5f * sqrtf(d2) * (fminf(a->size_m[0], a->size_m[1]) + fminf(b->size_m[0], b->size_m[1])) +
                    0.5f * (a->size_m[0] * a->size_m[1] + b->size_m[0] * b->size_m[1])) *
                   fmaxf(a->size_m[2], b->size_m[2]);
            if ((va + vb) < (1.0f + k->threshold) * c_lb * 0.999f) { /* margin for rounding */
                return -1.0f;
            }
        }
    }
    if (k->metric == GOOD_TRACK_IOU_3D) {
        return good_iou_3d(a, b, &v) == GOOD_OK ? v : 0.0f;
    }
    return good_giou_3d(a, b, &v) == GOOD_OK ? v : -1.0f;
}

/* Greedy on the nr x nc matrix A (row-major): highest entry >= thr first; row_to_col[i] = j or -1.
 * Per-row best entries are kept and recomputed only for rows whose best column was taken. */
static void assign_greedy(good_track_state_t *st, const float *A, int nr, int nc, float thr, int16_t *row_to_col)
{
    float *best = st->hu;
    int16_t *bcol = st->hp;
    uint8_t *cused = st->hused;
    int i, j, it;
    for (j = 0; j < nc; j++) {
        cused[j] = 0;
    }
    for (i = 0; i < nr; i++) {
        row_to_col[i] = -1;
        bcol[i] = -1;
        best[i] = -AFF_INF;
        for (j = 0; j < nc; j++) {
            const float a = A[i * nc + j];
            if (a >= thr && a > best[i]) {
                best[i] = a;
                bcol[i] = (int16_t)j;
            }
        }
    }
    for (it = 0; it < nr; it++) {
        int bi = -1;
        int col;
        for (i = 0; i < nr; i++) {
            if (bcol[i] >= 0 && (bi < 0 || best[i] > best[bi])) {
                bi = i;
            }
        }
        if (bi < 0) {
            break;
        }
        col = bcol[bi];
        row_to_col[bi] = (int16_t)col;
        cused[col] = 1;
        bcol[bi] = -1;
        for (i = 0; i < nr; i++) {
            if (bcol[i] == col) {
                bcol[i] = -1;
                best[i] = -AFF_INF;
                for (j = 0; j < nc; j++) {
                    const float a = A[i * nc + j];
                    if (!cused[j] && a >= thr && a > best[i]) {
                        best[i] = a;
                        bcol[i] = (int16_t)j;
                    }
                }
            }
        }
    }
}

/* Hungarian (shortest augmenting path, O(n^2 m)) maximising the sum of A over an nr x nc matrix;
 * pairs below thr are dropped afterwards (as AB3DMOT does). Works on the transpose when nr > nc. */
static void assign_hungarian(good_track_state_t *st, const float *A, int nr, int nc, float thr, int16_t *row_to_col)
{
    const bool tr = nr > nc;
    const int n = tr ? nc : nr, m = tr ? nr : nc;
    float *u = st->hu, *v = st->hv, *minv = st->hminv;
    int16_t *p = st->hp, *way = st->hway;
    uint8_t *used = st->hused;
    int i, j;
#define COST(r, c) (tr ? -A[((c)-1) * nc + ((r)-1)] : -A[((r)-1) * nc + ((c)-1)])
    for (j = 0; j <= m; j++) {
        v[j] = 0.0f;
        p[j] = 0;
        way[j] = 0;
    }
    for (i = 0; i <= n; i++) {
        u[i] = 0.0f;
    }
    for (i = 1; i <= n; i++) {
        int j0 = 0, guard;
        p[0] = (int16_t)i;
        for (j = 0; j <= m; j++) {
            minv[j] = AFF_INF;
            used[j] = 0;
        }
        for (guard = 0; guard <= m; guard++) { /* each pass marks one more column: at most m + 1 */
            const int i0 = p[j0];
            float delta = AFF_INF;
            int j1 = 0;
            used[j0] = 1;
            for (j = 1; j <= m; j++) {
                if (!used[j]) {
                    const float cur = COST(i0, j) - u[i0] - v[j];
                    if (cur < minv[j]) {
                        minv[j] = cur;
                        way[j] = (int16_t)j0;
                    }
                    if (minv[j] < delta) {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            if (j1 == 0) {
                break; /* not reachable with finite costs and n <= m */
            }
            for (j = 0; j <= m; j++) {
                if (used[j] != 0u) {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if (p[j0] == 0) {
                break;
            }
        }
        for (guard = 0; guard <= m && j0 != 0; guard++) {
            const int j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
        }
    }
#undef COST
    for (i = 0; i < nr; i++) {
        row_to_col[i] = -1;
    }
    for (j = 1; j <= m; j++) {
        if (p[j] > 0) {
            const int r = tr ? j - 1 : p[j] - 1, c = tr ? p[j] - 1 : j - 1;
            if (A[r * nc + c] >= thr) {
                row_to_col[r] = (int16_t)c;
            }
        }
    }
}

void good_track_solve(good_track_state_t *st, const float *A, int nr, int nc, float thr, int assign,
                      int16_t *row_to_col)
{
    if (st == NULL || A == NULL || row_to_col == NULL || nr <= 0 || nc <= 0) {
        return;
    }
    if (assign == GOOD_TRACK_HUNGARIAN) {
        assign_hungarian(st, A, nr, nc, thr, row_to_col);
    } else {
        assign_greedy(st, A, nr, nc, thr, row_to_col);
    }
}

/* Associate the tracks and detections of class c; sets trk_det / det_trk. */
static void associate_class(good_track_state_t *st, int c, int n_det, good_track_stats_t *s)
{
    const good_track_class_config_t *k = &st->cfg->cls[c];
    int16_t *ri = st->ri, *ci = st->ci;
    int16_t r2c[GOOD_MAX_TRACKS];
    good_box3d_t pb;
    int nt = 0, nd = 0, i, j;
    for (i = 0; i < st->n_tracks; i++) {
        if (st->tracks[i].class_id == c) {
            ri[nt++] = (int16_t)i;
        }
    }
    for (j = 0; j < n_det; j++) {
        if (st->det[j].class_id == c) {
            ci[nd++] = (int16_t)j;
        }
    }
    if (nt == 0 || nd == 0) {
        return;
    }
    for (i = 0; i < nt; i++) {
        track_box(&st->tracks[ri[i]], &pb);
        for (j = 0; j < nd; j++) {
            st->aff[i * nd + j] = good_track_affinity(k, &pb, &st->det[ci[j]]);
        }
    }
    good_track_solve(st, st->aff, nt, nd, k->threshold, k->assign, r2c);
    for (i = 0; i < nt; i++) {
        if (r2c[i] >= 0) {
            st->trk_det[ri[i]] = ci[r2c[i]];
            st->det_trk[ci[r2c[i]]] = ri[i];
            s->n_matched++;
        }
    }
    if (k->fallback_m > 0.0f) {
        int mt = 0, md = 0;
        for (i = 0; i < nt; i++) {
            if (st->trk_det[ri[i]] < 0) {
                ri[mt++] = ri[i];
            }
        }
        for (j = 0; j < nd; j++) {
            if (st->det_trk[ci[j]] < 0) {
                ci[md++] = ci[j];
            }
        }
        if (mt == 0 || md == 0) {
            return;
        }
        for (i = 0; i < mt; i++) {
            const good_track_t *t = &st->tracks[ri[i]];
            for (j = 0; j < md; j++) {
                const float dx = t->x[0] - st->det[ci[j]].center[0], dy = t->x[1] - st->det[ci[j]].center[1];
                st->aff[i * md + j] = -sqrtf(dx * dx + dy * dy);
            }
        }
        assign_greedy(st, st->aff, mt, md, -k->fallback_m, r2c);
        for (i = 0; i < mt; i++) {
            if (r2c[i] >= 0 && st->aff[i * md + r2c[i]] > -k->fallback_m) {
                st->trk_det[ri[i]] = ci[r2c[i]];
                st->det_trk[ci[r2c[i]]] = ri[i];
                s->n_matched++;
                s->n_matched_fallback++;
            }
        }
    }
}

/* true when track a is weaker than track b: tentative before confirmed, then more missed frames,
 * then a lower last score, then the younger id (deterministic) */
static bool weaker(const good_track_t *a, const good_track_t *b)
{
    if (a->confirmed != b->confirmed) {
        return !a->confirmed;
    }
    if (a->misses != b->misses) {
        return a->misses > b->misses;
    }
    if (a->last.box.score < b->last.box.score || a->last.box.score > b->last.box.score) {
        return a->last.box.score < b->last.box.score;
    }
    return a->id > b->id;
}

static bool object_valid(const good_object_t *o)
{
    return good_box3d_valid(&o->box) && isfinite(o->box.score);
}

bool good_track_stats_consistent(const good_track_stats_t *s, size_t n_out)
{
    bool ok = false;
    if (s != NULL) {
        const uint32_t emitted = s->n_out_confirmed + s->n_out_tentative + s->n_out_untracked;
        ok = (s->n_in == ((s->drop_invalid + s->drop_class + s->drop_capacity + s->drop_output) + emitted)) &&
             (n_out == ((size_t)emitted + s->n_out_coast));
    }
    return ok;
}

good_status_t good_track_step(good_track_state_t *st, int64_t t_us, const good_object_t *in, size_t n_in,
                              const good_pose3_t *T_fixed_lidar, good_object_t *out, size_t out_cap,
                              size_t *n_out, good_track_stats_t *stats)
{
    good_track_stats_t s;
    const good_track_config_t *cfg;
    const good_pose3_t *T = T_fixed_lidar;
    good_status_t ret = GOOD_OK;
    int nd = 0, i, j, w, nc;
    size_t q, k;
    float dt = 0.0f;

    GOOD_ASSERT_OR_RETURN(st != NULL && n_out != NULL && (in != NULL || n_in == 0) &&
                              (out != NULL || out_cap == 0),
                          GOOD_ERR_INVAL);
    GOOD_ASSERT_OR_RETURN(st->cfg != NULL, GOOD_ERR_STATE);
    cfg = st->cfg;
    *n_out = 0;
    (void)memset(&s, 0, sizeof s);
    s.n_in = (uint32_t)(n_in > UINT32_MAX ? UINT32_MAX : n_in);

    /* time and frame checks: untrusted, never asserted */
    if (T != NULL && !pose_finite(T)) {
        T = NULL; /* this frame runs in the sensor frame */
        s.pose_invalid = true;
    }
    if (st->started) {
        if (s.pose_invalid || (T != NULL) != st->had_pose) {
            s.reset_reason = 3;
        } else if (t_us < st->t_last_us) {
            s.reset_reason = 1;
        } else if ((double)(t_us - st->t_last_us) * 1e-6 > (double)cfg->max_gap_s) {
            s.reset_reason = 2;
        } else {
            dt = (float)((double)(t_us - st->t_last_us) * 1e-6);
            s.dt_zero = t_us == st->t_last_us;
        }
    }
    if (s.reset_reason != 0) {
        s.n_resets = 1;
        st->n_tracks = 0;
    }
    st->started = true;
    st->had_pose = T != NULL;
    st->t_last_us = t_us;
    s.dt_s = dt;

    /* ingest: valid detections, the highest scores when over capacity, kept in input order */
    for (q = 0; q < n_in; q++) {
        const good_object_t *o = &in[q];
        if (o->box.class_id < 0 || o->box.class_id >= GOOD_MAX_CLASSES) {
            s.drop_class++;
            continue;
        }
        if (!object_valid(o)) {
            s.drop_invalid++;
            continue;
        }
        if (nd < GOOD_TRACK_MAX_DETS && q <= INT16_MAX) {
            st->det_src[nd++] = (int16_t)q;
            continue;
        }
        /* full: replace the lowest score kept (the earliest on ties) if this one is higher */
        s.drop_capacity++;
        ret = GOOD_NOTE_TRUNCATED;
        if (q <= INT16_MAX) {
            int lo = 0;
            for (j = 1; j < nd; j++) {
                if (in[st->det_src[j]].box.score < in[st->det_src[lo]].box.score) {
                    lo = j;
                }
            }
            if (o->box.score > in[st->det_src[lo]].box.score) {
                for (j = lo; j + 1 < nd; j++) { /* keep input order */
                    st->det_src[j] = st->det_src[j + 1];
                }
                st->det_src[nd - 1] = (int16_t)q;
            }
        }
    }
    for (j = 0; j < nd; j++) {
        const good_box3d_t *b = &in[st->det_src[j]].box;
        if (T != NULL) {
            box_to_fixed(T, b, &st->det[j]);
        } else {
            st->det[j] = *b;
        }
        st->det[j].yaw = good_wrap_pi(st->det[j].yaw);
        st->det_trk[j] = -1;
    }

    /* predict */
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

    /* associate, per class */
    for (i = 0; i < GOOD_MAX_CLASSES; i++) {
        associate_class(st, i, nd, &s);
    }

    /* update */
    for (i = 0; i < st->n_tracks; i++) {
        good_track_t *t = &st->tracks[i];
        const int d = st->trk_det[i];
        if (d < 0) {
            continue;
        }
        if (!kf_update(cfg, t, &st->det[d])) {
            kf_init(cfg, t, &st->det[d]);
        }
        if (t->hits < UINT16_MAX) {
            t->hits++;
        }
        t->misses = 0;
        t->last = in[st->det_src[d]];
        t->confirmed = t->confirmed || t->hits >= cfg->cls[t->class_id].min_hits ||
                       st->det[d].score >= cfg->cls[t->class_id].confirm_score;
    }

    /* deaths, then re-index the matches */
    for (i = 0, w = 0; i < st->n_tracks; i++) {
        const good_track_t *t = &st->tracks[i];
        if (t->misses >= cfg->cls[t->class_id].max_age) {
            s.n_deaths++;
            continue;
        }
        if (w != i) {
            st->tracks[w] = *t;
        }
        st->trk_det[w] = st->trk_det[i];
        if (st->trk_det[w] >= 0) {
            st->det_trk[st->trk_det[w]] = (int16_t)w;
        }
        w++;
    }
    st->n_tracks = (uint16_t)w;

    /* births: unmatched detections, highest score first; when full, the weakest unmatched track goes */
    for (;;) {
        int bd = -1, slot = -1;
        good_track_t *t;
        for (j = 0; j < nd; j++) {
            if (st->det_trk[j] == -1 && (bd < 0 || st->det[j].score > st->det[bd].score)) {
                bd = j;
            }
        }
        if (bd < 0) {
            break;
        }
        if (st->n_tracks < cfg->max_tracks) {
            slot = st->n_tracks++;
        } else {
            for (i = 0; i < st->n_tracks; i++) {
                const good_track_t *c = &st->tracks[i];
                if (c->misses > 0 && (slot < 0 || weaker(c, &st->tracks[slot]))) {
                    slot = i; /* only tracks without a detection this frame may go */
                }
            }
            if (slot < 0) {
                st->det_trk[bd] = -2;
                s.n_birth_refused++;
                continue;
            }
            s.n_evicted++;
        }
        t = &st->tracks[slot];
        (void)memset(t, 0, sizeof *t);
        kf_init(cfg, t, &st->det[bd]);
        t->id = st->next_id;
        st->next_id = st->next_id == UINT32_MAX ? 1u : st->next_id + 1u;
        t->class_id = st->det[bd].class_id;
        t->hits = 1;
        t->confirmed = cfg->cls[t->class_id].min_hits <= 1 || st->det[bd].score >= cfg->cls[t->class_id].confirm_score;
        t->last = in[st->det_src[bd]];
        st->trk_det[slot] = (int16_t)bd;
        st->det_trk[bd] = (int16_t)slot;
        s.n_births++;
    }

    /* output: the detections in input order, then coasting tracks (lowest priority) */
    if ((size_t)nd > out_cap) {
        /* drop the lowest final scores: mark them with det_src = -1 - src */
        int excess = nd - (int)out_cap;
        ret = GOOD_NOTE_TRUNCATED;
        while (excess-- > 0) {
            int lo = -1;
            float slo = 0.0f;
            for (j = 0; j < nd; j++) {
                float sc;
                if (st->det_src[j] < 0) {
                    continue;
                }
                sc = st->det[j].score;
                if (st->det_trk[j] >= 0 && !st->tracks[st->det_trk[j]].confirmed) {
                    sc *= cfg->cls[st->det[j].class_id].tentative_score_scale;
                }
                if (lo < 0 || sc < slo) {
                    lo = j;
                    slo = sc;
                }
            }
            if (lo < 0) {
                break; /* not reached: each pass has an unmarked detection (cppcheck negativeIndex) */
            }
            st->det_src[lo] = (int16_t)(-1 - st->det_src[lo]);
            s.drop_output++;
        }
    }
    k = 0;
    for (j = 0; j < nd; j++) {
        good_object_t *o;
        const int ti = st->det_trk[j];
        if (st->det_src[j] < 0) {
            st->det_src[j] = (int16_t)(-1 - st->det_src[j]);
            continue;
        }
        o = &out[k++];
        *o = in[st->det_src[j]];
        o->track_id = 0;
        o->age = 0;
        o->velocity[0] = o->velocity[1] = o->velocity[2] = 0.0f;
        if (ti < 0) {
            s.n_out_untracked++;
            continue;
        }
        {
            const good_track_t *t = &st->tracks[ti];
            vel_to_sensor(T, &t->x[7], o->velocity);
            o->age = t->age;
            if (t->confirmed) {
                o->track_id = t->id;
                s.n_out_confirmed++;
                if (cfg->cls[t->class_id].box_output == GOOD_TRACK_BOX_FILTERED) {
                    good_box3d_t b;
                    track_box(t, &b);
                    b.score = o->box.score;
                    if (T != NULL) {
                        box_to_sensor(T, &b, &o->box);
                    } else {
                        o->box = b;
                    }
                }
            } else {
                o->box.score *= cfg->cls[t->class_id].tentative_score_scale;
                s.n_out_tentative++;
            }
        }
    }
    nc = 0;
    for (i = 0; i < st->n_tracks; i++) {
        const good_track_t *t = &st->tracks[i];
        good_object_t *o;
        good_box3d_t b;
        float sc = t->last.box.score;
        uint16_t m;
        if (t->misses == 0 || t->misses > cfg->cls[t->class_id].emit_coast_frames || !t->confirmed ||
            t->hits < cfg->cls[t->class_id].coast_min_hits) {
            continue;
        }
        if (k >= out_cap) {
            ret = GOOD_NOTE_TRUNCATED;
            break;
        }
        for (m = 0; m < t->misses; m++) {
            sc *= cfg->coast_decay;
        }
        o = &out[k++];
        *o = t->last;
        track_box(t, &b);
        b.score = sc;
        if (T != NULL) {
            box_to_sensor(T, &b, &o->box);
        } else {
            o->box = b;
        }
        o->provenance = GOOD_PROV_TRACKED;
        o->idx_3d = -1;
        o->idx_2d = -1;
        o->camera = -1;
        o->score_3d = 0.0f;
        o->score_2d = 0.0f;
        o->match_conf = 0.0f;
        o->refine_status = 0;
        o->track_id = t->id;
        o->age = t->age;
        vel_to_sensor(T, &t->x[7], o->velocity);
        nc++;
    }
    s.n_out_coast = (uint32_t)nc;
    s.n_tracks = st->n_tracks;
    *n_out = k;
    if (stats != NULL) {
        *stats = s;
    }
    return ret;
}
