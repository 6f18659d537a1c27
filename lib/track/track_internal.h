/* SPDX-License-Identifier: MIT */
#ifndef GOOD_TRACK_INTERNAL_H
#define GOOD_TRACK_INTERNAL_H
/* Library-private: the phases of good_track_step (one file each) and the assignment solvers, exposed for
 * tests and the benchmark. Not installed. Every function takes an initialised state (st->cfg set). */
#include "good/good_track.h"

/**
 * Assign rows to columns of the nr x nc row-major affinity matrix A (nr <= GOOD_MAX_TRACKS,
 * nc <= GOOD_TRACK_MAX_DETS, or the transpose), maximising affinity: greedy (highest first among
 * entries >= thr) or Hungarian (maximum total over all entries, then pairs below thr dropped).
 * row_to_col[i] receives the column of row i or -1. Uses st's workspace (not its tracks).
 */
void good_track_solve(good_track_state_t *st, const float *A, int nr, int nc, float thr, int assign,
                      int16_t *row_to_col);

/** Affinity of track box a and detection b under class config k (pairs that cannot reach k->threshold may
 *  get the metric's floor instead of their value; pairs that can get their exact value). */
float good_track_affinity(const good_track_class_config_t *k, const good_box3d_t *a, const good_box3d_t *b);

/** The speed limit of class config k in this frame (m/s): max_speed_mps, plus ego_speed_max_mps when the frame has
 *  no pose (relative velocities); 0 when off. */
float good_track_speed_limit(const good_track_state_t *st, const good_track_class_config_t *k);

/** Fold the detection b (tracker frame) at time t_us into track t's running means and last-hit record (the
 *  first hit when t->hits == 1). */
void good_track_note_hit(good_track_t *t, const good_box3d_t *b, int64_t t_us);

/* ---- kf.c: the Kalman filter ---- */

/** The box of track t from its state (sizes at least 1 mm, yaw wrapped; score and class of its last
 *  detection), in the tracker frame. */
void good_track_kf_box(const good_track_t *t, good_box3d_t *b);

/** Start track t's filter at box b: x from the box, zero velocity, P = diag(p0_*). */
void good_track_kf_init(const good_track_config_t *cfg, good_track_t *t, const good_box3d_t *b);

/** Predict phase: every track dt (s) ahead, one frame older and one more miss; trk_det cleared. */
void good_track_predict(good_track_state_t *st, float dt);

/** Update phase: every track with a detection (trk_det) updated by it (re-initialised on a non-finite
 *  result), its hits, misses, last object (from in) and confirmation. */
void good_track_update(good_track_state_t *st, const good_object_t *in);

/* ---- assign.c: association ---- */

/** Association phase: tracks and the n_det detections of st->det, class by class; sets trk_det / det_trk
 *  and counts n_matched, n_matched_fallback in s. */
void good_track_associate(good_track_state_t *st, int n_det, good_track_stats_t *s);

/* ---- life.c: deaths and births ---- */

/** Death phase: tracks missed max_age times go (counted); the others are packed and det_trk re-indexed. */
void good_track_deaths(good_track_state_t *st, good_track_stats_t *s);

/** Birth phase: unmatched detections start tracks, highest score first; when the tracks are full the
 *  weakest one without a detection this frame is evicted, or the birth refused (det_trk = -2). */
void good_track_births(good_track_state_t *st, const good_object_t *in, int n_det, good_track_stats_t *s);

/* ---- emit.c: output ---- */

/** Output phase: the n_det detections (objects of in) in input order, then the coasting tracks, into
 *  out[0..out_cap); boxes in the sensor frame (T: pose of the frame, NULL for none). Over out_cap the
 *  lowest final scores go (good_select_top; counted in drop_output). *n_out receives the count.
 *  @return true when something did not fit */
bool good_track_emit(good_track_state_t *st, const good_object_t *in, int n_det, const good_pose3_t *T,
                     good_object_t *out, size_t out_cap, size_t *n_out, good_track_stats_t *s);
#endif /* GOOD_TRACK_INTERNAL_H */
