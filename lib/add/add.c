/* SPDX-License-Identifier: MIT */
/* Add: cuboid from one 2D box, yaw fit, Algorithm 1 depth sweep, libccd (GJK) overlap. */
#include <math.h>
#include <string.h>

#include <ccd/ccd.h>

#include "good/good_add.h"
#include "good/good_geometry.h"
#include "good_core_internal.h"

good_status_t good_add_config_default_checked(good_add_config_t *cfg, size_t config_bytes, uint32_t abi_fp)
{
    GOOD_ABI_CHECK(config_bytes, sizeof(good_add_config_t), abi_fp, GOOD_ABI_FP_ADD);
    if (cfg == NULL) {
        return GOOD_ERR_INVAL;
    }
    (void)memset(cfg, 0, sizeof *cfg);
    /* KITTI training-set mean sizes (l, w, h) */
    cfg->size_prior[GOOD_CLASS_CAR][0] = 3.88f;
    cfg->size_prior[GOOD_CLASS_CAR][1] = 1.63f;
    cfg->size_prior[GOOD_CLASS_CAR][2] = 1.53f;
    cfg->size_prior[GOOD_CLASS_PEDESTRIAN][0] = 0.84f;
    cfg->size_prior[GOOD_CLASS_PEDESTRIAN][1] = 0.66f;
    cfg->size_prior[GOOD_CLASS_PEDESTRIAN][2] = 1.76f;
    cfg->size_prior[GOOD_CLASS_CYCLIST][0] = 1.76f;
    cfg->size_prior[GOOD_CLASS_CYCLIST][1] = 0.60f;
    cfg->size_prior[GOOD_CLASS_CYCLIST][2] = 1.74f;
    cfg->min_score_2d[GOOD_CLASS_CAR] = 0.5f;
    cfg->min_score_2d[GOOD_CLASS_PEDESTRIAN] = 0.5f;
    cfg->min_score_2d[GOOD_CLASS_CYCLIST] = 0.5f;
    cfg->min_height_px = 0.0f;
    cfg->explained_iou = 0.5f;
    cfg->nonground_m = 0.2f;
    cfg->step_m = 0.2f;
    cfg->ground_radius_m = 1.0f;
    cfg->max_range_m = 80.0f;
    cfg->dup_shrink = 0.9f;
    cfg->score_scale = 0.5f; /* 1.0 raises centre-distance AP, lowers Car 3D / BEV AP (docs/stages/add.md) */
    cfg->max_points = 512;
    cfg->min_points = 3;
    cfg->n_yaw = 12;
    cfg->n_steps = 20;
    cfg->mode = GOOD_ADD_PAPER; /* with !reseat_z: the paper's Algorithm 1 exactly (docs/stages/add.md) */
    cfg->camera_only = false;
    cfg->reseat_z = true;
    cfg->bottom_margin_px = 2.0f;
    cfg->trunc_quantile = 0.2f;
    cfg->yaw_points = 0; /* 30: yaw error of added cars 12.1 -> 6.4 deg, but Car / Cyclist 3D AP lower (docs/stages/add.md) */
    cfg->ccd_max_iterations = 100;
    return GOOD_OK;
}

good_status_t good_add_init_checked(good_add_state_t *st, const good_add_config_t *cfg, void *ws, size_t ws_bytes,
                                    size_t state_bytes, uint32_t abi_fp)
{
    int c;
    GOOD_ABI_CHECK(state_bytes, sizeof(good_add_state_t), abi_fp, GOOD_ABI_FP_ADD);
    GOOD_ASSERT_OR_RETURN(st != NULL && cfg != NULL, GOOD_ERR_INVAL);
    (void)memset(st, 0, sizeof *st);
    if (!(cfg->explained_iou > 0.0f && cfg->explained_iou <= 1.0f) || !(cfg->nonground_m > 0.0f) ||
        !(cfg->step_m > 0.0f) || !(cfg->ground_radius_m >= 0.0f) || !(cfg->max_range_m > 0.0f) ||
        !(cfg->dup_shrink > 0.0f && cfg->dup_shrink <= 1.0f) || !(cfg->score_scale >= 0.0f && cfg->score_scale <= 1.0f) ||
        !(cfg->min_height_px >= 0.0f) || !isfinite(cfg->step_m) || !isfinite(cfg->max_range_m) ||
        !isfinite(cfg->ground_radius_m) || !isfinite(cfg->nonground_m) || !isfinite(cfg->min_height_px) ||
        cfg->max_points < 8u || cfg->max_points > 8192u || cfg->n_yaw < 1u || cfg->n_yaw > 64u ||
        cfg->n_steps < 1u || cfg->n_steps > 200u || cfg->mode > GOOD_ADD_NO_SWEEP || cfg->ccd_max_iterations < 1u ||
        !isfinite(cfg->bottom_margin_px) || !(cfg->trunc_quantile >= 0.0f && cfg->trunc_quantile <= 1.0f) ||
        cfg->yaw_points > 90u) {
        return GOOD_ERR_INVAL;
    }
    for (c = 0; c < GOOD_MAX_CLASSES; c++) {
        const float *s = cfg->size_prior[c];
        if (!isfinite(cfg->min_score_2d[c]) || !(s[0] >= 0.0f) || !isfinite(s[0]) ||
            (s[0] > 0.0f && !(s[1] > 0.0f && s[2] > 0.0f && isfinite(s[1]) && isfinite(s[2])))) {
            return GOOD_ERR_INVAL;
        }
    }
    if (ws == NULL || ws_bytes < GOOD_ADD_WORKSPACE_BYTES(cfg->max_points) ||
        ((uintptr_t)ws % sizeof(float)) != 0u) {
        return GOOD_ERR_WORKSPACE;
    }
    st->pts = (float *)ws;
    st->cfg = cfg;
    return GOOD_OK;
}

static float ground_z(const good_ground_state_t *g, const float plane[3], float x, float y)
{
    return g != NULL ? good_ground_z(g, x, y) : good_plane_z(plane, x, y);
}

static float ground_mean(const good_ground_state_t *g, const float plane[3], float x, float y, float r)
{
    return g != NULL ? good_ground_mean_z(g, x, y, r) : good_plane_z(plane, x, y);
}

good_status_t good_add_collect(good_add_state_t *st, const good_add_camera_t *cam, const good_box2d_t *boxes,
                               size_t n_boxes, const float *points, size_t n_points, size_t stride,
                               const good_ground_state_t *ground, const float plane[3])
{
    const good_add_config_t *cfg;
    const float *M;
    float u_lo = INFINITY, u_hi = -INFINITY, v_lo = INFINITY, v_hi = -INFINITY;
    size_t i, j;
    GOOD_ASSERT_OR_RETURN(st != NULL && st->cfg != NULL && cam != NULL && cam->M != NULL && plane != NULL,
                          GOOD_ERR_INVAL);
    GOOD_ASSERT_OR_RETURN((boxes != NULL || n_boxes == 0u) && (points != NULL || n_points == 0u) && stride >= 3u,
                          GOOD_ERR_INVAL);
    if (n_boxes > GOOD_ADD_MAX_CANDIDATES) {
        return GOOD_ERR_CAPACITY;
    }
    cfg = st->cfg;
    M = cam->M;
    st->n_cand = (uint8_t)n_boxes;
    st->n_decimated = 0;
    for (j = 0; j < n_boxes; j++) {
        st->box[j] = boxes[j];
        st->n_pts[j] = 0;
        st->stride[j] = 1;
        st->seen[j] = 0;
        u_lo = boxes[j].u_min < u_lo ? boxes[j].u_min : u_lo;
        u_hi = boxes[j].u_max > u_hi ? boxes[j].u_max : u_hi;
        v_lo = boxes[j].v_min < v_lo ? boxes[j].v_min : v_lo;
        v_hi = boxes[j].v_max > v_hi ? boxes[j].v_max : v_hi;
    }
    if (n_boxes == 0u) {
        return GOOD_OK;
    }
    for (i = 0; i < n_points; i++) {
        const float *p = points + i * stride;
        const float w = M[8] * p[0] + M[9] * p[1] + M[10] * p[2] + M[11];
        float u, v, hgt = NAN;
        if (!(w > cam->w_near_m)) { /* behind the camera, or NaN */
            continue;
        }
        u = (M[0] * p[0] + M[1] * p[1] + M[2] * p[2] + M[3]) / w;
        if (!(u >= u_lo && u <= u_hi)) {
            continue;
        }
        v = (M[4] * p[0] + M[5] * p[1] + M[6] * p[2] + M[7]) / w;
        if (!(v >= v_lo && v <= v_hi)) {
            continue;
        }
        for (j = 0; j < n_boxes; j++) {
            const good_box2d_t *b = &st->box[j];
            float *buf;
            if (!(u >= b->u_min && u <= b->u_max && v >= b->v_min && v <= b->v_max)) {
                continue;
            }
            if (isnan(hgt) != 0) {
                hgt = p[2] - ground_z(ground, plane, p[0], p[1]);
            }
            if (!(hgt > cfg->nonground_m)) {
                continue; /* ground (or NaN) */
            }
            if (st->seen[j]++ % st->stride[j] != 0u) {
                st->n_decimated++;
                continue;
            }
            if (st->n_pts[j] == cfg->max_points) {
                /* full: keep every other point, double the stride (deterministic) */
                float *q = st->pts + j * (size_t)cfg->max_points * 3u;
                uint16_t k;
                for (k = 0; k < cfg->max_points / 2u; k++) {
                    q[3u * k] = q[6u * k];
                    q[3u * k + 1u] = q[6u * k + 1u];
                    q[3u * k + 2u] = q[6u * k + 2u];
                }
                st->n_decimated += (uint32_t)(st->n_pts[j] - cfg->max_points / 2u);
                st->n_pts[j] = (uint16_t)(cfg->max_points / 2u);
                st->stride[j] = (uint16_t)(st->stride[j] * 2u);
                if ((st->seen[j] - 1u) % st->stride[j] != 0u) {
                    st->n_decimated++;
                    continue;
                }
            }
            buf = st->pts + (j * (size_t)cfg->max_points + st->n_pts[j]) * 3u;
            buf[0] = p[0];
            buf[1] = p[1];
            buf[2] = p[2];
            st->n_pts[j]++;
        }
    }
    return GOOD_OK;
}

/* non-ground points of one candidate inside the cuboid at (x, y, z) */
static uint16_t count_inside(const float *pts, uint16_t n, float x, float y, float z, float cy, float sy,
                             float hl, float hw, float hh)
{
    uint16_t i, cnt = 0;
    for (i = 0; i < n; i++) {
        const float dx = pts[3u * i] - x, dy = pts[3u * i + 1u] - y, dz = pts[3u * i + 2u] - z;
        const float a = cy * dx + sy * dy, b = -sy * dx + cy * dy;
        cnt = (uint16_t)(cnt + (fabsf(a) <= hl && fabsf(b) <= hw && fabsf(dz) <= hh));
    }
    return cnt;
}

/* One candidate's cuboid while it is built: the ground hit of its bottom ray, then the placed box. */
typedef struct add_fit {
    double C[3];      /* camera centre (m) */
    float gx;         /* ground hit of the ray through the middle of the bottom edge (m) */
    float gy;
    float rx;         /* horizontal unit direction camera -> hit */
    float ry;
    float hl;         /* half length, width, height of the prior (m) */
    float hw;
    float hh;
    float yaw;        /* fitted yaw (rad) */
    float c_yaw;      /* its cosine and sine */
    float s_yaw;
    float cx;         /* centre (m) */
    float cy;
    float cz;
} add_fit_t;

/* The ray through the middle of b2's bottom edge meets the ground (the plane, then the grid followed for
 * up to 4 steps). GOOD_ERR_RANGE: no ray (singular camera); GOOD_NOTE_REJECTED: at or above the horizon,
 * behind, or farther than max_range_m. */
static good_status_t ground_hit(const good_add_config_t *cfg, const good_add_camera_t *cam, const good_box2d_t *b2,
                                const good_ground_state_t *ground, const float plane[3], add_fit_t *fit)
{
    good_status_t st = GOOD_NOTE_REJECTED;
    double d[3];
    double t;
    float rn;
    int it;
    if (good_pixel_ray(cam->M, 0.5f * (b2->u_min + b2->u_max), b2->v_max, fit->C, d) != GOOD_OK) {
        st = GOOD_ERR_RANGE;
    } else if (d[2] < -1e-9) { /* below the horizon */
        t = ((double)ground_z(NULL, plane, (float)fit->C[0], (float)fit->C[1]) - fit->C[2]) / d[2];
        for (it = 0; it < 4 && ground != NULL && t > 0.0; it++) { /* follow the grid's ground */
            const double zg = (double)good_ground_z(ground, (float)(fit->C[0] + t * d[0]), (float)(fit->C[1] + t * d[1]));
            t = (zg - fit->C[2]) / d[2];
        }
        fit->gx = (float)(fit->C[0] + t * d[0]);
        fit->gy = (float)(fit->C[1] + t * d[1]);
        fit->rx = fit->gx - (float)fit->C[0];
        fit->ry = fit->gy - (float)fit->C[1];
        rn = sqrtf(fit->rx * fit->rx + fit->ry * fit->ry);
        if ((t > 0.0) && (rn > 0.1f && rn <= cfg->max_range_m) && isfinite(fit->gx) && isfinite(fit->gy)) {
            fit->rx /= rn;
            fit->ry /= rn;
            st = GOOD_OK;
        }
    } else {
        /* at or above the horizon */
    }
    return st;
}

/* The q-quantile of the n frustum points' distance from the camera along the horizontal ray (rx, ry), by
 * bisection over the values (no buffer, 32 halvings of the range). */
static float ray_quantile(const float *pts, uint16_t n, const add_fit_t *fit, float q)
{
    float lo = INFINITY, hi = -INFINITY;
    const uint32_t want = (uint32_t)(q * (float)(n - 1u)) + 1u; /* the want-th smallest, 1-based */
    uint16_t i;
    int it;
    for (i = 0; i < n; i++) {
        const float t = (pts[3u * i] - (float)fit->C[0]) * fit->rx + (pts[3u * i + 1u] - (float)fit->C[1]) * fit->ry;
        lo = t < lo ? t : lo;
        hi = t > hi ? t : hi;
    }
    for (it = 0; it < 32 && hi - lo > 1e-3f; it++) {
        const float mid = 0.5f * (lo + hi);
        uint32_t cnt = 0;
        for (i = 0; i < n; i++) {
            const float t =
                (pts[3u * i] - (float)fit->C[0]) * fit->rx + (pts[3u * i + 1u] - (float)fit->C[1]) * fit->ry;
            cnt += (t <= mid) ? 1u : 0u;
        }
        if (cnt >= want) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    return hi;
}

/* The yaw whose cuboid (pushed back along the ray by its half extent, on the ground) projects closest to
 * b2 (IoU) among n_yaw samples over [0, pi); then the cuboid placed at that yaw. Returns the best IoU. */
static float fit_yaw(const good_add_config_t *cfg, const good_add_camera_t *cam, const good_box2d_t *b2,
                     const float prior[3], const good_ground_state_t *ground, const float plane[3], add_fit_t *fit)
{
    float best_iou = -1.0f;
    float best_yaw = 0.0f;
    uint16_t k;
    for (k = 0; k < cfg->n_yaw; k++) {
        const float yaw = (float)k * GOOD_PI_F / (float)cfg->n_yaw;
        const float rel = yaw - atan2f(fit->ry, fit->rx);
        const float push = fit->hl * fabsf(cosf(rel)) + fit->hw * fabsf(sinf(rel));
        good_box3d_t c;
        good_box2d_t r;
        uint32_t fl = 0;
        float iou = 0.0f;
        c.center[0] = fit->gx + push * fit->rx;
        c.center[1] = fit->gy + push * fit->ry;
        c.center[2] = ground_z(ground, plane, c.center[0], c.center[1]) + fit->hh;
        c.size_m[0] = prior[0];
        c.size_m[1] = prior[1];
        c.size_m[2] = prior[2];
        c.yaw = yaw;
        c.score = 0.0f;
        c.class_id = b2->class_id;
        if (good_project_box3d(cam->M, cam->w_near_m, &c, cam->width_px, cam->height_px, &r, &fl) >= 0 &&
            (fl & GOOD_PROJ_IN_IMAGE) != 0u && good_iou_2d(&r, b2, &iou) >= 0 && iou > best_iou) {
            best_iou = iou;
            best_yaw = yaw;
        }
    }
    {
        const float rel = best_yaw - atan2f(fit->ry, fit->rx);
        const float push = fit->hl * fabsf(cosf(rel)) + fit->hw * fabsf(sinf(rel));
        fit->cx = fit->gx + push * fit->rx;
        fit->cy = fit->gy + push * fit->ry;
        fit->cz = ground_z(ground, plane, fit->cx, fit->cy) + fit->hh;
    }
    fit->yaw = best_yaw;
    fit->c_yaw = cosf(best_yaw);
    fit->s_yaw = sinf(best_yaw);
    return best_iou;
}

/* The centre height of the cuboid at step (x, y) of the sweep: on the ground there (reseat_z), or the
 * initial cuboid's (the paper's Algorithm 1 moves the box along the ray and keeps its z). */
static float step_z(const good_add_config_t *cfg, const good_ground_state_t *ground, const float plane[3],
                    const add_fit_t *fit, float x, float y)
{
    return cfg->reseat_z ? ground_z(ground, plane, x, y) + fit->hh : fit->cz;
}

/* The depth sweep along the ray over the n frustum points pts (Algorithm 1, or both ways); moves the
 * cuboid to the best depth, on the mean ground there. GOOD_ADD_NO_SWEEP: counts only. */
static void sweep(const good_add_config_t *cfg, const float *pts, uint16_t n, const good_ground_state_t *ground,
                  const float plane[3], add_fit_t *fit, good_add_info_t *info)
{
    const int N = (int)cfg->n_steps;
    int i, best_i = 0;
    uint16_t best = count_inside(pts, n, fit->cx, fit->cy, fit->cz, fit->c_yaw, fit->s_yaw, fit->hl, fit->hw, fit->hh);
    const uint16_t c0 = best;
    bool moved = false;
    if (cfg->mode == GOOD_ADD_NO_SWEEP) {
        /* the initial cuboid */
    } else if (cfg->mode == GOOD_ADD_PAPER) {
        uint16_t prev = c0;
        for (i = 1; i <= N; i++) {
            const float x = fit->cx + (float)i * cfg->step_m * fit->rx, y = fit->cy + (float)i * cfg->step_m * fit->ry;
            const uint16_t ci = count_inside(pts, n, x, y, step_z(cfg, ground, plane, fit, x, y), fit->c_yaw,
                                             fit->s_yaw, fit->hl, fit->hw, fit->hh);
            if (ci < prev) { /* the first drop: one step back */
                best_i = i - 1;
                best = prev;
                moved = true;
                break;
            }
            prev = ci;
        }
    } else {
        for (i = -N; i <= N; i++) {
            const float x = fit->cx + (float)i * cfg->step_m * fit->rx, y = fit->cy + (float)i * cfg->step_m * fit->ry;
            uint16_t ci;
            if (i == 0 || info->depth0_m + (float)i * cfg->step_m < 0.5f) {
                continue;
            }
            ci = count_inside(pts, n, x, y, step_z(cfg, ground, plane, fit, x, y), fit->c_yaw, fit->s_yaw, fit->hl,
                              fit->hw, fit->hh);
            if (ci > best || (ci == best && ci > 0u && i > best_i)) {
                /* ties: the farthest, as Algorithm 1 walks to the end of a plateau
                 * (the LiDAR sees the near faces) */
                best = ci;
                best_i = i;
            }
        }
        moved = best > 0u;
    }
    if (moved) {
        fit->cx += (float)best_i * cfg->step_m * fit->rx;
        fit->cy += (float)best_i * cfg->step_m * fit->ry;
        fit->cz = ground_mean(ground, plane, fit->cx, fit->cy, cfg->ground_radius_m) + fit->hh;
        info->swept = true;
        info->depth_m = info->depth0_m + (float)best_i * cfg->step_m;
    }
    info->best_count = best;
}

/* The L-shape closeness of the bird's-eye points (a, b) (metres, centred) on axes at angle th: each point's
 * distance to the nearer of the two edges of its axis' extent, the nearer axis; sum of 1 / max(d, 5 cm). */
static float closeness(const float *pts, uint16_t n, const add_fit_t *fit, float r2, float th)
{
    const float c = cosf(th), s = sinf(th);
    float a_lo = INFINITY, a_hi = -INFINITY, b_lo = INFINITY, b_hi = -INFINITY, score = 0.0f;
    uint16_t i;
    for (i = 0; i < n; i++) {
        const float dx = pts[3u * i] - fit->cx, dy = pts[3u * i + 1u] - fit->cy;
        if (dx * dx + dy * dy <= r2) {
            const float a = c * dx + s * dy, b = -s * dx + c * dy;
            a_lo = a < a_lo ? a : a_lo;
            a_hi = a > a_hi ? a : a_hi;
            b_lo = b < b_lo ? b : b_lo;
            b_hi = b > b_hi ? b : b_hi;
        }
    }
    for (i = 0; i < n; i++) {
        const float dx = pts[3u * i] - fit->cx, dy = pts[3u * i + 1u] - fit->cy;
        if (dx * dx + dy * dy <= r2) {
            const float a = c * dx + s * dy, b = -s * dx + c * dy;
            const float da = fminf(a_hi - a, a - a_lo), db = fminf(b_hi - b, b - b_lo);
            score += 1.0f / fmaxf(fminf(da, db), 0.05f);
        }
    }
    return score;
}

/* The yaw of the L-shape that fits the points within the cuboid's circumcircle (x 1.2) best; keeps fit->yaw
 * with fewer than 10 such points. */
static void fit_yaw_points(const good_add_config_t *cfg, const float *pts, uint16_t n, add_fit_t *fit,
                           good_add_info_t *info)
{
    const float r = 1.2f * sqrtf(fit->hl * fit->hl + fit->hw * fit->hw);
    const float r2 = r * r;
    float best = -1.0f, best_th = 0.0f, d;
    uint16_t i, m = 0;
    for (i = 0; i < n; i++) {
        const float dx = pts[3u * i] - fit->cx, dy = pts[3u * i + 1u] - fit->cy;
        m = (uint16_t)(m + (dx * dx + dy * dy <= r2));
    }
    if (m < 10u) {
        return;
    }
    for (i = 0; i < cfg->yaw_points; i++) {
        const float th = (float)i * (0.5f * GOOD_PI_F) / (float)cfg->yaw_points;
        const float sc = closeness(pts, n, fit, r2, th);
        if (sc > best) {
            best = sc;
            best_th = th;
        }
    }
    /* th or th + 90 degrees: the one whose cuboid holds more of the points; on a tie the one nearer the 2D
     * fit's yaw (modulo 180 degrees: neither can tell front from back) */
    {
        const float th2 = best_th + 0.5f * GOOD_PI_F;
        const uint16_t n1 = count_inside(pts, n, fit->cx, fit->cy, fit->cz, cosf(best_th), sinf(best_th), fit->hl,
                                         fit->hw, fit->hh);
        const uint16_t n2 =
            count_inside(pts, n, fit->cx, fit->cy, fit->cz, cosf(th2), sinf(th2), fit->hl, fit->hw, fit->hh);
        d = fabsf(good_wrap_pi(2.0f * (best_th - fit->yaw))) > 0.5f * GOOD_PI_F ? 0.5f * GOOD_PI_F : 0.0f;
        d = n1 > n2 ? 0.0f : (n2 > n1 ? 0.5f * GOOD_PI_F : d);
    }
    fit->yaw = best_th + d;
    fit->c_yaw = cosf(fit->yaw);
    fit->s_yaw = sinf(fit->yaw);
    info->yaw_from_points = true;
}

good_status_t good_add_build(const good_add_state_t *st, size_t j, const good_add_camera_t *cam,
                             const good_ground_state_t *ground, const float plane[3], good_box3d_t *box,
                             good_add_info_t *info)
{
    const good_add_config_t *cfg;
    const good_box2d_t *b2;
    const float *prior;
    add_fit_t fit;
    good_status_t rs;
    float best_iou;
    uint16_t n;
    const float *pts;
    GOOD_ASSERT_OR_RETURN(st != NULL && st->cfg != NULL && cam != NULL && box != NULL && info != NULL &&
                              plane != NULL && j < st->n_cand,
                          GOOD_ERR_INVAL);
    cfg = st->cfg;
    (void)memset(info, 0, sizeof *info);
    b2 = &st->box[j];
    info->outcome = GOOD_ADD_INVALID;
    if (b2->class_id < 0 || b2->class_id >= GOOD_MAX_CLASSES) {
        return GOOD_ERR_RANGE;
    }
    prior = cfg->size_prior[b2->class_id];
    if (!(prior[0] > 0.0f) || !(b2->u_max > b2->u_min && b2->v_max > b2->v_min)) {
        return GOOD_ERR_RANGE;
    }
    rs = ground_hit(cfg, cam, b2, ground, plane, &fit); /* the bottom ray meets the ground */
    if (rs == GOOD_ERR_RANGE) {
        return rs;
    }
    info->outcome = GOOD_ADD_HORIZON;
    if (rs != GOOD_OK) {
        return rs;
    }
    n = st->n_pts[j];
    pts = &st->pts[j * (size_t)cfg->max_points * 3u]; /* this candidate's frustum points */
    if (cfg->bottom_margin_px >= 0.0f && b2->v_max >= cam->height_px - cfg->bottom_margin_px &&
        n >= cfg->min_points && n > 0u) {
        /* the bottom edge is cut by the image: the ray through it meets the road where the image ends, not
         * where the object stands; its near side from the frustum points instead (same direction) */
        const float q = ray_quantile(pts, n, &fit, cfg->trunc_quantile);
        if (q > 0.1f && q <= cfg->max_range_m) {
            fit.gx = (float)fit.C[0] + q * fit.rx;
            fit.gy = (float)fit.C[1] + q * fit.ry;
            info->trunc_points = true;
        }
    }
    /* yaw that fits the box best; the cuboid's near side touches the ground hit */
    fit.hl = 0.5f * prior[0];
    fit.hw = 0.5f * prior[1];
    fit.hh = 0.5f * prior[2];
    best_iou = fit_yaw(cfg, cam, b2, prior, ground, plane, &fit);
    info->fit_iou = best_iou > 0.0f ? best_iou : 0.0f;
    info->depth0_m = info->depth_m = sqrtf((fit.cx - (float)fit.C[0]) * (fit.cx - (float)fit.C[0]) +
                                           (fit.cy - (float)fit.C[1]) * (fit.cy - (float)fit.C[1]));
    info->n_points = n;
    box->size_m[0] = prior[0];
    box->size_m[1] = prior[1];
    box->size_m[2] = prior[2];
    box->yaw = good_wrap_pi(fit.yaw);
    box->score = b2->score;
    box->class_id = b2->class_id;
    if (n < cfg->min_points || n == 0u) {
        box->center[0] = fit.cx;
        box->center[1] = fit.cy;
        box->center[2] = fit.cz;
        info->outcome = cfg->camera_only ? GOOD_ADD_OK : GOOD_ADD_NO_POINTS;
        return cfg->camera_only ? GOOD_OK : GOOD_NOTE_REJECTED;
    }
    sweep(cfg, pts, n, ground, plane, &fit, info); /* Algorithm 1 */
    /* the yaw from the points where the sweep put the cuboid (measured better than before the sweep, or
     * before and after: docs/stages/add.md) */
    if (cfg->yaw_points > 0u && prior[0] > 1.2f * prior[1]) {
        fit_yaw_points(cfg, pts, n, &fit, info);
        box->yaw = good_wrap_pi(fit.yaw);
    }
    box->center[0] = fit.cx;
    box->center[1] = fit.cy;
    box->center[2] = fit.cz;
    info->outcome = GOOD_ADD_OK;
    return GOOD_OK;
}

/* ---- libccd: box support and centre (GJK intersection test) ---- */
typedef struct ccd_box {
    ccd_real_t c[3], h[3], cy, sy;
} ccd_box_t;

static void box_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    const ccd_box_t *b = (const ccd_box_t *)obj;
    const ccd_real_t dx = ccdVec3X(dir), dy = ccdVec3Y(dir), dz = ccdVec3Z(dir);
    const ccd_real_t a = b->cy * dx + b->sy * dy, e = -b->sy * dx + b->cy * dy; /* box frame */
    const ccd_real_t la = a >= 0 ? b->h[0] : -b->h[0], le = e >= 0 ? b->h[1] : -b->h[1];
    const ccd_real_t lz = dz >= 0 ? b->h[2] : -b->h[2];
    ccdVec3Set(out, b->c[0] + b->cy * la - b->sy * le, b->c[1] + b->sy * la + b->cy * le, b->c[2] + lz);
}

static void box_center(const void *obj, ccd_vec3_t *out)
{
    const ccd_box_t *b = (const ccd_box_t *)obj;
    ccdVec3Set(out, b->c[0], b->c[1], b->c[2]);
}

static void to_ccd(const good_box3d_t *g, const float origin[3], float shrink, ccd_box_t *b)
{
    int i;
    for (i = 0; i < 3; i++) {
        b->c[i] = (ccd_real_t)g->center[i] - (ccd_real_t)origin[i]; /* relative: well-scaled numbers */
        b->h[i] = 0.5 * (ccd_real_t)g->size_m[i] * (ccd_real_t)shrink;
    }
    b->cy = cos((double)g->yaw);
    b->sy = sin((double)g->yaw);
}

bool good_add_overlap(const good_box3d_t *a, const good_box3d_t *b, float shrink, uint16_t max_iterations)
{
    ccd_t ccd;
    ccd_box_t ba, bb;
    float dx, dy, ra, rb;
    if (a == NULL || b == NULL) {
        return false;
    }
    /* bounding circles first: most pairs are far apart */
    dx = a->center[0] - b->center[0];
    dy = a->center[1] - b->center[1];
    ra = 0.5f * shrink * sqrtf(a->size_m[0] * a->size_m[0] + a->size_m[1] * a->size_m[1]);
    rb = 0.5f * shrink * sqrtf(b->size_m[0] * b->size_m[0] + b->size_m[1] * b->size_m[1]);
    if (!(dx * dx + dy * dy <= (ra + rb) * (ra + rb))) {
        return false;
    }
    to_ccd(a, a->center, shrink, &ba);
    to_ccd(b, a->center, shrink, &bb);
    CCD_INIT(&ccd);
    ccd.support1 = box_support;
    ccd.support2 = box_support;
    ccd.center1 = box_center;
    ccd.center2 = box_center;
    ccd.max_iterations = max_iterations;
    /* GJK, not MPR: libccd 2.1's MPR portal loops have no iteration bound
     * (max_iterations is read by GJK only), and ccdMPRIntersect never
     * returned on a garbage frame of test_fuser; GJK stops after
     * max_iterations. Both allocate nothing. */
    return ccdGJKIntersect(&ba, &bb, &ccd) != 0;
}
