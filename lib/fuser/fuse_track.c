/* SPDX-License-Identifier: MIT */
/* One frame through the fuser and then the tracker (good_fuser_track_step): the glue of every
 * application, in one place. */
#include <string.h>

#include "good/good_fuser.h"
#include "good_core_internal.h"

/* The tracker over the fused objects; res says what became of them. */
static void track_fused(good_fuser_t *f, good_track_state_t *tracker, const good_frame_t *in,
                        const good_pose3_t *T_fixed_lidar, good_object_t *fused, good_object_t *tracked,
                        size_t tracked_cap, good_fuser_track_result_t *res, good_track_stats_t *tstats)
{
    int64_t (*const clock_us)(void *ctx) = f->cfg->clock_us;
    const int64_t t0 = (clock_us != NULL) ? clock_us(f->cfg->clock_ctx) : 0;
    size_t n_tracked = 0u;
    res->track_status = good_track_step(tracker, in->t_us, fused, res->n_fused, T_fixed_lidar, tracked, tracked_cap,
                                        &n_tracked, tstats);
    if (clock_us != NULL) {
        res->t_track_us = clock_us(f->cfg->clock_ctx) - t0;
    }
    if (res->track_status >= GOOD_OK) {
        res->objs = tracked;
        res->n_objs = n_tracked;
        res->tracked = true;
    }
}

good_status_t good_fuser_track_step(good_fuser_t *f, good_track_state_t *tracker, const good_frame_t *in,
                                    const good_pose3_t *T_fixed_lidar, good_object_t *fused, size_t fused_cap,
                                    good_object_t *tracked, size_t tracked_cap, good_fuser_track_result_t *res,
                                    good_fuser_stats_t *fstats, good_track_stats_t *tstats)
{
    size_t n_fused = 0u;
    good_status_t st;
    GOOD_ASSERT_OR_RETURN((f != NULL) && (f->cfg != NULL) && (in != NULL) && (res != NULL), GOOD_ERR_INVAL);
    (void)memset(res, 0, sizeof *res);
    if (tstats != NULL) {
        (void)memset(tstats, 0, sizeof *tstats);
    }
    res->objs = fused;
    res->fuse_status = good_fuser_step(f, in, fused, fused_cap, &n_fused, fstats);
    st = res->fuse_status;
    if (st >= GOOD_OK) {
        res->n_objs = n_fused;
        res->n_fused = n_fused;
        if (tracker != NULL) {
            track_fused(f, tracker, in, T_fixed_lidar, fused, tracked, tracked_cap, res, tstats);
            if ((res->track_status < GOOD_OK) || (st == GOOD_OK)) {
                st = res->track_status; /* the first error, else the fuser's note, else the tracker's */
            }
        }
    }
    return st;
}
