/* SPDX-License-Identifier: MIT */
#ifndef GOOD_FUSER_INTERNAL_H
#define GOOD_FUSER_INTERNAL_H
/* Library-private: the phases of good_fuser_step, one concern per file. Not installed. Every function
 * takes an initialised fuser (f->cfg set) and the frame's counters s, which it adds to. */
#include "good/good_fuser.h"

/* ---- ingest.c: validation and capacity ---- */

/** Points used this frame: every k-th of in's points when there are more than max_points (counted in
 *  points_subsampled); *pt_stride receives the floats between two used points. @return their number */
size_t good_fuser_ingest_points(const good_fuser_config_t *cfg, const good_frame_t *in, size_t *pt_stride,
                                good_fuser_stats_t *s);

/** Valid 3D boxes of in into f->b3 / f->b3_idx, highest score first (at most max_boxes_3d), scores
 *  normalised, best-camera fields cleared. @return their number */
size_t good_fuser_ingest_3d(good_fuser_t *f, const good_frame_t *in, good_fuser_stats_t *s);

/** Valid 2D boxes of camera c into f->b2[c] / f->b2_idx[c], highest score first (at most max_boxes_2d),
 *  clipped to the image, scores normalised. @return their number */
size_t good_fuser_ingest_2d(good_fuser_t *f, uint8_t c, const good_frame_cam_t *fc, good_fuser_stats_t *s);

/* ---- associate.c: 3D-2D association ---- */

/** Every camera: its 2D boxes ingested, matched with the n3 3D boxes; each 3D box keeps its most
 *  confident camera (f->best_*). */
void good_fuser_match(good_fuser_t *f, const good_frame_t *in, size_t n3, good_fuser_stats_t *s);

/** The 2D accounting: f->used2d from the 3D boxes' best 2D boxes; n_matched_2d, n_unmatched_2d. */
void good_fuser_count_2d(good_fuser_t *f, size_t n3, good_fuser_stats_t *s);

/* ---- refined.c: matched objects ---- */

/** The matched 3D boxes, fused score, refined (ground: the grid, NULL for none), into out[0..out_cap).
 *  @return the objects written */
size_t good_fuser_refine(good_fuser_t *f, size_t n3, const good_ground_state_t *ground, good_object_t *out,
                         size_t out_cap, good_fuser_stats_t *s);

/* ---- kod.c: keep-or-delete ---- */

/** The unmatched 3D boxes kept (appended after out[0..k)) or deleted. @return the new count */
size_t good_fuser_kod(const good_fuser_t *f, const good_frame_t *in, size_t n3, good_object_t *out, size_t out_cap,
                      size_t k, good_fuser_stats_t *s);

/* ---- add_stage.c: cuboids for unmatched 2D boxes ---- */

/** Unmatched 2D boxes -> added cuboids, appended after out[0..k) (points: n_pts of in's points, pt_stride
 *  floats apart; ground: the grid, NULL for the plane). @return the new count */
size_t good_fuser_add(good_fuser_t *f, const good_frame_t *in, const good_ground_state_t *ground, size_t n_pts,
                      size_t pt_stride, good_object_t *out, size_t out_cap, size_t k, good_fuser_stats_t *s);
#endif /* GOOD_FUSER_INTERNAL_H */
