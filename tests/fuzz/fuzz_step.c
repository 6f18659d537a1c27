/* SPDX-License-Identifier: MIT */
/*
 * libFuzzer harness: up to 3 fuzzed frames (boxes, cameras, points, the
 * calibration, the stage switches and the time steps all from the input)
 * through good_fuser_init / good_fuser_step and good_track_step.
 * Findings: a crash or sanitizer report, and any broken invariant:
 *   - init either accepts the calibration or returns an error (no crash);
 *   - step returns GOOD_OK or GOOD_NOTE_TRUNCATED;
 *   - the three accounting identities of good_fuser.h hold;
 *   - every output object is finite, has sizes > 0, a score in [0, 1], a
 *     known provenance, and refers to an input box that exists;
 *   - the tracker's accounting identity of good_track.h holds.
 */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_check.h"
#include "fuzz_input.h"
#include "good/good_fuser.h"
#include "good/good_track.h"

#define WS_FLOATS (1u << 19) /* 2 MB: more than good_fuser_workspace_bytes at the defaults */

enum {
    FL_NO_MATCH = 1u << 0,
    FL_NO_REFINE = 1u << 1,
    FL_NO_KOD = 1u << 2,
    FL_NO_ADD = 1u << 3,
    FL_NO_GROUND = 1u << 4,
    FL_ON_PLANE = 1u << 5,
    FL_NO_TRACK = 1u << 6,
    FL_NO_WS = 1u << 7,
    FL_ADD_BOTH = 1u << 8,
    FL_COAST = 1u << 9,
    FL_GREEDY = 1u << 10
};

static good_fuser_config_t g_cfg;
static good_fuser_t g_fuser;
static good_track_config_t g_tcfg;
static good_track_state_t g_trk;
static float g_ws[WS_FLOATS];
static good_box3d_t g_b3[256];
static good_box2d_t g_b2[FZ_STEP_CAMS][256];
static float g_pts[FZ_STEP_MAX_POINTS * 4u];
static good_object_t g_out[GOOD_MAX_OBJECTS];
static good_object_t g_tout[GOOD_MAX_OBJECTS + GOOD_MAX_TRACKS];

static bool finite_box(const good_box3d_t *b)
{
    return isfinite(b->center[0]) && isfinite(b->center[1]) && isfinite(b->center[2]) && isfinite(b->yaw) &&
           isfinite(b->size_m[0]) && isfinite(b->size_m[1]) && isfinite(b->size_m[2]) && b->size_m[0] > 0.0f &&
           b->size_m[1] > 0.0f && b->size_m[2] > 0.0f && isfinite(b->score);
}

static void check_stats(const good_fuser_stats_t *s, size_t n_out, size_t n3, const size_t *n2)
{
    FZ_CHECK(s->n_in_3d == n3);
    FZ_CHECK(s->n_in_2d == n2[0] + n2[1]);
    FZ_CHECK(s->n_out == n_out);
    FZ_CHECK(good_fuser_stats_consistent(s)); /* the identities of good_fuser.h (tested in test_fuser) */
}

static void check_objects(const good_object_t *o, size_t n, size_t n3, const size_t *n2, bool tracked)
{
    size_t i;
    for (i = 0; i < n; i++) {
        FZ_CHECK(finite_box(&o[i].box));
        FZ_CHECK(o[i].box.score >= 0.0f && o[i].box.score <= 1.0f);
        FZ_CHECK(o[i].box.class_id >= 0 && o[i].box.class_id < GOOD_MAX_CLASSES);
        FZ_CHECK(o[i].provenance <= (tracked ? GOOD_PROV_TRACKED : GOOD_PROV_ADDED));
        if (o[i].provenance != GOOD_PROV_TRACKED) {
            FZ_CHECK(o[i].idx_3d >= -1 && o[i].idx_3d < (int)n3);
            FZ_CHECK(o[i].camera >= -1 && o[i].camera < (int)FZ_STEP_CAMS);
            if (o[i].camera >= 0) {
                FZ_CHECK(o[i].idx_2d >= 0 && (size_t)o[i].idx_2d < n2[o[i].camera]);
            }
        }
        FZ_CHECK(isfinite(o[i].velocity[0]) && isfinite(o[i].velocity[1]) && isfinite(o[i].velocity[2]));
    }
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    fz_cursor_t c = {data, size};
    good_calib_t calib;
    uint16_t flags;
    uint8_t ncam;
    int64_t t_us = 1000000;
    unsigned f, k;
    bool track;

    (void)fz_take(&c, &flags, sizeof flags);
    (void)fz_take(&c, &ncam, sizeof ncam);
    memset(&calib, 0, sizeof calib);
    calib.n_cameras = (uint8_t)(ncam % (FZ_STEP_CAMS + 1u));
    for (k = 0; k < calib.n_cameras; k++) {
        fz_camera(&c, &calib.cam[k]);
    }
    good_fuser_config_default(&g_cfg);
    g_cfg.enable_match = (flags & FL_NO_MATCH) == 0u;
    g_cfg.enable_refine = (flags & FL_NO_REFINE) == 0u;
    g_cfg.enable_kod = (flags & FL_NO_KOD) == 0u;
    g_cfg.enable_add = (flags & FL_NO_ADD) == 0u;
    g_cfg.enable_ground = (flags & FL_NO_GROUND) == 0u;
    g_cfg.refine_on_plane = (flags & FL_ON_PLANE) != 0u;
    /* a 40 m x 40 m grid, not the default 100 m x 100 m: the per-cell passes were 60 % of the time per input
     * (boxes and points beyond it take the plane, which is also a path worth covering) */
    g_cfg.ground.x_min = -20.0f;
    g_cfg.ground.x_max = 20.0f;
    g_cfg.ground.y_min = -20.0f;
    g_cfg.ground.y_max = 20.0f;
    if (flags & FL_ADD_BOTH) {
        g_cfg.add.mode = GOOD_ADD_BOTH_WAYS;
    }
    if (good_fuser_init(&g_fuser, &g_cfg, &calib) != GOOD_OK) {
        return 0; /* a calibration init refuses is a valid outcome */
    }
    if ((flags & FL_NO_WS) == 0u) {
        const size_t need = good_fuser_workspace_bytes(&g_cfg);
        FZ_CHECK(need > 0u && need <= sizeof g_ws);
        FZ_CHECK(good_fuser_set_workspace(&g_fuser, g_ws, need) == GOOD_OK);
    }
    track = (flags & FL_NO_TRACK) == 0u;
    if (track) {
        good_track_config_default(&g_tcfg);
        if (flags & FL_COAST) {
            for (k = 0; k < GOOD_MAX_CLASSES; k++) {
                g_tcfg.cls[k].emit_coast_frames = 2;
            }
        }
        if (flags & FL_GREEDY) {
            for (k = 0; k < GOOD_MAX_CLASSES; k++) {
                g_tcfg.cls[k].assign = GOOD_TRACK_GREEDY;
            }
        }
        FZ_CHECK(good_track_init(&g_trk, &g_tcfg) == GOOD_OK);
    }
    for (f = 0; f < FZ_STEP_FRAMES && c.left > 0u; f++) {
        good_frame_t fr;
        good_fuser_stats_t s;
        good_status_t st;
        int32_t dt;
        uint8_t n3, n2[FZ_STEP_CAMS], present;
        uint16_t npts;
        size_t n_out = 0, m2[FZ_STEP_CAMS], i;
        (void)fz_take(&c, &dt, sizeof dt);
        (void)fz_take(&c, &n3, sizeof n3);
        (void)fz_take(&c, n2, sizeof n2);
        (void)fz_take(&c, &present, sizeof present);
        (void)fz_take(&c, &npts, sizeof npts);
        t_us += dt;
        memset(&fr, 0, sizeof fr);
        fr.t_us = t_us;
        for (i = 0; i < n3; i++) {
            fz_box3d(&c, &g_b3[i]);
        }
        fr.boxes3d = g_b3;
        fr.n_boxes3d = n3;
        for (k = 0; k < FZ_STEP_CAMS; k++) {
            for (i = 0; i < n2[k]; i++) {
                fz_box2d(&c, &g_b2[k][i]);
            }
            fr.cam[k].boxes = g_b2[k];
            fr.cam[k].n_boxes = n2[k];
            fr.cam[k].present = (present >> k) & 1u;
            m2[k] = n2[k];
        }
        npts = (uint16_t)(npts % (FZ_STEP_MAX_POINTS + 1u));
        for (i = 0; i < npts; i++) {
            (void)fz_take(&c, &g_pts[4u * i], 4u * sizeof(float));
        }
        fr.points = npts > 0u ? g_pts : NULL;
        fr.n_points = npts;

        {
            /* the glue every application runs: fuse, then (track) the tracker */
            good_fuser_track_result_t res;
            good_track_stats_t ts;
            st = good_fuser_track_step(&g_fuser, track ? &g_trk : NULL, &fr, NULL, g_out, GOOD_MAX_OBJECTS, g_tout,
                                       GOOD_MAX_OBJECTS + GOOD_MAX_TRACKS, &res, &s, &ts);
            FZ_CHECK(st >= 0);
            FZ_CHECK(res.fuse_status == GOOD_OK || res.fuse_status == GOOD_NOTE_TRUNCATED);
            n_out = res.n_fused;
            FZ_CHECK(n_out <= GOOD_MAX_OBJECTS);
            /* boxes of a camera that did not deliver are counted in (drop_2d_camera) */
            check_stats(&s, n_out, n3, m2);
            check_objects(g_out, n_out, n3, m2, false);
            if (track) {
                FZ_CHECK(res.tracked && res.objs == g_tout);
                FZ_CHECK(res.track_status == GOOD_OK || res.track_status == GOOD_NOTE_TRUNCATED);
                FZ_CHECK(ts.n_in == n_out);
                FZ_CHECK(good_track_stats_consistent(&ts, res.n_objs)); /* good_track.h's identity (test_track) */
                check_objects(g_tout, res.n_objs, n3, m2, true);
            } else {
                FZ_CHECK(!res.tracked && res.objs == g_out && res.n_objs == n_out);
            }
        }
    }
    good_fuser_deinit(&g_fuser);
    return 0;
}
