/* SPDX-License-Identifier: MIT */
/*
 * The fuser's association (docs/stages/fuser.md): per camera, the 2D boxes ingested, the 3D boxes
 * that project into the image as candidates, good_match_step; each 3D box keeps its most confident
 * camera. Then the 2D accounting (which 2D boxes some 3D box kept).
 */
#include <math.h>
#include <string.h>

#include "good/good_geometry.h"
#include "fuser_internal.h"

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

void good_fuser_match(good_fuser_t *f, const good_frame_t *in, size_t n3, good_fuser_stats_t *s)
{
    const good_fuser_config_t *cfg = f->cfg;
    uint8_t c;
    /* match per camera; a 3D box keeps its most confident camera */
    for (c = 0; c < GOOD_MAX_CAMERAS; c++) {
        const good_frame_cam_t *fc = &in->cam[c];
        size_t n2, m, np = 0, p;
        s->n_in_2d += (uint32_t)fc->n_boxes;
        f->n2d_valid[c] = 0;
        (void)memset(f->used2d[c], 0, sizeof f->used2d[c]);
        if (c >= f->calib.n_cameras) {
            s->drop_2d_camera += (uint32_t)fc->n_boxes;
            continue;
        }
        if (!fc->present) {
            s->n_cameras_missing++;
            s->drop_2d_camera += (uint32_t)fc->n_boxes; /* boxes of an absent camera are not used */
            continue;
        }
        if (fc->boxes == NULL && fc->n_boxes > 0u) {
            s->drop_2d_invalid += (uint32_t)fc->n_boxes;
            continue;
        }
        n2 = good_fuser_ingest_2d(f, c, fc, s);
        f->n2d_valid[c] = (uint16_t)n2;
        m = cfg->enable_match ? candidates(f, c, n3) : 0u;
        (void)good_match_step(&f->match, f->cand, m, f->b2[c], n2, f->pairs, GOOD_MAX_BOXES_3D, &np);
        for (p = 0; p < np; p++) {
            const size_t i3 = f->cand[f->pairs[p].cand].idx;
            if (cfg->multicam == (uint8_t)GOOD_MULTICAM_BOTH) {
                f->used2d[c][f->pairs[p].box2d] = 1u; /* this camera's view of the box: matched, not for add */
                f->max_s2[i3] = fmaxf(f->max_s2[i3], f->b2[c][f->pairs[p].box2d].score);
            }
            if (f->pairs[p].conf > f->best_conf[i3]) {
                f->best_conf[i3] = f->pairs[p].conf;
                f->best_cam[i3] = (int8_t)c;
                f->best_idx2d[i3] = f->b2_idx[c][f->pairs[p].box2d];
                f->best_pos2d[i3] = (int16_t)f->pairs[p].box2d;
                f->best_box2d[i3] = f->b2[c][f->pairs[p].box2d];
                f->best_iou2d[i3] = 0.0f; /* the rectangle the match stage already projected */
                (void)good_iou_2d(&f->cand[f->pairs[p].cand].rect, &f->best_box2d[i3], &f->best_iou2d[i3]);
            }
        }
    }
}

void good_fuser_count_2d(good_fuser_t *f, size_t n3, good_fuser_stats_t *s)
{
    size_t i;
    uint8_t c;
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
        s->n_matched_2d += used;
        s->n_unmatched_2d += (uint32_t)f->n2d_valid[c] - used;
    }
}
