/* SPDX-License-Identifier: MIT */
#ifndef GOOD_TRACK_INTERNAL_H
#define GOOD_TRACK_INTERNAL_H
/* Library-private: the assignment solvers, exposed for tests and the benchmark. Not installed. */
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
#endif /* GOOD_TRACK_INTERNAL_H */
