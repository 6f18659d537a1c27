/* SPDX-License-Identifier: MIT */
#ifndef GOOD_TOOLS_LCM_FAULT_H
#define GOOD_TOOLS_LCM_FAULT_H
/*
 * Fault injection on an LCM event stream (good-replay --fault SPEC, repeatable).
 * Each input event goes through lcm_fault_feed, which passes it on, drops it,
 * rewrites it, holds it back (late, out of order) or adds events (a new
 * calibration). Times in SPEC are seconds of sensor time from the first
 * sensor message of the log (KITTI: frame f at f / 10 s).
 *
 *   drop-cam=C@T0-T1     camera C's 2D messages (C a number or "all") in [T0, T1)
 *   drop-lidar@T0-T1     the 3D and points messages in [T0, T1)
 *   late-2d=MS@T0-T1     2D messages in [T0, T1) received MS ms later (delivered in receive-time order)
 *   reorder-2d@T0-T1     2D messages in [T0, T1) swapped in pairs (each pair's later image comes first)
 *   time-jump=S@T        sensor times from T on moved by S seconds (S < 0: backwards)
 *   calib-change=DEG@T   from T on, the calibration's extrinsic turned DEG about the LiDAR z axis (a new
 *                        calibration message is sent at T; the log's later ones are turned too)
 *   calib-bad@T          at T, a calibration whose extrinsic rotation is scaled by 2 (finite, so the
 *                        transport takes it; the fuser must refuse it and keep the previous one)
 *   nan-frame@T          the sweep at T (its 3D, 2D and points messages): every float NaN
 *
 * Tool-side code: it allocates (copies of held events); good-replay measures the
 * heap of the fusion path only.
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define LCM_FAULT_MAX 8
#define LCM_FAULT_MAX_HELD 64

typedef enum lcm_fault_kind {
    FAULT_DROP_CAM = 1,
    FAULT_DROP_LIDAR,
    FAULT_LATE_2D,
    FAULT_REORDER_2D,
    FAULT_TIME_JUMP,
    FAULT_CALIB_CHANGE,
    FAULT_NAN_FRAME,
    FAULT_CALIB_BAD
} lcm_fault_kind_t;

typedef struct lcm_fault_spec {
    int kind;         /* lcm_fault_kind_t */
    int cam;          /* drop-cam: camera, -1 all */
    double value;     /* late-2d ms, time-jump s, calib-change degrees */
    int64_t t0, t1;   /* [t0, t1) us from the log's first sensor time; t1 = INT64_MAX: to the end */
    uint64_t hits;    /* messages it changed */
    bool fired;       /* calib-change: the new calibration was sent */
} lcm_fault_spec_t;

typedef struct lcm_fault_held {
    int64_t release_ts; /* receive time it goes out at (late-2d); INT64_MAX: after the next 2D (reorder) */
    char *channel;
    void *data;
    size_t len;
} lcm_fault_held_t;

/* emit one event (receive time ts) downstream; non-zero stops the stream */
typedef int (*lcm_fault_emit_fn)(void *ctx, int64_t ts, const char *channel, const void *data, size_t len);

typedef struct lcm_fault {
    lcm_fault_spec_t spec[LCM_FAULT_MAX];
    int n;
    bool have_t0;
    int64_t t0_us;          /* the first sensor time of the log */
    int64_t nan_sweep_t;    /* nan-frame: the sweep time chosen (INT64_MIN: not yet) */
    lcm_fault_held_t held[LCM_FAULT_MAX_HELD];
    int n_held;
    uint64_t n_in, n_out, n_dropped, n_added;
    unsigned char *buf;     /* re-encode buffer */
    void *msg;              /* decode scratch */
    void *held_calib;       /* calib-change: the last calibration before T */
} lcm_fault_t;

void lcm_fault_init(lcm_fault_t *f);
/* --fault SPEC at argv[*i]: 1 taken (*i advanced), 0 not ours, -1 bad SPEC (message printed) */
int lcm_fault_arg(lcm_fault_t *f, int argc, char **argv, int *i);
void lcm_fault_usage(FILE *out);
/* One input event through the faults; what results goes to emit. */
int lcm_fault_feed(lcm_fault_t *f, int64_t ts, const char *channel, const void *data, size_t len,
                   lcm_fault_emit_fn emit, void *ctx);
/* End of input: the held events go out. */
int lcm_fault_finish(lcm_fault_t *f, lcm_fault_emit_fn emit, void *ctx);
/* One line per fault: what it changed. */
void lcm_fault_print(const lcm_fault_t *f, FILE *out);
void lcm_fault_free(lcm_fault_t *f);

#endif
