/* SPDX-License-Identifier: MIT */
/*
 * The fuser's keep-or-delete (docs/stages/fuser.md): an unmatched 3D box below its class's
 * kod_threshold is deleted where a present camera that reports its class could have confirmed it (its
 * centre in the image, its projection tall enough and not hidden behind matched boxes); else kept.
 */
#include <math.h>
#include <string.h>

#include "good/good_geometry.h"
#include "fuser_internal.h"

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

size_t good_fuser_kod(const good_fuser_t *f, const good_frame_t *in, size_t n3, good_object_t *out, size_t out_cap,
                      size_t k, good_fuser_stats_t *s)
{
    const good_fuser_config_t *cfg = f->cfg;
    size_t n = k;
    size_t i;
    /* unmatched 3D boxes: keep or delete */
    for (i = 0; i < n3; i++) {
        good_object_t *o;
        const good_box3d_t *b = &f->b3[i];
        if (f->best_cam[i] >= 0) {
            continue;
        }
        if (cfg->enable_kod && b->score < cfg->kod_threshold[b->class_id] && confirmable(f, in, n3, i)) {
            s->n_deleted++;
            continue;
        }
        if (n >= out_cap) {
            s->drop_3d_output++;
            continue;
        }
        s->n_kept++;
        o = &out[n++];
        (void)memset(o, 0, sizeof *o);
        o->box = *b;
        o->score_3d = b->score;
        o->provenance = GOOD_PROV_KEPT;
        o->camera = -1;
        o->idx_3d = f->b3_idx[i];
        o->idx_2d = -1;
    }
    return n;
}
