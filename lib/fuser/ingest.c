/* SPDX-License-Identifier: MIT */
/*
 * The fuser's ingest (docs/stages/fuser.md, docs/INPUTS.md): the untrusted input validated once, at
 * this boundary, and bounded by the capacities: points subsampled to max_points, 3D and 2D boxes
 * checked, the highest scores kept (good_select_top: highest first, ties in input order), scores
 * normalised, 2D boxes clipped to the image.
 */
#include <math.h>

#include "good/good_geometry.h"
#include "fuser_internal.h"

size_t good_fuser_ingest_points(const good_fuser_config_t *cfg, const good_frame_t *in, size_t *pt_stride,
                                good_fuser_stats_t *s)
{
    size_t n_pts = 0;
    *pt_stride = 4u;
    if (in->points != NULL && in->n_points > 0u) {
        /* more points than max_points: every k-th point (k = ceil(n / max)) */
        const size_t kk = (in->n_points + cfg->max_points - 1u) / cfg->max_points;
        *pt_stride = 4u * kk;
        n_pts = (in->n_points + kk - 1u) / kk;
        s->points_subsampled = (uint32_t)(in->n_points - n_pts);
    }
    return n_pts;
}

/* Validated, capacity-bounded 3D boxes (highest scores kept), scores normalised. */
size_t good_fuser_ingest_3d(good_fuser_t *f, const good_frame_t *in, good_fuser_stats_t *s)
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
            kept = good_select_top(top_score, f->b3_idx, kept, cap, b->score, (int16_t)i);
        }
    }
    s->drop_3d_capacity = (uint32_t)(n_valid - kept);
    for (i = 0; i < kept; i++) {
        f->b3[i] = in->boxes3d[f->b3_idx[i]];
        f->b3[i].yaw = good_wrap_pi(f->b3[i].yaw);
        f->b3[i].score = good_score_normalise(&cfg->score3d, f->b3[i].score);
        f->best_conf[i] = 0.0f;
        f->max_s2[i] = 0.0f;
        f->best_cam[i] = -1;
        f->best_idx2d[i] = -1;
        f->best_pos2d[i] = -1;
    }
    return kept;
}

/* Validated 2D boxes of camera c, clipped to the image, highest scores kept. */
size_t good_fuser_ingest_2d(good_fuser_t *f, uint8_t c, const good_frame_cam_t *fc, good_fuser_stats_t *s)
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
            kept = good_select_top(top_score, f->b2_idx[c], kept, cfg->max_boxes_2d, b->score, (int16_t)i);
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
