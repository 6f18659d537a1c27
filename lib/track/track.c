/* SPDX-License-Identifier: MIT */
/*
 * Static-size Kalman tracker (docs/stages/track.md). Plain C99, fixed-size
 * arrays in the caller's state, no heap. Every loop is bounded by
 * GOOD_MAX_TRACKS, GOOD_TRACK_MAX_DETS or GOOD_MAX_CLASSES.
 *
 * This file: config, init, the frame and time checks, ingest, and good_track_step as the list of
 * its phases; kf.c (predict, update), assign.c (association), life.c (deaths, births), emit.c (output).
 */
#include "good/good_track.h"

#include <math.h>
#include <string.h>

#include "good/good_geometry.h"
#include "good_core_internal.h"
#include "track_internal.h"

good_status_t good_track_config_default_checked(good_track_config_t *cfg, size_t config_bytes, uint32_t abi_fp)
{
    int c;
    GOOD_ABI_CHECK(config_bytes, sizeof(good_track_config_t), abi_fp, GOOD_ABI_FP_TRACK);
    if (cfg == NULL) {
        return GOOD_ERR_INVAL;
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
        k->tentative_score_scale = 1.0f; /* the detection's score: 0.5 is measured for Cyclist only (below); on
                                          * nuScenes' motorcycle (17 GT boxes) it cost 12 AP */
        k->confirm_score = 2.0f;         /* off */
        k->emit_coast_frames = 0;
        k->coast_min_hits = 1;
        k->box_output = GOOD_TRACK_BOX_DETECTION;
        k->max_speed_mps = 20.0f; /* over ground; Car 60, Pedestrian 10 below */
        k->vel_min_hits = 3;
        k->size_avg = 0;
        k->rescore_w = 0.0f;
        k->rescore_hits = 1;
        k->rescore_mode = GOOD_TRACK_RESCORE_RAISE;
        k->p0_vel_m2s2 = 0.0f; /* the global (AB3DMOT) */
    }
    cfg->cls[GOOD_CLASS_CAR].max_speed_mps = 60.0f;
    cfg->cls[GOOD_CLASS_PEDESTRIAN].max_speed_mps = 10.0f;
    /* velocity prior: sigma = a physical speed of the class instead of AB3DMOT's 1000 m/s (the first velocity then
     * is not the raw difference of two detections). Measured on the dev sequences (eval_velocity.py, in-sample;
     * docs/stages/track.md): Pedestrian reported speeds over 10 m/s 38 -> 10, p95 error 1.52 -> 1.71 m/s, HOTA
     * 40.60 -> 40.80; Cyclist over 20 m/s 13 -> 0 (sigma 20 m/s: 8); Car (60 m/s) unchanged within 0.01 */
    cfg->cls[GOOD_CLASS_CAR].p0_vel_m2s2 = 3600.0f;
    cfg->cls[GOOD_CLASS_PEDESTRIAN].p0_vel_m2s2 = 100.0f;
    cfg->cls[GOOD_CLASS_CYCLIST].p0_vel_m2s2 = 100.0f;
    cfg->cls[GOOD_CLASS_CAR].tentative_score_scale = 1.0f; /* < 1 cost Car AP (-0.06 at 0.5) */
    cfg->cls[GOOD_CLASS_CAR].confirm_score = 0.9f; /* dev sequences: Car HOTA 74.71 -> 75.98 (IDSW 105 -> 184) */
    /* Car max_age stays AB3DMOT's 2: longer raises Car HOTA (folds by pooled HOTA, crossval_hota.py --family
     * track-hota-car: 15 in 10 of 11, held out 76.07 -> 77.81) but worsens the velocities the consumer gets
     * (eval_velocity.py, Car p95 3.24 -> 3.63 m/s at 15, 3.49 at 10): an option (docs/stages/track.md) */
    /* a pedestrian's first detection (tentative under min_hits 2) at 0.8 of its score: a one-frame blip ranks
     * lower (crossval.py --objective ped, reference --no-track: 9 of 11 folds, 0.7 and 0.7 + rescore_hits 3 the
     * others; held out 3D moderate +0.99 over no tracker, every cell up) */
    cfg->cls[GOOD_CLASS_PEDESTRIAN].tentative_score_scale = 0.8f;
    cfg->cls[GOOD_CLASS_PEDESTRIAN].assign = GOOD_TRACK_GREEDY;
    cfg->cls[GOOD_CLASS_PEDESTRIAN].threshold = -0.4f;
    /* an id from the second detection on, kept 6 missed frames (AB3DMOT: 1 and 4). The birth rule withholds
     * only the id since issue 14 (the box is emitted), so min_hits is a HOTA choice: folds by pooled Pedestrian
     * HOTA (crossval_hota.py --family track-hota-ped), 6 of 11 (the others 3 / 6, 2 / 6 / -0.6, 2 / 6 / -0.8),
     * held out 40.55 -> 42.24, in-sample 43.18; worst sequence 0004 (64 labelled pedestrians) -4.37 */
    cfg->cls[GOOD_CLASS_PEDESTRIAN].min_hits = 2;
    cfg->cls[GOOD_CLASS_PEDESTRIAN].max_age = 6;
    cfg->cls[GOOD_CLASS_PEDESTRIAN].gate_m = 5.0f;
    /* temporal re-scoring: a weak frame of a track is raised to the track's mean score (crossval.py --family
     * track-rescore-ped --objective ped; docs/stages/track.md): held out over no tracker every cell up, 3D
     * moderate +0.91. The folds preferred the track's highest score (RAISE_MAX, +1.14 held out) but it lowers 15
     * Pedestrian cells on 8 sequences (0007 3D easy -2.99; the mean: 4, >= -0.24) and on nuScenes pedestrian AP
     * (CenterPoint -3.8, MEGVII -2.3; the mean: -0.2, +0.2): an option. The mean l, w (size_avg) costs 3D cells
     * held out and on kitti_track_eval.py --check's sequences: an option too */
    cfg->cls[GOOD_CLASS_PEDESTRIAN].rescore_w = 1.0f;
    cfg->cls[GOOD_CLASS_CYCLIST].metric = GOOD_TRACK_DIST_3D;
    cfg->cls[GOOD_CLASS_CYCLIST].threshold = -6.0f;
    cfg->cls[GOOD_CLASS_CYCLIST].max_age = 2; /* leave-one-sequence-out folds, all 11 (crossval.py --family track-rules): Cyclist 3D mod +0.95 -> +1.84 over no tracker; 4 before */
    cfg->cls[GOOD_CLASS_CYCLIST].gate_m = 6.0f;
    /* --family track-temporal-cyc --objective cyc, 8 of 11 folds: a confirmed track missed for one frame emits its
     * prediction at half score. In-sample over no tracker: 3D moderate +4.87, BEV moderate +5.22, no cell lower */
    cfg->cls[GOOD_CLASS_CYCLIST].emit_coast_frames = 1;
    cfg->cls[GOOD_CLASS_CYCLIST].tentative_score_scale = 0.5f; /* --family track-temporal-cyc: every fold */
    /* not the peak raise (--family track-peak-cyc chose it halfway in 10 of 11 folds, held out +5.61 against
     * +4.88): nuScenes bicycle AP -1.3 with it (-0.6 without), and 0004 loses more */
    cfg->max_tracks = GOOD_MAX_TRACKS;
    cfg->coast_decay = 0.5f;
    cfg->max_gap_s = 1.0f;
    cfg->gate_slack_m = 1.0f;
    cfg->ego_speed_max_mps = 20.0f;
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
    return GOOD_OK;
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

good_status_t good_track_init_checked(good_track_state_t *st, const good_track_config_t *cfg,
                                      size_t state_bytes, uint32_t abi_fp)
{
    int c;
    GOOD_ABI_CHECK(state_bytes, sizeof(good_track_state_t), abi_fp, GOOD_ABI_FP_TRACK);
    GOOD_ASSERT_OR_RETURN(st != NULL && cfg != NULL, GOOD_ERR_INVAL);
    for (c = 0; c < GOOD_MAX_CLASSES; c++) {
        const good_track_class_config_t *k = &cfg->cls[c];
        if (k->metric > GOOD_TRACK_DIST_3D || k->assign > GOOD_TRACK_HUNGARIAN || !isfinite(k->threshold) ||
            !pos_finite(k->gate_m) || !nonneg_finite(k->fallback_m) || k->min_hits < 1 || k->max_age < 1 ||
            !unit_interval(k->tentative_score_scale) || !(k->confirm_score >= 0.0f) || k->coast_min_hits < 1 ||
            k->box_output > GOOD_TRACK_BOX_FILTERED || !nonneg_finite(k->max_speed_mps) || k->vel_min_hits < 2 ||
            k->size_avg > 2u || k->rescore_mode > GOOD_TRACK_RESCORE_RAISE_MAX || !unit_interval(k->rescore_w) || k->rescore_hits < 1 ||
            !nonneg_finite(k->p0_vel_m2s2)) {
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
        !pos_finite(cfg->max_gap_s) || !nonneg_finite(cfg->gate_slack_m) || !nonneg_finite(cfg->ego_speed_max_mps) || !pos_finite(cfg->p0_pos_m2) || !pos_finite(cfg->p0_yaw_rad2) ||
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

/* Time and frame checks (untrusted, never asserted): a non-finite pose runs the frame in the sensor
 * frame (*T = NULL); time backwards, a gap or a pose change resets the tracks. Returns dt (s). */
static float check_frame(good_track_state_t *st, int64_t t_us, const good_pose3_t **T, good_track_stats_t *s)
{
    const good_track_config_t *cfg = st->cfg;
    float dt = 0.0f;
    if (*T != NULL && !pose_finite(*T)) {
        *T = NULL; /* this frame runs in the sensor frame */
        s->pose_invalid = true;
    }
    if (st->started) {
        if (s->pose_invalid || (*T != NULL) != st->had_pose) {
            s->reset_reason = 3;
        } else if (t_us < st->t_last_us) {
            s->reset_reason = 1;
        } else if ((double)(t_us - st->t_last_us) * 1e-6 > (double)cfg->max_gap_s) {
            s->reset_reason = 2;
        } else {
            dt = (float)((double)(t_us - st->t_last_us) * 1e-6);
            s->dt_zero = t_us == st->t_last_us;
        }
    }
    if (s->reset_reason != 0) {
        s->n_resets = 1;
        st->n_tracks = 0;
    }
    st->started = true;
    st->had_pose = *T != NULL;
    st->t_last_us = t_us;
    s->dt_s = dt;
    return dt;
}

static bool class_known(const good_object_t *o)
{
    return o->box.class_id >= 0 && o->box.class_id < GOOD_MAX_CLASSES;
}

/* A detection the tracker takes: a known class, a valid box, a finite score (else counted). */
static bool det_usable(const good_object_t *o, good_track_stats_t *s)
{
    bool ok = false;
    if (!class_known(o)) {
        s->drop_class++;
    } else if (!object_valid(o)) {
        s->drop_invalid++;
    } else {
        ok = true;
    }
    return ok;
}

/* Ingest: the valid detections in input order into det_src / det (tracker frame); over
 * GOOD_TRACK_MAX_DETS, the highest scores (good_select_top, scratch st->hu), still in input order.
 * Returns their number; *truncated when some were dropped. */
static int ingest(good_track_state_t *st, const good_object_t *in, size_t n_in, const good_pose3_t *T,
                  good_track_stats_t *s, bool *truncated)
{
    size_t q;
    size_t nd = 0;
    int j;
    for (q = 0; q < n_in; q++) {
        if (!det_usable(&in[q], s)) {
            /* counted */
        } else if (nd < (size_t)GOOD_TRACK_MAX_DETS && q <= (size_t)INT16_MAX) {
            st->det_src[nd] = (int16_t)q;
            nd++;
        } else {
            s->drop_capacity++; /* indices beyond int16 cannot be reported: counted as capacity */
        }
    }
    *truncated = s->drop_capacity > 0u;
    if (*truncated) {
        /* over capacity: select again among every valid detection that has an index */
        nd = 0;
        for (q = 0; (q < n_in) && (q <= (size_t)INT16_MAX); q++) {
            const good_object_t *o = &in[q];
            if (class_known(o) && object_valid(o)) {
                nd = good_select_top(st->hu, st->det_src, nd, GOOD_TRACK_MAX_DETS, o->box.score, (int16_t)q);
            }
        }
        good_select_input_order(st->det_src, nd);
    }
    for (j = 0; j < (int)nd; j++) {
        const good_box3d_t *b = &in[st->det_src[j]].box;
        if (T != NULL) {
            box_to_fixed(T, b, &st->det[j]);
        } else {
            st->det[j] = *b;
        }
        st->det[j].yaw = good_wrap_pi(st->det[j].yaw);
        st->det_trk[j] = -1;
    }
    return (int)nd;
}

good_status_t good_track_step(good_track_state_t *st, int64_t t_us, const good_object_t *in, size_t n_in,
                              const good_pose3_t *T_fixed_lidar, good_object_t *out, size_t out_cap,
                              size_t *n_out, good_track_stats_t *stats)
{
    good_track_stats_t s;
    const good_pose3_t *T = T_fixed_lidar;
    bool trunc_in = false;
    bool trunc_out;
    float dt;
    int nd;
    size_t k = 0;

    GOOD_ASSERT_OR_RETURN(st != NULL && n_out != NULL && (in != NULL || n_in == 0) &&
                              (out != NULL || out_cap == 0),
                          GOOD_ERR_INVAL);
    GOOD_ASSERT_OR_RETURN(st->cfg != NULL, GOOD_ERR_STATE);
    *n_out = 0;
    (void)memset(&s, 0, sizeof s);
    s.n_in = (uint32_t)(n_in > UINT32_MAX ? UINT32_MAX : n_in);

    dt = check_frame(st, t_us, &T, &s);              /* time and frame: may reset the tracks */
    nd = ingest(st, in, n_in, T, &s, &trunc_in);     /* valid detections, tracker frame */
    good_track_predict(st, dt);                      /* kf.c */
    good_track_associate(st, nd, &s);                /* assign.c, per class */
    good_track_update(st, in);                       /* kf.c */
    good_track_deaths(st, &s);                       /* life.c, then re-index the matches */
    good_track_births(st, in, nd, &s);               /* life.c */
    trunc_out = good_track_emit(st, in, nd, T, out, out_cap, &k, &s); /* emit.c */

    s.n_tracks = st->n_tracks;
    *n_out = k;
    if (stats != NULL) {
        *stats = s;
    }
    return (trunc_in || trunc_out) ? GOOD_NOTE_TRUNCATED : GOOD_OK;
}
