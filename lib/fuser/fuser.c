/* SPDX-License-Identifier: MIT */
/*
 * good_fuser: one frame through validate -> match -> refine / keep-or-delete -> add.
 * This file: config, calibration checks, init and workspace, and good_fuser_step as the list of its
 * phases; ingest.c (validation, capacity), associate.c (3D-2D matching per camera), refined.c (matched
 * objects), kod.c (keep-or-delete), add_stage.c (cuboids for unmatched 2D boxes).
 */
#include <math.h>
#include <string.h>

#include "good/good_geometry.h"
#include "good_core_internal.h"
#include "fuser_internal.h"

good_status_t good_fuser_config_default_checked(good_fuser_config_t *cfg, size_t config_bytes, uint32_t abi_fp)
{
    int c;
    GOOD_ABI_CHECK(config_bytes, sizeof(good_fuser_config_t), abi_fp, GOOD_ABI_FP_FUSER);
    if (cfg == NULL) {
        return GOOD_ERR_INVAL;
    }
    (void)memset(cfg, 0, sizeof *cfg);
    good_match_config_default(&cfg->match);
    good_refine_config_default(&cfg->refine);
    /* Chosen by the leave-one-sequence-out folds with PointRCNN + RRC (crossval.py --family joint-refine,
     * 10 of 11 folds, stability rule; docs/EVALUATION.md): the match gate at IoU 0.3 (the stage's default
     * is 0.1). Refine's 50 evaluations stay: 20 won by the per-sequence mean alone, on one sequence. */
    cfg->match.gate_iou = 0.3f;
    /* refine keeps the paper's ground weight (2.0) against the ground grid;
     * against the flat plane (frames without points) the same term cost 3D
     * AP on the KITTI dev sequences (Car moderate 87.29 -> 80.71, docs/stages/refine.md, and 88.5 ->
     * 72.6 on 0001 frames 0-30, docs/stages/add.md), so by default a frame
     * without a grid has no ground term (refine_on_plane). */
    cfg->refine_on_plane = false;
    /* The refine gates (docs/stages/refine.md): the paper refines every matched box (min 0, max 1, border -1).
     * A 2D box cut by the image border moved refined boxes away from the object (PointRCNN: 461 of 1199 such
     * boxes worse in 3D IoU, 241 better); skipping those is what the leave-one-sequence-out folds chose
     * (10 of 11) for PointRCNN + RRC (docs/EVALUATION.md). */
    cfg->refine_gate_iou2d_min = 0.0f;
    cfg->refine_gate_iou2d_max = 1.0f;
    cfg->refine_gate_border_px = 2.0f;
    cfg->enable_match = true;
    cfg->enable_refine = true;
    cfg->enable_kod = true;
    cfg->enable_add = true;
    cfg->enable_ground = true;
    good_ground_config_default(&cfg->ground);
    /* the grid where the cameras look: the same outputs as the whole grid on every development frame with
     * a scan, 15 % fewer grid instructions on a 360-degree scan seen by KITTI's front camera
     * (docs/stages/ground.md) */
    cfg->ground_view_margin_m = 4.0f;
    good_add_config_default(&cfg->add);
    cfg->max_points = 150000u; /* a 64-beam scan is about 120k */
    for (c = 0; c < GOOD_MAX_CLASSES; c++) {
        cfg->kod_threshold[c] = 0.0f;
    }
    /* chosen on the KITTI dev sequences with PointRCNN + RRC (docs/EVALUATION.md) */
    cfg->kod_threshold[GOOD_CLASS_CAR] = 0.99f;
    cfg->kod_threshold[GOOD_CLASS_PEDESTRIAN] = 0.95f;
    cfg->kod_min_height_px = 25.0f; /* KITTI moderate: the 2D detector may miss what is smaller */
    cfg->kod_max_occlusion = 1.0f;
    /* PointRCNN-like raw scores (about -1..16): logistic around 0 */
    cfg->score3d.kind = GOOD_SCORE_LOGISTIC;
    cfg->score3d.offset = 0.0f;
    cfg->score3d.scale = 1.0f;
    cfg->score2d.kind = GOOD_SCORE_LINEAR;
    cfg->score2d.offset = 0.0f;
    cfg->score2d.scale = 1.0f;
    cfg->score_fuse = GOOD_FUSE_BOOST;
    cfg->score_boost = 0.9f; /* chosen with the gates by the folds (0.75 before: Car 90.48 -> 90.70 in-sample) */
    /* KITTI: the Velodyne is 1.73 m above the road; the same plane as ground.plane (good_fuser_init checks) */
    cfg->ground_plane[0] = cfg->ground.plane[0];
    cfg->ground_plane[1] = cfg->ground.plane[1];
    cfg->ground_plane[2] = cfg->ground.plane[2];
    cfg->w_near_m = 0.1f;
    cfg->image_margin_px = 0.0f;
    cfg->max_boxes_3d = GOOD_MAX_BOXES_3D;
    cfg->max_boxes_2d = GOOD_MAX_BOXES_2D;
    cfg->max_refine = 12; /* bounds the worst frame; no AP change on the dev sequences (docs/EVALUATION.md) */
    return GOOD_OK;
}

void good_camera_matrix(const good_camera_t *cam, float M[12])
{
    int r, c;
    const float *R = cam->T_cam_lidar.R, *t = cam->T_cam_lidar.t;
    for (r = 0; r < 3; r++) {
        const float *p = &cam->P[4 * r];
        for (c = 0; c < 3; c++) {
            M[4 * r + c] = p[0] * R[c] + p[1] * R[3 + c] + p[2] * R[6 + c];
        }
        M[4 * r + 3] = p[0] * t[0] + p[1] * t[1] + p[2] * t[2] + p[3];
    }
}

bool good_fuser_stats_consistent(const good_fuser_stats_t *s)
{
    bool ok = false;
    if (s != NULL) {
        const uint32_t out3 = s->n_refined + s->n_matched_unrefined + s->n_refine_skipped + s->n_kept;
        const bool in3 = (s->n_in_3d == ((s->drop_3d_invalid + s->drop_3d_class + s->drop_3d_capacity) +
                                         (out3 + s->n_deleted + s->drop_3d_output)));
        const bool in2 = (s->n_in_2d == ((s->drop_2d_invalid + s->drop_2d_class + s->drop_2d_capacity) +
                                         (s->drop_2d_camera + s->drop_2d_outside) +
                                         (s->n_matched_2d + s->n_unmatched_2d)));
        const bool add = (s->n_unmatched_2d == ((s->n_added + s->add_off + s->add_ineligible + s->add_explained) +
                                                (s->add_horizon + s->add_no_points + s->add_duplicate +
                                                 s->add_capacity)));
        ok = in3 && in2 && add && (s->n_out == (out3 + s->n_added)) && (s->n_refine_gated <= s->n_refined);
    }
    return ok;
}

float good_score_normalise(const good_score_map_t *m, float raw)
{
    float z;
    if (!isfinite(raw)) {
        return 0.0f;
    }
    z = (raw - m->offset) / m->scale;
    if (m->kind == GOOD_SCORE_LOGISTIC) {
        return 1.0f / (1.0f + expf(-z));
    }
    return z < 0.0f ? 0.0f : z > 1.0f ? 1.0f : z;
}

static bool score_map_ok(const good_score_map_t *m)
{
    return (m->kind == GOOD_SCORE_LINEAR || m->kind == GOOD_SCORE_LOGISTIC) && m->scale > 0.0f &&
           isfinite(m->scale) && isfinite(m->offset);
}

static bool camera_ok(const good_camera_t *c)
{
    int i;
    float det;
    const float *P = c->P;
    for (i = 0; i < 12; i++) {
        if (!isfinite(c->P[i])) {
            return false;
        }
    }
    for (i = 0; i < 9; i++) {
        if (!isfinite(c->T_cam_lidar.R[i])) {
            return false;
        }
    }
    for (i = 0; i < 3; i++) {
        if (!isfinite(c->T_cam_lidar.t[i])) {
            return false;
        }
    }
    /* the left 3x3 of P must be invertible (a singular intrinsic matrix is rejected) */
    det = P[0] * (P[5] * P[10] - P[6] * P[9]) - P[1] * (P[4] * P[10] - P[6] * P[8]) +
          P[2] * (P[4] * P[9] - P[5] * P[8]);
    if (!(fabsf(det) > 1e-6f && c->width_px > 0.0f && c->height_px > 0.0f && isfinite(c->width_px) &&
          isfinite(c->height_px))) {
        return false;
    }
    /* T_cam_lidar's R must be a rotation: R R^T = I within 1e-3, det R > 0 (a scaled or mirrored matrix is a
     * broken calibration, not a pose) */
    {
        const float *R = c->T_cam_lidar.R;
        int r, k;
        for (r = 0; r < 3; r++) {
            for (k = 0; k < 3; k++) {
                const float d = R[3 * r] * R[3 * k] + R[3 * r + 1] * R[3 * k + 1] + R[3 * r + 2] * R[3 * k + 2];
                if (!(fabsf(d - (r == k ? 1.0f : 0.0f)) <= 1e-3f)) {
                    return false;
                }
            }
        }
        return R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                   R[2] * (R[3] * R[7] - R[4] * R[6]) >
               0.0f;
    }
}

/* The same three coefficients (finite ones: init checks ground_plane first). */
static bool same_plane(const float a[3], const float b[3])
{
    int i;
    bool same = true;
    for (i = 0; i < 3; i++) {
        same = same && !(a[i] < b[i]) && !(a[i] > b[i]);
    }
    return same;
}

/* The refine gates' ranges (good_fuser.h). */
static bool refine_gates_ok(const good_fuser_config_t *cfg)
{
    const bool lo = (cfg->refine_gate_iou2d_min >= 0.0f) && (cfg->refine_gate_iou2d_min <= 1.0f);
    const bool hi = (cfg->refine_gate_iou2d_max > 0.0f) && (cfg->refine_gate_iou2d_max <= 1.0f);
    return lo && hi && (isfinite(cfg->refine_gate_border_px) != 0);
}

good_status_t good_fuser_init_checked(good_fuser_t *f, const good_fuser_config_t *cfg, const good_calib_t *calib,
                                      size_t state_bytes, uint32_t abi_fp)
{
    good_status_t st;
    uint8_t c;
    int k;
    GOOD_ABI_CHECK(state_bytes, sizeof(good_fuser_t), abi_fp, GOOD_ABI_FP_FUSER);
    GOOD_ASSERT_OR_RETURN(f != NULL && cfg != NULL && calib != NULL, GOOD_ERR_INVAL);
    (void)memset(f, 0, sizeof *f);
    if (calib->n_cameras > GOOD_MAX_CAMERAS || cfg->max_boxes_3d > GOOD_MAX_BOXES_3D ||
        cfg->max_boxes_2d > GOOD_MAX_BOXES_2D || cfg->max_boxes_3d == 0u || cfg->max_boxes_2d == 0u ||
        cfg->max_refine > GOOD_MAX_BOXES_3D) {
        return GOOD_ERR_CAPACITY;
    }
    if (!score_map_ok(&cfg->score3d) || !score_map_ok(&cfg->score2d) || cfg->score_fuse > GOOD_FUSE_BOOST ||
        cfg->multicam > (uint8_t)GOOD_MULTICAM_BOTH ||
        !(cfg->score_boost >= 0.0f && cfg->score_boost <= 1.0f) || !(cfg->w_near_m > 0.0f) ||
        !isfinite(cfg->w_near_m) || !isfinite(cfg->image_margin_px) || !isfinite(cfg->ground_plane[0]) ||
        !isfinite(cfg->ground_plane[1]) || !isfinite(cfg->ground_plane[2]) || !(cfg->kod_min_height_px >= 0.0f) ||
        !isfinite(cfg->kod_min_height_px) || !(cfg->kod_max_occlusion >= 0.0f && cfg->kod_max_occlusion <= 1.0f) ||
        cfg->max_points == 0u || !refine_gates_ok(cfg) || !isfinite(cfg->ground_view_margin_m)) {
        return GOOD_ERR_INVAL;
    }
    if (!same_plane(cfg->ground_plane, cfg->ground.plane)) {
        return GOOD_ERR_INVAL; /* two copies of one plane: ground.plane is the one used */
    }
    for (k = 0; k < GOOD_MAX_CLASSES; k++) {
        if (!isfinite(cfg->kod_threshold[k])) {
            return GOOD_ERR_INVAL;
        }
    }
    for (c = 0; c < calib->n_cameras; c++) {
        if (!camera_ok(&calib->cam[c])) {
            return GOOD_ERR_RANGE;
        }
    }
    if ((st = good_match_init(&f->match, &cfg->match)) < 0) {
        return st;
    }
    if ((st = good_refine_init(&f->refine, &cfg->refine)) < 0) {
        return st;
    }
    f->calib = *calib;
    for (c = 0; c < calib->n_cameras; c++) {
        good_camera_matrix(&calib->cam[c], f->M[c]);
    }
    f->cfg = cfg;
    return GOOD_OK;
}

/* Grows the rectangle r (x0, x1, y0, y1) to hold camera c's view on the ground: the camera centre and, far
 * along each image corner's ray, a point beyond the grid. The view is the cone of those rays; seen from
 * above it is a wedge from the centre, inside the triangle of the centre and the far points of its two
 * extreme rays whenever it is narrower than 180 degrees (every corner's horizontal direction within 87
 * degrees of their mean). False: not bounded that way (a ray near the vertical, a view as wide as 180
 * degrees, a singular camera). */
static bool grow_by_view(const good_camera_t *cam, const float M[12], double r[4])
{
    const float u[4] = {0.0f, cam->width_px, 0.0f, cam->width_px};
    const float v[4] = {0.0f, 0.0f, cam->height_px, cam->height_px};
    /* the triangle holds the wedge out to far_m x cos(87 deg) = 5e5 m from the centre: beyond any grid (the
     * conf keys bound its area to +-1e4 m) */
    const double far_m = 1e7;
    double C[3];
    double d[3];
    double h[4][2];
    double w[2] = {0.0, 0.0};
    double wn;
    bool ok = true;
    int k;
    for (k = 0; ok && (k < 4); k++) {
        double hn;
        ok = good_pixel_ray(M, u[k], v[k], C, d) == GOOD_OK;
        hn = ok ? sqrt((d[0] * d[0]) + (d[1] * d[1])) : 0.0;
        /* steeper than 78 degrees, or not finite: not a wedge on the ground */
        ok = ok && (hn > (0.2 * sqrt((hn * hn) + (d[2] * d[2]))));
        if (ok) {
            h[k][0] = d[0] / hn;
            h[k][1] = d[1] / hn;
            w[0] += h[k][0];
            w[1] += h[k][1];
        }
    }
    wn = sqrt((w[0] * w[0]) + (w[1] * w[1]));
    ok = ok && (wn > 0.0);
    for (k = 0; ok && (k < 4); k++) {
        ok = ((h[k][0] * w[0]) + (h[k][1] * w[1])) > (0.05 * wn);
    }
    for (k = -1; ok && (k < 4); k++) {
        const double px = (k < 0) ? C[0] : (C[0] + (far_m * h[k][0]));
        const double py = (k < 0) ? C[1] : (C[1] + (far_m * h[k][1]));
        r[0] = (px < r[0]) ? px : r[0];
        r[1] = (px > r[1]) ? px : r[1];
        r[2] = (py < r[2]) ? py : r[2];
        r[3] = (py > r[3]) ? py : r[3];
    }
    return ok;
}

/* The grid's area: the cameras' view grown by ground_view_margin_m and by the grid's reach (good_ground.h).
 * Called right after good_ground_init, which takes the whole grid: that stays where the margin is < 0, there
 * is no camera, a view is not bounded, or good_ground_set_area refuses the rectangle (it then changes nothing). */
static void ground_view_area(good_fuser_t *f)
{
    const good_fuser_config_t *cfg = f->cfg;
    const good_ground_config_t *g = &cfg->ground;
    double r[4] = {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
    double grow;
    uint8_t c;
    bool bounded = (cfg->ground_view_margin_m >= 0.0f) && (f->calib.n_cameras > 0u);
    for (c = 0; bounded && (c < f->calib.n_cameras); c++) {
        bounded = grow_by_view(&f->calib.cam[c], f->M[c], r);
    }
    grow = (double)cfg->ground_view_margin_m +
           (((double)g->fill_passes + (double)g->clear_radius_cells + 1.0) * (double)g->cell_m);
    if (bounded) {
        (void)good_ground_set_area(&f->ground, (float)fmax(r[0] - grow, (double)g->x_min),
                                   (float)fmin(r[1] + grow, (double)g->x_max),
                                   (float)fmax(r[2] - grow, (double)g->y_min),
                                   (float)fmin(r[3] + grow, (double)g->y_max));
    }
}

/* the ground cells first, then the add buffers, each float-aligned */
static size_t ground_bytes(const good_fuser_config_t *cfg)
{
    const size_t b = good_ground_workspace_bytes(&cfg->ground);
    return (b + 15u) & ~(size_t)15u;
}

size_t good_fuser_workspace_bytes(const good_fuser_config_t *cfg)
{
    size_t g;
    if (cfg == NULL || (g = ground_bytes(cfg)) == 0u) {
        return 0;
    }
    return g + GOOD_ADD_WORKSPACE_BYTES(cfg->add.max_points);
}

good_status_t good_fuser_set_workspace(good_fuser_t *f, void *ws, size_t bytes)
{
    good_status_t st;
    size_t g, need;
    GOOD_ASSERT_OR_RETURN(f != NULL && f->cfg != NULL, GOOD_ERR_INVAL);
    f->have_ws = false;
    need = good_fuser_workspace_bytes(f->cfg);
    if (need == 0u) {
        return GOOD_ERR_INVAL;
    }
    if (ws == NULL || bytes < need || ((uintptr_t)ws % sizeof(float)) != 0u) {
        return GOOD_ERR_WORKSPACE;
    }
    g = ground_bytes(f->cfg);
    if ((st = good_ground_init(&f->ground, &f->cfg->ground, ws, g)) < 0) {
        return st;
    }
    ground_view_area(f);
    if ((st = good_add_init(&f->add, &f->cfg->add, (unsigned char *)ws + g, bytes - g)) < 0) {
        return st;
    }
    f->have_ws = true;
    return GOOD_OK;
}

void good_fuser_deinit(good_fuser_t *f)
{
    if (f == NULL) {
        return;
    }
    good_refine_deinit(&f->refine);
    f->cfg = NULL;
}

static int64_t now(const good_fuser_config_t *cfg)
{
    return cfg->clock_us != NULL ? cfg->clock_us(cfg->clock_ctx) : 0;
}

/* The frame's points (subsampled to max_points) and, with a workspace, the ground grid built from them
 * (NULL: no grid this frame, the plane). */
static const good_ground_state_t *ground_phase(good_fuser_t *f, const good_frame_t *in, size_t *n_pts,
                                               size_t *pt_stride, good_fuser_stats_t *s)
{
    const good_fuser_config_t *cfg = f->cfg;
    const good_ground_state_t *ground = NULL;
    *n_pts = good_fuser_ingest_points(cfg, in, pt_stride, s);
    if (f->have_ws && cfg->enable_ground && *n_pts > 0u &&
        good_ground_step(&f->ground, in->points, *n_pts, *pt_stride) >= 0) {
        ground = &f->ground;
        s->points_rejected = f->ground.n_points_rejected;
    }
    return ground;
}

good_status_t good_fuser_step(good_fuser_t *f, const good_frame_t *in, good_object_t *out, size_t out_cap,
                              size_t *n_out, good_fuser_stats_t *stats)
{
    good_fuser_stats_t s;
    const good_fuser_config_t *cfg;
    const good_ground_state_t *ground;
    size_t n3;
    size_t k;
    size_t n_pts;
    size_t pt_stride;
    int64_t t0;
    int64_t t1;
    int64_t t_start;
    bool truncated;
    GOOD_ASSERT_OR_RETURN(n_out != NULL, GOOD_ERR_INVAL);
    *n_out = 0;
    GOOD_ASSERT_OR_RETURN(f != NULL && f->cfg != NULL && in != NULL, GOOD_ERR_INVAL);
    GOOD_ASSERT_OR_RETURN((in->boxes3d != NULL || in->n_boxes3d == 0u) && (out != NULL || out_cap == 0u),
                          GOOD_ERR_INVAL);
    cfg = f->cfg;
    (void)memset(&s, 0, sizeof s);
    t_start = now(cfg);
    t0 = t_start;
    s.n_in_3d = (uint32_t)in->n_boxes3d;
    s.n_points_in = (uint32_t)(in->n_points > UINT32_MAX ? UINT32_MAX : in->n_points);

    ground = ground_phase(f, in, &n_pts, &pt_stride, &s);          /* points, ground grid */
    t1 = now(cfg);
    s.t_ground_us = t1 - t0;
    t0 = t1;
    n3 = good_fuser_ingest_3d(f, in, &s);                          /* ingest.c */
    good_fuser_match(f, in, n3, &s);                               /* associate.c, per camera */
    t1 = now(cfg);
    s.t_match_us = t1 - t0;
    k = good_fuser_refine(f, n3, ground, out, out_cap, &s);        /* refined.c: matched objects first */
    t0 = now(cfg);
    s.t_refine_us = t0 - t1;
    k = good_fuser_kod(f, in, n3, out, out_cap, k, &s);            /* kod.c: unmatched, keep or delete */
    good_fuser_count_2d(f, n3, &s);                                /* associate.c: the unmatched 2D boxes */
    t1 = now(cfg);
    k = good_fuser_add(f, in, ground, n_pts, pt_stride, out, out_cap, k, &s); /* add_stage.c */
    s.t_add_us = now(cfg) - t1;

    *n_out = k;
    s.n_out = (uint32_t)k;
    s.t_total_us = now(cfg) - t_start;
    truncated = s.drop_3d_capacity > 0u || s.drop_2d_capacity > 0u || s.drop_3d_output > 0u ||
                s.add_capacity > 0u || s.points_subsampled > 0u;
    if (stats != NULL) {
        *stats = s;
    }
    return truncated ? GOOD_NOTE_TRUNCATED : GOOD_OK;
}
