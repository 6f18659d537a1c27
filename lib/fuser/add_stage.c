/* SPDX-License-Identifier: MIT */
/*
 * The fuser's add stage (docs/stages/add.md): the unmatched 2D boxes that pass the checks (size prior,
 * score, height, not explained by a fused box's projection) become candidates; good_add_collect and
 * good_add_build give their cuboids, appended unless they duplicate a box already out.
 */
#include <string.h>

#include "good/good_geometry.h"
#include "fuser_internal.h"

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
size_t good_fuser_add(good_fuser_t *f, const good_frame_t *in, const good_ground_state_t *ground, size_t n_pts,
                      size_t pt_stride, good_object_t *out, size_t out_cap, size_t k, good_fuser_stats_t *s)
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
                               cfg->ground.plane);
        s->points_decimated += f->add.n_decimated;
        for (j = 0; j < n_cand; j++) {
            good_box3d_t box;
            good_add_info_t info;
            good_object_t *o;
            size_t i;
            bool dup = false;
            (void)good_add_build(&f->add, j, &acam, ground, cfg->ground.plane, &box, &info);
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
