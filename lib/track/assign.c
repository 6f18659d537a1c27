/* SPDX-License-Identifier: MIT */
/*
 * The tracker's association (docs/stages/track.md): affinity of predicted tracks and detections per
 * class, assignment (Hungarian or greedy), the centre-distance fallback. Plain C99, no heap: the
 * matrices are the state's workspace, every loop bounded by GOOD_MAX_TRACKS and GOOD_TRACK_MAX_DETS.
 */
#include <math.h>

#include "good/good_geometry.h"
#include "track_internal.h"

#define AFF_INF 1e30f

/* The metric's floor: what a pair that cannot be associated gets. For the distance it is below the threshold
 * (minus the larger of gate_m and the threshold's distance, minus 1 m): -gate_m alone equals the threshold when
 * gate_m is the threshold's distance (Cyclist: 6 m), and then a pair of any distance was kept. */
static float floor_of(const good_track_class_config_t *k)
{
    return k->metric == GOOD_TRACK_IOU_3D ? 0.0f
           : k->metric == GOOD_TRACK_GIOU_3D ? -1.0f
                                              : fminf(-k->gate_m, k->threshold) - 1.0f;
}

/* The value of a pair refused by the speed gate: strictly below the threshold, whatever the metric. */
static float refused_of(const good_track_class_config_t *k)
{
    return fminf(floor_of(k), k->threshold) - 1.0f;
}

/* true when detection b is farther from track t's last detection than the class's speed limit allows in the
 * time since it (v_max * elapsed + gate_slack_m, bird's-eye) */
static bool speed_gated(const good_track_state_t *st, const good_track_t *t, const good_box3d_t *b, float v_max)
{
    double el;
    float dx, dy, r;
    if (!(v_max > 0.0f) || t->hits == 0u) {
        return false;
    }
    el = (double)(st->t_last_us - t->hit_t_us) * 1e-6;
    if (!(el > 0.0)) {
        return false; /* same timestamp: the distance gate alone */
    }
    dx = b->center[0] - t->hit_pos[0];
    dy = b->center[1] - t->hit_pos[1];
    r = (float)((double)v_max * el) + st->cfg->gate_slack_m;
    return dx * dx + dy * dy > r * r;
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
    const float v_max = good_track_speed_limit(st, k);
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
        const good_track_t *t = &st->tracks[ri[i]];
        good_track_kf_box(t, &pb);
        for (j = 0; j < nd; j++) {
            float a = good_track_affinity(k, &pb, &st->det[ci[j]]);
            if (a >= k->threshold && speed_gated(st, t, &st->det[ci[j]], v_max)) {
                a = refused_of(k);
                s->n_speed_gated++;
            }
            st->aff[i * nd + j] = a;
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
                st->aff[i * md + j] = speed_gated(st, t, &st->det[ci[j]], v_max) ? -AFF_INF
                                                                                  : -sqrtf(dx * dx + dy * dy);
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

void good_track_associate(good_track_state_t *st, int n_det, good_track_stats_t *s)
{
    int c;
    for (c = 0; c < GOOD_MAX_CLASSES; c++) {
        associate_class(st, c, n_det, s);
    }
}
