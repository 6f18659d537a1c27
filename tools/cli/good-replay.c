/* SPDX-License-Identifier: MIT */
/*
 * good-replay: the fusion over an LCM log (stable command line).
 *
 *   good-replay IN.lcmlog OUT.lcmlog [stage switches, as good-kitti] [--det3d NAME] [--config FILE]... [--print-config]
 *               [--realtime] [--progress] [--timings] [--cameras N] [--window-us W] [--timeout-us T]
 *               [--can-log FILE] [--can IFACE] [--can-fd] (CAN output of the objects, tools/common/can_out.h)
 *               [--fault SPEC]... (fault injection, tools/common/lcm_fault.h) [--check]
 *
 * Reads the log's events in order and gives each to the io_lcm binding with
 * the event's timestamp as its receive time (so the frame assembly, timeouts
 * included, is the same on every run), fuses every frame the collector
 * emits, runs the tracker after the fuser (--no-track: off), and writes the
 * objects (GOOD_OBJECTS) and diagnostics (GOOD_DIAG) to OUT, with the
 * calibration events the fuser took copied through. Deterministic: the same log gives the
 * same output bytes; --timings adds the stage timings to the diagnostics
 * (which then differ run to run). As fast as it can; --realtime paces the
 * events at their recorded times. A throughput summary (frames per second,
 * share of time in read, decode, fusion, encode + write) goes to stderr.
 * --det3d NAME selects that detector's defaults, as in good-kitti; --config FILE the configuration
 * (docs/CONFIG.md: the fuser, tracker, frame assembly and CAN keys), --print-config prints it.
 * A run that fused no frame exits 1 (saying what was read).
 * --fault SPEC (repeatable) rewrites the event stream before the ingest: camera or LiDAR
 * dropout, late or out-of-order 2D messages, sensor time jumps, a calibration change, an
 * all-NaN sweep (tools/common/lcm_fault.h). --check verifies, and prints, that nothing was lost
 * and the fusion path stayed off the heap: every frame's accounting identities (fuser and
 * tracker), every accepted 3D and 2D message fused or counted (good_lcm.h), and zero heap
 * calls inside ingest, frame assembly, fuser and tracker (the heap guard of tests/support);
 * exit 1 if one fails.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime, nanosleep */
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "good/good_lcm.h"
#include "good/good_fuser.h"
#include "good/good_track.h"
#include "can_out.h"
#include "cli_args.h"
#include "fuse_cli.h"
#include "heap_guard.h"
#include "lcm_fault.h"
#include "lcm_read.h"
#include "lcm_log.h"
#include "tool_clock.h"

/* Everything one replay owns (static storage: the states are large). */
typedef struct replay {
    fuse_cli_t opt;
    can_out_t can;          /* --can-log FILE / --can IFACE: the final objects as CAN frames */
    good_fuser_t fuser;
    good_track_state_t tracker;
    good_lcm_collector_config_t ccfg;
    good_lcm_collector_t col;
    good_lcm_io_t io;
    void *fuser_ws, *col_ws;
    uint32_t calib_seq;     /* the calibration the fuser was initialised with (0: none yet) */
    good_calib_t calib_used; /* ... and its values */
    uint32_t calib_tried;   /* the last calibration given to use_calib */
    uint64_t calib_refused; /* calibrations the fuser refused */
    bool timings;
    bool check;             /* --check */
    lcm_fault_t fault;      /* --fault */
    lcm_eventlog_t *out;
    /* --check: message accounting and the heap of the fusion path */
    uint64_t acc3d, acc2d, cams_fused, heap_calls, check_failures;
    int64_t last_event_ts;
    /* totals */
    uint64_t frames, objects, no_calib, fuse_errors, scans;
    good_fuser_stats_t tot;   /* a few summed fields */
    int64_t t_read, t_decode, t_fuse, t_track, t_encode;
} replay_t;

static replay_t g_r;

/* (Re)initialise the fuser for a new calibration (the tracker only at the first: the tracks, in the LiDAR
 * frame, stay valid). A calibration the fuser refuses leaves the previous one in use (counted). */
static int use_calib(replay_t *r, const good_calib_t *calib, uint32_t seq)
{
    good_status_t st;
    size_t ws_bytes = good_fuser_workspace_bytes(&r->opt.cfg);
    if (r->fuser_ws == NULL && ws_bytes > 0u && posix_memalign(&r->fuser_ws, 16, ws_bytes) != 0) {
        r->fuser_ws = NULL;
    }
    if (r->fuser_ws == NULL) {
        fprintf(stderr, "good-replay: no fuser workspace (%zu bytes)\n", ws_bytes);
        return -1;
    }
    if (r->calib_seq != 0u) {
        good_fuser_deinit(&r->fuser);
    }
    if ((st = good_fuser_init(&r->fuser, &r->opt.cfg, calib)) < 0 ||
        (st = good_fuser_set_workspace(&r->fuser, r->fuser_ws, ws_bytes)) < 0) {
        r->calib_refused++;
        fprintf(stderr, "good-replay: calibration %u refused by the fuser (%s)%s\n", seq, good_status_str(st),
                r->calib_seq != 0u ? ": the previous one stays" : "");
        if (r->calib_seq == 0u) {
            return 0; /* frames wait for a valid calibration (counted as before a calibration) */
        }
        if (good_fuser_init(&r->fuser, &r->opt.cfg, &r->calib_used) < 0 ||
            good_fuser_set_workspace(&r->fuser, r->fuser_ws, ws_bytes) < 0) {
            return -1;
        }
        return 0;
    }
    if (r->opt.track && r->calib_seq == 0u && (st = good_track_init(&r->tracker, &r->opt.track_cfg)) < 0) {
        fprintf(stderr, "good-replay: good_track_init: %s\n", good_status_str(st));
        return -1;
    }
    r->ccfg.n_cameras = calib->n_cameras; /* the collector waits for the cameras of this calibration */
    r->calib_used = *calib;
    r->calib_seq = seq;
    return 0;
}

/* The accounting identities of good_fuser.h for one frame, and its input counts. */
static bool fuse_identities_hold(const good_fuser_stats_t *s, const good_frame_t *f)
{
    size_t n2 = 0;
    int c;
    for (c = 0; c < GOOD_MAX_CAMERAS; c++) {
        n2 += f->cam[c].n_boxes;
    }
    return s->n_in_3d == f->n_boxes3d && s->n_in_2d == n2 && good_fuser_stats_consistent(s);
}

/* One emitted frame: fuse, the post-fuser steps, encode, write. */
static int on_frame(replay_t *r, const good_frame_t *f, const good_lcm_collector_info_t *info, int64_t ts)
{
    static good_object_t fused[GOOD_MAX_OBJECTS];
    static good_object_t tracked[GOOD_TRACK_MAX_DETS + GOOD_MAX_TRACKS];
    const good_object_t *objs = fused;
    good_fuser_stats_t s;
    good_fuser_track_result_t res;
    good_track_stats_t tst;
    good_lcm_diag_t d;
    const void *data;
    size_t n = 0, len;
    int64_t t0, t1, t2, t3;
    good_status_t st;
    if (r->check) {
        r->cams_fused += (uint64_t)__builtin_popcount(info->cameras_present);
    }
    if (r->calib_seq == 0u) {
        r->no_calib++; /* nothing to fuse with before the first calibration */
        return 0;
    }
    t0 = tool_clock_us(NULL);
    if (r->check) {
        good_heap_guard_begin();
    }
    /* fuse, then the tracker (tracked boxes replace their detections); with a pose stream (GOOD_POSE) the
     * tracker runs in its fixed frame, a frame without a usable pose in the sensor frame (counted) */
    {
        good_pose3_t T;
        const good_pose3_t *Tp =
            good_lcm_poses_at(good_lcm_io_poses(&r->io), f->t_us, &T) == GOOD_OK ? &T : NULL;
        (void)good_fuser_track_step(&r->fuser, r->opt.track ? &r->tracker : NULL, f, Tp, fused, GOOD_MAX_OBJECTS,
                                    tracked, sizeof tracked / sizeof tracked[0], &res, &s, &tst);
    }
    st = res.fuse_status;
    objs = res.objs;
    n = res.n_objs;
    t1 = tool_clock_us(NULL) - res.t_track_us; /* the tracker's time by the fuser's clock (set below) */
    if (st < 0) {
        r->fuse_errors++;
        memset(&s, 0, sizeof s);
    }
    if (r->check && res.tracked && (tst.n_in != res.n_fused || !good_track_stats_consistent(&tst, n))) {
        fprintf(stderr, "good-replay: check: frame %lld: tracker accounting broken\n", (long long)f->t_us);
        r->check_failures++;
    }
    if (r->check) {
        const good_heap_counts_t hc = good_heap_guard_end();
        r->heap_calls += good_heap_calls(&hc);
        if (st < 0 || !fuse_identities_hold(&s, f)) {
            fprintf(stderr, "good-replay: check: frame %lld: fuser accounting broken\n", (long long)f->t_us);
            r->check_failures++;
        }
    }
    if (st >= 0 && can_out_frame(&r->can, objs, n, f->t_us) < 0) {
        return -1; /* the CAN log could not be written (a full bus queue is counted, not an error) */
    }
    t2 = tool_clock_us(NULL);
    if (good_lcm_io_encode_objects(&r->io, f->t_us, info->sweep_id, info->cameras_present, objs, n, &data, &len) < 0 ||
        lcm_log_put(r->out, ts, r->io.cfg.ch_objects, data, len) != 0) {
        return -1;
    }
    memset(&d, 0, sizeof d);
    d.t_us = f->t_us;
    d.sweep_id = info->sweep_id;
    d.info = info;
    if (!r->timings) { /* the fuser's clock runs for the time split below; the log stays deterministic */
        s.t_ground_us = s.t_match_us = s.t_refine_us = s.t_add_us = s.t_total_us = 0;
    }
    d.stats = &s;
    d.n_points = (uint32_t)f->n_points;
    d.rx_gaps = -1;
    if (r->timings) {
        d.t_decode_us = good_lcm_io_take_decode_us(&r->io);
        d.t_encode_us = tool_clock_us(NULL) - t2;
    }
    if (good_lcm_io_encode_diag(&r->io, &d, &data, &len) < 0 ||
        lcm_log_put(r->out, ts, r->io.cfg.ch_diag, data, len) != 0) {
        return -1;
    }
    t3 = tool_clock_us(NULL);
    r->t_fuse += t1 - t0;
    r->t_track += t2 - t1;
    r->t_encode += t3 - t2;
    r->frames++;
    r->objects += n;
    r->scans += f->n_points > 0u;
    r->tot.n_in_3d += s.n_in_3d;
    r->tot.n_in_2d += s.n_in_2d;
    r->tot.n_matched += s.n_matched;
    r->tot.n_deleted += s.n_deleted;
    r->tot.n_cameras_missing += s.n_cameras_missing;
    return 0;
}

static int drain(replay_t *r, int64_t now, bool flush, int64_t ts)
{
    good_frame_t f;
    good_lcm_collector_info_t info;
    bool ready = true;
    while (ready) {
        if (r->check) {
            good_heap_guard_begin();
        }
        if (flush) {
            (void)good_lcm_collector_flush(&r->col, &f, &info, &ready);
        } else {
            (void)good_lcm_collector_pop(&r->col, now, &f, &info, &ready);
        }
        if (r->check) {
            const good_heap_counts_t hc = good_heap_guard_end();
            r->heap_calls += good_heap_calls(&hc);
        }
        if (ready && on_frame(r, &f, &info, ts) != 0) {
            return -1;
        }
    }
    return 0;
}

/* One event (after the faults): ingest, a new calibration, the frames that are ready. */
static int process_event(void *ctx, int64_t ts, const char *channel, const void *data, size_t len)
{
    replay_t *r = (replay_t *)ctx;
    good_status_t st;
    uint32_t seq;
    int64_t t0 = tool_clock_us(NULL);
    if (r->check) {
        good_heap_guard_begin();
    }
    st = good_lcm_io_ingest(&r->io, channel, data, len, ts);
    if (r->check) {
        const good_heap_counts_t hc = good_heap_guard_end();
        r->heap_calls += good_heap_calls(&hc);
        if (st != GOOD_ERR_RANGE && strcmp(channel, r->io.cfg.ch_det3d) == 0) r->acc3d++;
        if (st != GOOD_ERR_RANGE && strcmp(channel, r->io.cfg.ch_det2d) == 0) r->acc2d++;
    }
    r->t_decode += tool_clock_us(NULL) - t0;
    r->last_event_ts = ts;
    if (strcmp(channel, r->io.cfg.ch_calib) == 0) {
        const good_calib_t *c = good_lcm_io_calib(&r->io, &seq);
        if (c != NULL && seq != r->calib_seq && seq != r->calib_tried) {
            r->calib_tried = seq;
            if (use_calib(r, c, seq) != 0) {
                return -1;
            }
        }
        /* copied through when the fuser runs with it (lcm2kitti converts the boxes with it) */
        if (c != NULL && seq == r->calib_seq && lcm_log_put(r->out, ts, channel, data, len) != 0) {
            return -1;
        }
    }
    if (drain(r, ts, false, ts) != 0) {
        fprintf(stderr, "good-replay: write failed\n");
        return -1;
    }
    return 0;
}

static void usage(FILE *f)
{
    fputs("usage: good-replay IN.lcmlog OUT.lcmlog [--realtime] [--progress] [--timings] [--det3d NAME]\n"
          "                   [--cameras N] [--window-us W] [--timeout-us T]\n"
          "  (--cameras, --window-us, --timeout-us: the keys collector.n_cameras, .window_us, .timeout_us)\n", f);
    fuse_cli_usage(f);
    can_out_usage(f);
    lcm_fault_usage(f);
    fputs("  --check: every frame's accounting, every message fused or counted, no heap in the fusion path\n"
          "exit codes: 0 ok, 1 runtime error (a log unreadable or unwritable, no frame fused, a --check failed),\n"
          "  2 usage\n",
          f);
}

int main(int argc, char **argv)
{
    replay_t *r = &g_r;
    const char *in_path = NULL, *out_path = NULL;
    lcm_eventlog_t *in;
    static lcm_read_t rd; /* the strict reader of IN (tools/common/lcm_read.h) */
    int i, realtime = 0, progress = 0, quiet, bad_log = 0;
    long in_size = 0;
    int64_t wall0, ts0 = 0, last_ts = 0, next_progress, t_start;
    uint64_t n_events = 0;
    good_status_t st;

    cli_set_prog("good-replay");
    if (cli_std_flags(argc, argv, usage)) {
        return CLI_EXIT_OK;
    }
    if ((i = fuse_cli_init(&r->opt, argc, argv)) != 0) {
        return i;
    }
    can_out_init(&r->can);
    lcm_fault_init(&r->fault);
    good_lcm_collector_config_default(&r->ccfg);
    r->opt.can_cfg = &r->can.cfg; /* the can.* and collector.* keys */
    r->opt.col_cfg = &r->ccfg;
    if ((i = fuse_cli_config(&r->opt, argc, argv)) != 0) {
        return i;
    }
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int k = fuse_cli_arg(&r->opt, argc, argv, &i);
#define ARG(name) (strcmp(a, name) == 0 && v != NULL && (i++, 1))
        if (k > 0) continue;
        if (k < 0) return CLI_EXIT_USAGE;
        if ((k = lcm_fault_arg(&r->fault, argc, argv, &i)) != 0) {
            if (k < 0) return CLI_EXIT_USAGE;
            continue;
        }
        if ((k = can_out_arg(&r->can, argc, argv, &i)) != 0) {
            if (k < 0) return CLI_EXIT_USAGE;
            continue;
        }
        if (strcmp(a, "--realtime") == 0) realtime = 1;
        else if (strcmp(a, "--progress") == 0) progress = 1;
        else if (strcmp(a, "--timings") == 0) r->timings = true;
        else if (strcmp(a, "--check") == 0) r->check = true;
        else if (ARG("--det3d")) (void)v; /* defaults taken by fuse_cli_init */
        else if (ARG("--cameras")) { if (fuse_cli_set(&r->opt, a, "collector.n_cameras", v) != 0) return CLI_EXIT_USAGE; }
        else if (ARG("--window-us")) { if (fuse_cli_set(&r->opt, a, "collector.window_us", v) != 0) return CLI_EXIT_USAGE; }
        else if (ARG("--timeout-us")) { if (fuse_cli_set(&r->opt, a, "collector.timeout_us", v) != 0) return CLI_EXIT_USAGE; }
        else if (a[0] != '-' && in_path == NULL) in_path = a;
        else if (a[0] != '-' && out_path == NULL) out_path = a;
        else if (strcmp(a, "--det3d") == 0 || strcmp(a, "--cameras") == 0 || strcmp(a, "--window-us") == 0 ||
                 strcmp(a, "--timeout-us") == 0) return cli_missing(a);
        else return cli_unknown(a);
#undef ARG
    }
    quiet = r->opt.quiet;
    if ((i = fuse_cli_done(&r->opt, "good-replay")) >= 0) {
        return i;
    }
    if (in_path == NULL || out_path == NULL) {
        fprintf(stderr, "good-replay: needs IN.lcmlog and OUT.lcmlog (see --help)\n");
        return CLI_EXIT_USAGE;
    }
    /* the fuser's clock always (good_fuser_track_step times the tracker with it); its stage timings reach
     * the diagnostics only with --timings */
    r->opt.cfg.clock_us = tool_clock_us;
    if (r->timings) {
        r->io.clock_us = tool_clock_us;
    }
    r->col_ws = malloc(good_lcm_collector_workspace_bytes(&r->ccfg) + 1u);
    if (r->col_ws == NULL || (st = good_lcm_collector_init(&r->col, &r->ccfg, r->col_ws,
                                                       good_lcm_collector_workspace_bytes(&r->ccfg))) < 0 ||
        (st = good_lcm_io_init(&r->io, NULL, &r->col)) < 0) {
        fprintf(stderr, "good-replay: bad collector settings\n");
        return 2;
    }
    if (r->timings) {
        r->io.clock_us = tool_clock_us; /* io_init cleared it */
    }
    if (can_out_open(&r->can) < 0) {
        return 1;
    }
    in = lcm_eventlog_create(in_path, "r");
    if (in == NULL) {
        perror(in_path);
        return 1;
    }
    if (fseek(in->f, 0, SEEK_END) == 0) {
        in_size = ftell(in->f);
        fseek(in->f, 0, SEEK_SET);
    }
    cli_set_prog("good-replay"); /* lcm_read's messages */
    if (lcm_read_init(&rd, in->f, in_path) != 0) {
        return 1;
    }
    r->out = lcm_eventlog_create(out_path, "w");
    if (r->out == NULL) {
        perror(out_path);
        return 1;
    }
    progress = progress || (!quiet && isatty(2));
    wall0 = t_start = tool_clock_us(NULL);
    next_progress = wall0 + 2000000;
    for (;;) {
        const lcm_eventlog_event_t *ev;
        int k;
        int64_t t0 = tool_clock_us(NULL), t1;
        /* an empty, truncated or garbled log: the events before it are fused and written, the exit is 1 */
        k = lcm_read_next(&rd, &ev);
        t1 = tool_clock_us(NULL);
        r->t_read += t1 - t0;
        if (k <= 0) {
            bad_log = k < 0;
            break;
        }
        n_events++;
        if (n_events == 1u) {
            ts0 = ev->timestamp;
        }
        if (realtime) {
            const int64_t due = wall0 + (ev->timestamp - ts0), now = tool_clock_us(NULL);
            if (due > now) {
                struct timespec d;
                d.tv_sec = (time_t)((due - now) / 1000000);
                d.tv_nsec = (long)((due - now) % 1000000) * 1000L;
                nanosleep(&d, NULL);
            }
        }
        last_ts = ev->timestamp;
        if (r->fault.n > 0) {
            k = lcm_fault_feed(&r->fault, ev->timestamp, ev->channel, ev->data, (size_t)ev->datalen, process_event, r);
        } else {
            k = process_event(r, ev->timestamp, ev->channel, ev->data, (size_t)ev->datalen);
        }
        if (k != 0) {
            return 1;
        }
        if (progress && tool_clock_us(NULL) >= next_progress) {
            const double s = (double)(tool_clock_us(NULL) - t_start) * 1e-6;
            fprintf(stderr, "good-replay: %llu frames, %.0f%% of the log, %.0f frames/s\n",
                    (unsigned long long)r->frames, in_size > 0 ? 100.0 * (double)ftell(in->f) / (double)in_size : 0.0,
                    (double)r->frames / s);
            next_progress += 2000000;
        }
    }
    if (r->fault.n > 0 && lcm_fault_finish(&r->fault, process_event, r) != 0) {
        return 1;
    }
    if (r->fault.n > 0) {
        last_ts = r->last_event_ts;
    }
    if (drain(r, 0, true, last_ts) != 0) {
        fprintf(stderr, "good-replay: write failed\n");
        return 1;
    }
    lcm_read_free(&rd);
    lcm_eventlog_destroy(in);
    lcm_eventlog_destroy(r->out);
    {
        const good_lcm_counters_t *c = good_lcm_collector_counters(&r->col);
        const double wall_s = (double)(tool_clock_us(NULL) - t_start) * 1e-6;
        const double busy = (double)(r->t_read + r->t_decode + r->t_fuse + r->t_track + r->t_encode);
        if (!quiet) {
            fprintf(stderr,
                    "good-replay: %llu events, %llu frames (%llu with points), %llu objects, %.3f s: %.0f frames/s\n"
                    "  time: read %.1f%%  decode %.1f%%  fusion %.1f%%  track %.1f%%  encode+write %.1f%% "
                    "(of %.3f s in these steps)\n"
                    "  ingest: invalid %llu  unknown channel %llu  late %llu  duplicate %llu  out of order %llu  "
                    "unmatched 2D %llu  overflow %llu  timeout %llu  cameras missing %llu  points incomplete %llu\n"
                    "  frames before a calibration %llu, calibrations refused %llu, fuser errors %llu, clock resets %llu\n",
                    (unsigned long long)n_events, (unsigned long long)r->frames, (unsigned long long)r->scans,
                    (unsigned long long)r->objects, wall_s, wall_s > 0.0 ? (double)r->frames / wall_s : 0.0,
                    busy > 0 ? 100.0 * (double)r->t_read / busy : 0.0,
                    busy > 0 ? 100.0 * (double)r->t_decode / busy : 0.0,
                    busy > 0 ? 100.0 * (double)r->t_fuse / busy : 0.0,
                    busy > 0 ? 100.0 * (double)r->t_track / busy : 0.0,
                    busy > 0 ? 100.0 * (double)r->t_encode / busy : 0.0, busy * 1e-6,
                    (unsigned long long)c->drop_invalid, (unsigned long long)c->drop_unknown_channel,
                    (unsigned long long)c->drop_late, (unsigned long long)c->drop_duplicate,
                    (unsigned long long)c->n_out_of_order, (unsigned long long)c->drop_unmatched_2d,
                    (unsigned long long)(c->drop_overflow + c->drop_points_orphan), (unsigned long long)c->n_timeout,
                    (unsigned long long)c->n_cameras_missing, (unsigned long long)c->n_points_incomplete,
                    (unsigned long long)r->no_calib, (unsigned long long)r->calib_refused,
                    (unsigned long long)r->fuse_errors, (unsigned long long)c->n_time_resets);
        }
    }
    if (!quiet) {
        const good_lcm_pose_counters_t *pc = good_lcm_poses_counters(good_lcm_io_poses(&r->io));
        if (pc->n_rx > 0u) {
            fprintf(stderr,
                    "  poses: %llu received, invalid %llu, late %llu; frames: exact %llu, interpolated %llu, nearest "
                    "%llu, without a pose %llu (tracked in the sensor frame)\n",
                    (unsigned long long)pc->n_rx, (unsigned long long)pc->drop_invalid,
                    (unsigned long long)pc->drop_late, (unsigned long long)pc->n_exact,
                    (unsigned long long)pc->n_interpolated, (unsigned long long)pc->n_nearest,
                    (unsigned long long)pc->n_missing);
        }
        can_out_print_stats(&r->can, stderr);
        lcm_fault_print(&r->fault, stderr);
    }
    if (r->check) {
        const good_lcm_counters_t *c = good_lcm_collector_counters(&r->col);
        const bool ok3 = r->acc3d == c->n_frames + c->drop_overflow;
        const bool ok2 = r->acc2d == r->cams_fused + c->drop_unmatched_2d + c->drop_2d_in_evicted;
        fprintf(stderr,
                "good-replay: check: 3D messages accepted %llu = fused %llu + evicted %llu: %s\n"
                "good-replay: check: 2D messages accepted %llu = fused %llu + unmatched %llu + in evicted frames %llu: "
                "%s\n"
                "good-replay: check: frames with broken accounting %llu; heap calls in ingest, assembly, fuser and "
                "tracker %llu; clock resets %llu: %s\n",
                (unsigned long long)r->acc3d, (unsigned long long)c->n_frames, (unsigned long long)c->drop_overflow,
                ok3 ? "ok" : "FAILED", (unsigned long long)r->acc2d, (unsigned long long)r->cams_fused,
                (unsigned long long)c->drop_unmatched_2d, (unsigned long long)c->drop_2d_in_evicted,
                ok2 ? "ok" : "FAILED", (unsigned long long)r->check_failures, (unsigned long long)r->heap_calls,
                (unsigned long long)c->n_time_resets,
                r->check_failures == 0u && r->heap_calls == 0u ? "ok" : "FAILED");
        if (!ok3 || !ok2 || r->check_failures != 0u || r->heap_calls != 0u) {
            r->fuse_errors++; /* exit 1 */
        }
    }
    lcm_fault_free(&r->fault);
    if (can_out_close(&r->can) < 0) {
        return 1;
    }
    if (r->calib_seq != 0u) {
        good_fuser_deinit(&r->fuser);
    }
    free(r->fuser_ws);
    free(r->col_ws);
    if (r->frames == 0u && !bad_log) { /* a bad log has had its message from the reader */
        const good_lcm_counters_t *c = good_lcm_collector_counters(&r->col);
        fprintf(stderr, "good-replay: fused 0 frames: read %llu events (%llu messages ingested, %llu invalid, %llu "
                        "on unknown channels, %llu calibrations), %llu frames assembled, %llu before a calibration\n",
                (unsigned long long)n_events, (unsigned long long)c->rx_messages,
                (unsigned long long)c->drop_invalid, (unsigned long long)c->drop_unknown_channel,
                (unsigned long long)c->n_calib, (unsigned long long)c->n_frames, (unsigned long long)r->no_calib);
        return CLI_EXIT_RUNTIME;
    }
    return r->fuse_errors == 0u && !bad_log ? 0 : 1;
}
