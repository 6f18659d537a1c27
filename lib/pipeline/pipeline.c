/* SPDX-License-Identifier: MIT */
/* good_fuser: one frame through validate -> match -> refine / keep-or-delete. */
#include <math.h>
#include <string.h>

#include "good/good_geometry.h"
#include "good/good_pipeline.h"
#include "good_core_internal.h"

void good_fuser_config_default(good_fuser_config_t *cfg)
{
    int c;
    if (cfg == NULL) {
        return;
    }
    (void)memset(cfg, 0, sizeof *cfg);
    good_match_config_default(&cfg->match);
    good_refine_config_default(&cfg->refine);
    /* refine keeps the paper's ground weight (2.0) against the ground grid;
     * against the flat plane (frames without points) the same term cost 3D
     * AP on the KITTI dev sequences (Car moderate 89.2 -> 80.2, and 88.5 ->
     * 72.6 on 0001 frames 0-30, docs/EVALUATION.md), so by default a frame
     * without a grid has no ground term (refine_on_plane). */
    cfg->refine_on_plane = false;
    cfg->enable_match = true;
    cfg->enable_refine = true;
    cfg->enable_kod = true;
    cfg->enable_add = true;
    cfg->enable_ground = true;
    good_ground_config_default(&cfg->ground);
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
    cfg->score_boost = 0.75f;
    cfg->ground_plane[0] = -1.73f; /* KITTI: the Velodyne is 1.73 m above the road */
    cfg->w_near_m = 0.1f;
    cfg->image_margin_px = 0.0f;
    cfg->max_boxes_3d = GOOD_MAX_BOXES_3D;
    cfg->max_boxes_2d = GOOD_MAX_BOXES_2D;
    cfg->max_refine = 12; /* bounds the worst frame; no AP change on the dev sequences (docs/EVALUATION.md) */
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

bool good_fuse_stats_consistent(const good_fuse_stats_t *s)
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
        ok = in3 && in2 && add && (s->n_out == (out3 + s->n_added));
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

good_status_t good_fuser_init(good_fuser_t *f, const good_fuser_config_t *cfg, const good_calib_t *calib)
{
    good_status_t st;
    uint8_t c;
    int k;
    GOOD_ASSERT_OR_RETURN(f != NULL && cfg != NULL && calib != NULL, GOOD_ERR_INVAL);
    (void)memset(f, 0, sizeof *f);
    if (calib->n_cameras > GOOD_MAX_CAMERAS || cfg->max_boxes_3d > GOOD_MAX_BOXES_3D ||
        cfg->max_boxes_2d > GOOD_MAX_BOXES_2D || cfg->max_boxes_3d == 0u || cfg->max_boxes_2d == 0u ||
        cfg->max_refine > GOOD_MAX_BOXES_3D) {
        return GOOD_ERR_CAPACITY;
    }
    if (!score_map_ok(&cfg->score3d) || !score_map_ok(&cfg->score2d) || cfg->score_fuse > GOOD_FUSE_BOOST ||
        !(cfg->score_boost >= 0.0f && cfg->score_boost <= 1.0f) || !(cfg->w_near_m > 0.0f) ||
        !isfinite(cfg->w_near_m) || !isfinite(cfg->image_margin_px) || !isfinite(cfg->ground_plane[0]) ||
        !isfinite(cfg->ground_plane[1]) || !isfinite(cfg->ground_plane[2]) || !(cfg->kod_min_height_px >= 0.0f) ||
        !isfinite(cfg->kod_min_height_px) || !(cfg->kod_max_occlusion >= 0.0f && cfg->kod_max_occlusion <= 1.0f) ||
        cfg->max_points == 0u) {
        return GOOD_ERR_INVAL;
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

/* Keeps the k highest-scoring of n candidates: insertion into a sorted list
 * (descending score; ties keep the input order). Returns the kept count. */
static size_t keep_top(float *score, int16_t *idx, size_t kept, size_t cap, float s, int16_t i)
{
    size_t pos = kept;
    if (cap == 0u) {
        return 0u; /* not reached: init requires max_boxes_* >= 1 (clang-analyzer) */
    }
    if (kept == cap && !(s > score[cap - 1u])) {
        return kept;
    }
    while (pos > 0u && s > score[pos - 1u]) {
        pos--;
    }
    if (kept < cap) {
        kept++;
    }
    (void)memmove(&score[pos + 1u], &score[pos], (kept - 1u - pos) * sizeof *score);
    (void)memmove(&idx[pos + 1u], &idx[pos], (kept - 1u - pos) * sizeof *idx);
    score[pos] = s;
    idx[pos] = i;
    return kept;
}

/* Validated, capacity-bounded 3D boxes (highest scores kept), scores normalised. */
static size_t ingest_3d(good_fuser_t *f, const good_frame_t *in, good_fuse_stats_t *s)
{
    const good_fuser_config_t *cfg = f->cfg;
    float top_score[GOOD_MAX_BOXES_3D];
    size_t i, kept = 0, n_valid = 0;
    const size_t cap = cfg->max_boxes_3d;
    for (i = 0; i < in->n_boxes3d; i++) {
        const good_box3d_t *b = &in->boxes3d[i];
        if (!good_box3d_valid(b) || !isfinite(b->score)) {
            s->drop_3d_invalid++;
            continue;
        }
        if (b->class_id < 0 || b->class_id >= GOOD_MAX_CLASSES) {
            s->drop_3d_class++;
            continue;
        }
        n_valid++;
        if (i <= 32767u) { /* indices beyond int16 cannot be reported: counted as capacity */
            kept = keep_top(top_score, f->b3_idx, kept, cap, b->score, (int16_t)i);
        }
    }
    s->drop_3d_capacity = (uint32_t)(n_valid - kept);
    for (i = 0; i < kept; i++) {
        f->b3[i] = in->boxes3d[f->b3_idx[i]];
        f->b3[i].yaw = good_wrap_pi(f->b3[i].yaw);
        f->b3[i].score = good_score_normalise(&cfg->score3d, f->b3[i].score);
        f->best_conf[i] = 0.0f;
        f->best_cam[i] = -1;
        f->best_idx2d[i] = -1;
        f->best_pos2d[i] = -1;
    }
    return kept;
}

/* Validated 2D boxes of camera c, clipped to the image, highest scores kept. */
static size_t ingest_2d(good_fuser_t *f, uint8_t c, const good_frame_cam_t *fc, good_fuse_stats_t *s)
{
    const good_fuser_config_t *cfg = f->cfg;
    const good_camera_t *cam = &f->calib.cam[c];
    float top_score[GOOD_MAX_BOXES_2D];
    size_t i, kept = 0, n_valid = 0;
    for (i = 0; i < fc->n_boxes; i++) {
        const good_box2d_t *b = &fc->boxes[i];
        if (!good_box2d_valid(b) || !isfinite(b->score)) {
            s->drop_2d_invalid++;
            continue;
        }
        if (b->class_id < 0 || b->class_id >= GOOD_MAX_CLASSES) {
            s->drop_2d_class++;
            continue;
        }
        if (b->u_max <= 0.0f || b->v_max <= 0.0f || b->u_min >= cam->width_px || b->v_min >= cam->height_px) {
            s->drop_2d_outside++;
            continue;
        }
        n_valid++;
        if (i <= 32767u) {
            kept = keep_top(top_score, f->b2_idx[c], kept, cfg->max_boxes_2d, b->score, (int16_t)i);
        }
    }
    s->drop_2d_capacity += (uint32_t)(n_valid - kept);
    for (i = 0; i < kept; i++) {
        good_box2d_t b = fc->boxes[f->b2_idx[c][i]];
        b.u_min = fmaxf(b.u_min, 0.0f);
        b.v_min = fmaxf(b.v_min, 0.0f);
        b.u_max = fminf(b.u_max, cam->width_px);
        b.v_max = fminf(b.v_max, cam->height_px);
        b.score = good_score_normalise(&cfg->score2d, b.score);
        f->b2[c][i] = b;
    }
    return kept;
}

/* 3D candidates of camera c: centre in front and within the image (+ margin). */
static size_t candidates(good_fuser_t *f, uint8_t c, size_t n3)
{
    const good_camera_t *cam = &f->calib.cam[c];
    const float mg = f->cfg->image_margin_px;
    size_t i, m = 0;
    for (i = 0; i < n3; i++) {
        good_match_cand_t *k = &f->cand[m];
        uint32_t fl = 0;
        if (good_project_point(f->M[c], f->cfg->w_near_m, f->b3[i].center, k->uv_px) < 0) {
            continue; /* behind the camera */
        }
        if (k->uv_px[0] < -mg || k->uv_px[1] < -mg || k->uv_px[0] > cam->width_px + mg ||
            k->uv_px[1] > cam->height_px + mg) {
            continue;
        }
        if (good_project_box3d(f->M[c], f->cfg->w_near_m, &f->b3[i], cam->width_px, cam->height_px, &k->rect,
                               &fl) < 0) {
            continue;
        }
        k->class_id = f->b3[i].class_id;
        k->idx = (uint16_t)i;
        m++;
    }
    return m;
}

/* Could a present camera that reports this class have confirmed the box? */
/* Share of rectangle r (in camera c) covered by the rectangles of matched
 * boxes nearer to that camera than depth w (matched boxes are confirmed
 * objects, so they can hide what is behind them). Sum of the overlaps,
 * capped at 1. */
static float occlusion(const good_fuser_t *f, uint8_t c, size_t n3, size_t self, const good_box2d_t *r, float w)
{
    const good_camera_t *cam = &f->calib.cam[c];
    const float area = (r->u_max - r->u_min) * (r->v_max - r->v_min);
    float covered = 0.0f;
    size_t i;
    if (!(area > 0.0f)) {
        return 0.0f;
    }
    for (i = 0; i < n3 && covered < area; i++) {
        good_box2d_t o;
        uint32_t fl = 0;
        const float *M = f->M[c];
        const float *p = f->b3[i].center;
        float wi, iw, ih;
        if (i == self || f->best_cam[i] < 0) {
            continue;
        }
        wi = M[8] * p[0] + M[9] * p[1] + M[10] * p[2] + M[11];
        if (!(wi < w) || good_project_box3d(M, f->cfg->w_near_m, &f->b3[i], cam->width_px, cam->height_px, &o,
                                            &fl) < 0 || !(fl & GOOD_PROJ_IN_IMAGE)) {
            continue;
        }
        iw = fminf(r->u_max, o.u_max) - fmaxf(r->u_min, o.u_min);
        ih = fminf(r->v_max, o.v_max) - fmaxf(r->v_min, o.v_min);
        if (iw > 0.0f && ih > 0.0f) {
            covered += iw * ih;
        }
    }
    return covered >= area ? 1.0f : covered / area;
}

/* Could a present camera that reports this class have confirmed box `self`?
 * Its centre must be in the image, its projection tall enough and not hidden
 * behind matched boxes. */
static bool confirmable(const good_fuser_t *f, const good_frame_t *in, size_t n3, size_t self)
{
    const good_fuser_config_t *cfg = f->cfg;
    const good_box3d_t *b = &f->b3[self];
    uint8_t c;
    for (c = 0; c < f->calib.n_cameras; c++) {
        const good_camera_t *cam = &f->calib.cam[c];
        const float *M = f->M[c];
        good_box2d_t r;
        uint32_t fl = 0;
        float uv[2], w;
        if (!in->cam[c].present || !(cam->class_mask & (1u << (unsigned)b->class_id))) {
            continue;
        }
        if (good_project_point(M, cfg->w_near_m, b->center, uv) != GOOD_OK || uv[0] < 0.0f || uv[1] < 0.0f ||
            uv[0] > cam->width_px || uv[1] > cam->height_px) {
            continue;
        }
        if (good_project_box3d(M, cfg->w_near_m, b, cam->width_px, cam->height_px, &r, &fl) != GOOD_OK ||
            r.v_max - r.v_min < cfg->kod_min_height_px) {
            continue;
        }
        w = M[8] * b->center[0] + M[9] * b->center[1] + M[10] * b->center[2] + M[11];
        if (cfg->kod_max_occlusion < 1.0f && occlusion(f, c, n3, self, &r, w) > cfg->kod_max_occlusion) {
            continue;
        }
        return true;
    }
    return false;
}

static float fuse_score(const good_fuser_config_t *cfg, float s3, float s2)
{
    switch (cfg->score_fuse) {
    case GOOD_FUSE_NOISY_OR: return 1.0f - (1.0f - s3) * (1.0f - s2);
    case GOOD_FUSE_MEAN: return 0.5f * (s3 + s2);
    case GOOD_FUSE_BOOST: return s3 + cfg->score_boost * (1.0f - s3) * s2;
    default: return s3;
    }
}

/* Is 2D box b covered by the projection of one of the objects so far? */
static bool explained(const good_fuser_t *f, uint8_t c, const good_box2d_t *b, const good_object_t *out, size_t k)
{
    const good_camera_t *cam = &f->calib.cam[c];
    size_t i;
    for (i = 0; i < k; i++) {
        good_box2d_t r;
        uint32_t fl = 0;
        float iou = 0.0f;
        if (good_project_box3d(f->M[c], f->cfg->w_near_m, &out[i].box, cam->width_px, cam->height_px, &r, &fl) ==
                GOOD_OK &&
            (fl & GOOD_PROJ_IN_IMAGE) != 0u && good_iou_2d(&r, b, &iou) == GOOD_OK &&
            iou >= f->cfg->add.explained_iou) {
            return true;
        }
    }
    return false;
}

/* Unmatched 2D boxes -> added cuboids, appended after out[0..k). Returns the new k. */
static size_t add_stage(good_fuser_t *f, const good_frame_t *in, const good_ground_state_t *ground, size_t n_pts,
                        size_t pt_stride, good_object_t *out, size_t out_cap, size_t k, good_fuse_stats_t *s)
{
    const good_fuser_config_t *cfg = f->cfg;
    const good_add_config_t *ac = &cfg->add;
    uint8_t c;
    for (c = 0; c < f->calib.n_cameras; c++) {
        const good_camera_t *cam = &f->calib.cam[c];
        good_add_camera_t acam;
        size_t j, n_cand = 0;
        if (!cfg->enable_add || !f->have_ws) {
            for (j = 0; j < f->n2d_valid[c]; j++) {
                s->add_off += f->used2d[c][j] ? 0u : 1u;
            }
            continue;
        }
        for (j = 0; j < f->n2d_valid[c]; j++) {
            const good_box2d_t *b = &f->b2[c][j];
            if (f->used2d[c][j] != 0u) {
                continue;
            }
            if (!(ac->size_prior[b->class_id][0] > 0.0f) || b->score < ac->min_score_2d[b->class_id] ||
                b->v_max - b->v_min < ac->min_height_px) {
                s->add_ineligible++;
            } else if (explained(f, c, b, out, k)) {
                s->add_explained++;
            } else if (n_cand >= GOOD_ADD_MAX_CANDIDATES) {
                s->add_capacity++;
            } else {
                f->add_box[n_cand] = *b;
                f->add_pos[n_cand] = (int16_t)j;
                n_cand++;
            }
        }
        if (n_cand == 0u) {
            continue;
        }
        if (n_pts == 0u && !ac->camera_only) {
            /* no scan this frame: every candidate would end with too few points; skip the
             * yaw fit of each (frames without LiDAR are the common case in replay) */
            s->add_no_points += (uint32_t)n_cand;
            continue;
        }
        acam.M = f->M[c];
        acam.width_px = cam->width_px;
        acam.height_px = cam->height_px;
        acam.w_near_m = cfg->w_near_m;
        (void)good_add_collect(&f->add, &acam, f->add_box, n_cand, in->points, n_pts, pt_stride, ground,
                               cfg->ground_plane);
        s->points_decimated += f->add.n_decimated;
        for (j = 0; j < n_cand; j++) {
            good_box3d_t box;
            good_add_info_t info;
            good_object_t *o;
            size_t i;
            bool dup = false;
            (void)good_add_build(&f->add, j, &acam, ground, cfg->ground_plane, &box, &info);
            if (info.outcome == GOOD_ADD_HORIZON) {
                s->add_horizon++;
                continue;
            }
            if (info.outcome != GOOD_ADD_OK) {
                s->add_no_points++; /* GOOD_ADD_NO_POINTS (GOOD_ADD_INVALID cannot pass the checks above) */
                continue;
            }
            for (i = 0; i < k && !dup; i++) {
                dup = good_add_overlap(&box, &out[i].box, ac->dup_shrink, ac->ccd_max_iterations);
            }
            if (dup) {
                s->add_duplicate++;
                continue;
            }
            if (k >= out_cap) {
                s->add_capacity++;
                continue;
            }
            o = &out[k++];
            (void)memset(o, 0, sizeof *o);
            o->box = box;
            o->score_2d = f->add_box[j].score;
            o->box.score = ac->score_scale * o->score_2d * (info.n_points < ac->min_points ? 0.5f : 1.0f);
            o->provenance = GOOD_PROV_ADDED;
            o->camera = (int8_t)c;
            o->idx_3d = -1;
            o->idx_2d = f->b2_idx[c][f->add_pos[j]];
            s->n_added++;
        }
    }
    return k;
}

good_status_t good_fuser_step(good_fuser_t *f, const good_frame_t *in, good_object_t *out, size_t out_cap,
                              size_t *n_out, good_fuse_stats_t *stats)
{
    good_fuse_stats_t s;
    const good_fuser_config_t *cfg;
    size_t n3, i, k = 0, n_pts = 0, pt_stride;
    const good_ground_state_t *ground;
    uint8_t c;
    int64_t t0, t1, t_start;
    bool truncated;
    GOOD_ASSERT_OR_RETURN(n_out != NULL, GOOD_ERR_INVAL);
    *n_out = 0;
    GOOD_ASSERT_OR_RETURN(f != NULL && f->cfg != NULL && in != NULL, GOOD_ERR_INVAL);
    GOOD_ASSERT_OR_RETURN((in->boxes3d != NULL || in->n_boxes3d == 0u) && (out != NULL || out_cap == 0u),
                          GOOD_ERR_INVAL);
    cfg = f->cfg;
    (void)memset(&s, 0, sizeof s);
    t_start = t0 = now(cfg);
    s.n_in_3d = (uint32_t)in->n_boxes3d;
    s.n_points_in = (uint32_t)(in->n_points > UINT32_MAX ? UINT32_MAX : in->n_points);
    ground = NULL;
    pt_stride = 4u;
    if (in->points != NULL && in->n_points > 0u) {
        /* more points than max_points: every k-th point (k = ceil(n / max)) */
        const size_t kk = (in->n_points + cfg->max_points - 1u) / cfg->max_points;
        pt_stride = 4u * kk;
        n_pts = (in->n_points + kk - 1u) / kk;
        s.points_subsampled = (uint32_t)(in->n_points - n_pts);
    }
    if (f->have_ws && cfg->enable_ground && n_pts > 0u &&
        good_ground_step(&f->ground, in->points, n_pts, pt_stride) >= 0) {
        ground = &f->ground;
        s.points_rejected = f->ground.n_points_rejected;
    }
    t1 = now(cfg);
    s.t_ground_us = t1 - t0;
    t0 = t1;
    n3 = ingest_3d(f, in, &s);

    /* match per camera; a 3D box keeps its most confident camera */
    for (c = 0; c < GOOD_MAX_CAMERAS; c++) {
        const good_frame_cam_t *fc = &in->cam[c];
        size_t n2, m, np = 0, p;
        s.n_in_2d += (uint32_t)fc->n_boxes;
        f->n2d_valid[c] = 0;
        (void)memset(f->used2d[c], 0, sizeof f->used2d[c]);
        if (c >= f->calib.n_cameras) {
            s.drop_2d_camera += (uint32_t)fc->n_boxes;
            continue;
        }
        if (!fc->present) {
            s.n_cameras_missing++;
            s.drop_2d_camera += (uint32_t)fc->n_boxes; /* boxes of an absent camera are not used */
            continue;
        }
        if (fc->boxes == NULL && fc->n_boxes > 0u) {
            s.drop_2d_invalid += (uint32_t)fc->n_boxes;
            continue;
        }
        n2 = ingest_2d(f, c, fc, &s);
        f->n2d_valid[c] = (uint16_t)n2;
        m = cfg->enable_match ? candidates(f, c, n3) : 0u;
        (void)good_match_step(&f->match, f->cand, m, f->b2[c], n2, f->pairs, GOOD_MAX_BOXES_3D, &np);
        for (p = 0; p < np; p++) {
            const size_t i3 = f->cand[f->pairs[p].cand].idx;
            if (f->pairs[p].conf > f->best_conf[i3]) {
                f->best_conf[i3] = f->pairs[p].conf;
                f->best_cam[i3] = (int8_t)c;
                f->best_idx2d[i3] = f->b2_idx[c][f->pairs[p].box2d];
                f->best_pos2d[i3] = (int16_t)f->pairs[p].box2d;
                f->best_box2d[i3] = f->b2[c][f->pairs[p].box2d];
            }
        }
    }
    t1 = now(cfg);
    s.t_match_us = t1 - t0;

    /* refined (matched) objects first */
    for (i = 0; i < n3; i++) {
        good_object_t *o;
        if (f->best_cam[i] < 0) {
            continue;
        }
        s.n_matched++;
        if (k >= out_cap) {
            s.drop_3d_output++;
            continue;
        }
        o = &out[k++];
        (void)memset(o, 0, sizeof *o);
        o->box = f->b3[i];
        o->score_3d = f->b3[i].score;
        o->score_2d = f->best_box2d[i].score;
        o->match_conf = f->best_conf[i];
        o->provenance = GOOD_PROV_REFINED;
        o->camera = f->best_cam[i];
        o->idx_3d = f->b3_idx[i];
        o->idx_2d = f->best_idx2d[i];
        o->box.score = fuse_score(cfg, o->score_3d, o->score_2d);
        if (cfg->enable_refine && s.n_refined + s.n_matched_unrefined >= cfg->max_refine) {
            s.n_refine_skipped++; /* over the per-frame budget: the detection passes */
        } else if (cfg->enable_refine) {
            const good_camera_t *cam = &f->calib.cam[o->camera];
            good_refine_problem_t pr;
            good_refine_result_t rr;
            good_status_t rs;
            pr.det = f->b3[i];
            pr.box2d = f->best_box2d[i];
            pr.M_img_lidar = f->M[o->camera];
            pr.width_px = cam->width_px;
            pr.height_px = cam->height_px;
            pr.z_ground = ground != NULL ? good_ground_z(ground, pr.det.center[0], pr.det.center[1])
                          : cfg->refine_on_plane ? cfg->ground_plane[0] + cfg->ground_plane[1] * pr.det.center[0] +
                                                       cfg->ground_plane[2] * pr.det.center[1]
                                                 : NAN;
            rs = good_refine_step(&f->refine, &pr, &rr);
            s.refine_evals += rr.n_evals;
            if (rs >= 0) {
                const float score = o->box.score;
                o->box = rr.box;
                o->box.score = score;
                o->refine_status = 1;
                s.n_refined++;
            } else {
                o->refine_status = 2;
                s.n_matched_unrefined++;
            }
        } else {
            s.n_refined++;
        }
    }
    t0 = now(cfg);
    s.t_refine_us = t0 - t1;

    /* unmatched 3D boxes: keep or delete */
    for (i = 0; i < n3; i++) {
        good_object_t *o;
        const good_box3d_t *b = &f->b3[i];
        if (f->best_cam[i] >= 0) {
            continue;
        }
        if (cfg->enable_kod && b->score < cfg->kod_threshold[b->class_id] && confirmable(f, in, n3, i)) {
            s.n_deleted++;
            continue;
        }
        if (k >= out_cap) {
            s.drop_3d_output++;
            continue;
        }
        s.n_kept++;
        o = &out[k++];
        (void)memset(o, 0, sizeof *o);
        o->box = *b;
        o->score_3d = b->score;
        o->provenance = GOOD_PROV_KEPT;
        o->camera = -1;
        o->idx_3d = f->b3_idx[i];
        o->idx_2d = -1;
    }
    /* 2D accounting: a 2D box is matched when some 3D box kept it as its best
     * (one-sided matching may give one 2D box to several 3D boxes) */
    for (i = 0; i < n3; i++) {
        if (f->best_cam[i] >= 0) {
            f->used2d[f->best_cam[i]][f->best_pos2d[i]] = 1;
        }
    }
    for (c = 0; c < f->calib.n_cameras; c++) {
        uint32_t used = 0;
        size_t j;
        for (j = 0; j < f->n2d_valid[c]; j++) {
            used += f->used2d[c][j];
        }
        s.n_matched_2d += used;
        s.n_unmatched_2d += (uint32_t)f->n2d_valid[c] - used;
    }
    t1 = now(cfg);
    k = add_stage(f, in, ground, n_pts, pt_stride, out, out_cap, k, &s);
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
