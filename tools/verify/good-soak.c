/* SPDX-License-Identifier: MIT */
/*
 * good-soak: the fusion and the tracker over every KITTI development sequence,
 * replayed N times in one process (issue 8: reliability under load).
 *
 *   good-soak --root DIR [--seqs A,B,...] [--passes N] [--every K] [--rss-tol-kb KB] [--no-scans]
 *             [the shared stage switches and extensions of good-kitti: tools/common/fuse_cli.c]
 *
 * Loads each sequence once (kitti_seq_load, PointRCNN + RRC; the LiDAR scans of
 * training/velodyne/SEQ/ (else velodyne_reduced/SEQ/) where they exist, unless --no-scans), then per pass and
 * per sequence: good_fuser_init + workspace + good_track_init (the tracker starts
 * afresh at each sequence), then good_fuser_step + good_track_step for every frame
 * as good-kitti calls them. Checks, per pass:
 *   - heap calls inside the per-frame calls (tests/support heap guard: malloc, free,
 *     ..., NLopt and libstdc++ included): any is a failure;
 *   - the output: a 64-bit FNV-1a hash over every field of every emitted object (and
 *     each frame's count and status) must equal pass 1's, bit for bit;
 *   - resident memory (VmRSS of /proc/self/status) at the end of the pass: more than
 *     --rss-tol-kb (default 256) above pass 1's is a failure.
 * Prints one line per K passes (default 10; and the first, the last and any failing
 * pass): RSS, heap calls, hash, frames/s. Exit 0 on success, 1 on a failure, 2 on a
 * usage error, 77 when DIR is missing (skipped) unless the environment has GOOD_NO_SKIP (then 1).
 *
 * --worst K: the worst-case frames (docs/PERFORMANCE.md): each frame's fuser + tracker time, the
 * minimum over the passes (the frame's own cost, without the machine's noise) and the maximum,
 * and the K frames with the largest minimum, with what is in them. --callgrind: under valgrind
 * --tool=callgrind --collect-atstart=no, only the fuser + tracker calls are collected and a dump
 * is written after each frame, labelled "SEQ FRAME" (tools/verify/worst_case.py reads the dumps: the
 * instructions of every frame); without valgrind the requests do nothing. --callgrind also calls
 * good_soak_mark_begin / _end around each frame, for the qemu plugin tools/verify/qemu_insn.c (the
 * instructions of each frame of a cross build under qemu-user).
 * --fault heap|drift|leak injects one fault in pass 2 (first sequence, frame 0), to show that
 * each check fires: a malloc + free inside the guarded calls; the frame's input 3D boxes moved by
 * 1 mm along x (restored after the frame); 4 MB allocated, touched and never freed (outside the guard).
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime, posix_memalign */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "good/good.h"
#include "good/good_fuser.h"
#include "good/good_track.h"
#include "cli_args.h"
#include "fuse_cli.h"
#include "heap_guard.h"
#include "kitti_io.h"
#include "tool_clock.h"
#ifdef GOOD_HAVE_CALLGRIND
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_TOGGLE_COLLECT
#define CALLGRIND_DUMP_STATS_AT(s) ((void)(s))
#endif

#define SOAK_MAX_SEQS 64
#define SOAK_MAX_SAVED 1024 /* --fault drift: input boxes moved (and restored) */

typedef struct soak_seq {
    char name[16];
    kitti_seq_t ks;
    float **scan;   /* per frame: the scan or NULL */
    size_t *n_pts;  /* per frame: its points */
    double *t_min, *t_max; /* --worst: per frame, fuser + tracker time over the passes (s) */
    uint32_t *evals, *n_out; /* --worst: per frame, refine evaluations and objects (last pass) */
    int64_t *t_ground, *t_add; /* --worst: per frame, the ground and add stage times of the fastest pass (us) */
    char *kind;     /* per frame: 'f' full scan (velodyne/), 'r' reduced (velodyne_reduced/), 0 none */
} soak_seq_t;

typedef struct worst_row {
    int seq, frame;
    double t;
} worst_row_t;

/* --callgrind: frame markers for tools/verify/qemu_insn.c (a qemu plugin finds them by symbol); kept out of line */
void good_soak_mark_begin(void);
void good_soak_mark_end(void);
static volatile int g_mark;
__attribute__((noinline)) void good_soak_mark_begin(void)
{
    g_mark = 1;
}
__attribute__((noinline)) void good_soak_mark_end(void)
{
    g_mark = 2;
}

static int by_time_desc(const void *a, const void *b)
{
    const double x = ((const worst_row_t *)a)->t, y = ((const worst_row_t *)b)->t;
    return x < y ? 1 : (x > y ? -1 : 0);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* VmRSS in kB, or -1 */
static long rss_kb(void)
{
    char line[256];
    long kb = -1;
    FILE *f = fopen("/proc/self/status", "r");
    if (f == NULL) {
        return -1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        if (strncmp(line, "VmRSS:", 6) == 0) {
            kb = strtol(line + 6, NULL, 10);
            break;
        }
    }
    fclose(f);
    return kb;
}

/* 64-bit FNV-1a */
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= b[i];
        h *= 1099511628211ull;
    }
    return h;
}

static uint64_t fnv_f(uint64_t h, float x)
{
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    return fnv(h, &u, sizeof u);
}

/* every field, one at a time (never the padding) */
static uint64_t hash_object(uint64_t h, const good_object_t *o)
{
    int i;
    for (i = 0; i < 3; i++) h = fnv_f(h, o->box.center[i]);
    for (i = 0; i < 3; i++) h = fnv_f(h, o->box.size_m[i]);
    h = fnv_f(h, o->box.yaw);
    h = fnv_f(h, o->box.score);
    h = fnv(h, &o->box.class_id, sizeof o->box.class_id);
    h = fnv_f(h, o->score_3d);
    h = fnv_f(h, o->score_2d);
    h = fnv_f(h, o->match_conf);
    h = fnv(h, &o->provenance, sizeof o->provenance);
    h = fnv(h, &o->camera, sizeof o->camera);
    h = fnv(h, &o->idx_3d, sizeof o->idx_3d);
    h = fnv(h, &o->idx_2d, sizeof o->idx_2d);
    h = fnv(h, &o->refine_status, sizeof o->refine_status);
    h = fnv(h, &o->track_id, sizeof o->track_id);
    for (i = 0; i < 3; i++) h = fnv_f(h, o->velocity[i]);
    h = fnv(h, &o->age, sizeof o->age);
    return h;
}

static int read_seqmap(const char *root, soak_seq_t *seqs, int cap)
{
    char path[4096], line[256];
    int n = 0;
    FILE *f;
    snprintf(path, sizeof path, "%s/seqmaps/dev.seqmap", root);
    if ((f = fopen(path, "r")) == NULL) {
        perror(path);
        fprintf(stderr, "good-soak: without %s, give the sequences with --seqs A,B,...\n", path);
        return -1;
    }
    while (n < cap && fgets(line, sizeof line, f) != NULL) {
        if (sscanf(line, "%15s", seqs[n].name) == 1) {
            n++;
        }
    }
    fclose(f);
    return n;
}

static void usage(FILE *f)
{
    fputs("usage: good-soak --root DIR [--seqs A,B,...] [--passes N (100)] [--every K (10)]\n"
          "                 [--rss-tol-kb KB (256)] [--no-scans] [--fault heap|drift|leak] [--worst K] [--callgrind]\n"
          "                 [shared flags:]\n",
          f);
    fuse_cli_usage(f);
}

int main(int argc, char **argv)
{
    static fuse_cli_t opt;
    static soak_seq_t seqs[SOAK_MAX_SEQS];
    static good_fuser_t fuser;
    static good_track_state_t tracker;
    static good_object_t fused[GOOD_MAX_OBJECTS];
    static good_object_t tracked[GOOD_TRACK_MAX_DETS + GOOD_MAX_TRACKS];
    static float saved_x[SOAK_MAX_SAVED];
    const char *root = NULL, *seq_list = NULL;
    int passes = 100, every = 10, scans = 1, n_seq = 0, i, p;
    int fault = 0; /* --fault: 0 none, 1 heap, 2 drift, 3 leak */
    int worst = 0, callgrind = 0;
    int fail_heap = 0, fail_drift = 0, fail_rss = 0;
    long rss_tol_kb = 256, rss0 = -1, rss_max = -1;
    size_t frames_per_pass = 0, ws_bytes, n_scans = 0;
    uint64_t hash0 = 0;
    void *ws = NULL;
    double t_all;
    struct stat sb;

    cli_set_prog("good-soak");
    if (cli_std_flags(argc, argv, usage)) return CLI_EXIT_OK;
    if ((i = fuse_cli_init(&opt, argc, argv)) != 0) return i;
    if ((i = fuse_cli_config(&opt, argc, argv)) != 0) return i; /* --config FILE, as its usage says */
    opt.cfg.clock_us = tool_clock_us;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int r = fuse_cli_arg(&opt, argc, argv, &i);
#define ARG(name) (strcmp(a, name) == 0 && v != NULL && (i++, 1))
        if (r > 0) continue;
        if (r < 0) { usage(stderr); return 2; }
        if (ARG("--root")) root = v;
        else if (ARG("--seqs")) seq_list = v;
        else if (ARG("--passes")) { if (cli_int(a, v, 1, 10000000, &passes) != 0) return CLI_EXIT_USAGE; }
        else if (ARG("--every")) { if (cli_int(a, v, 1, 10000000, &every) != 0) return CLI_EXIT_USAGE; }
        else if (ARG("--rss-tol-kb")) { if (cli_long(a, v, 0, 2147483647L, &rss_tol_kb) != 0) return CLI_EXIT_USAGE; }
        else if (strcmp(a, "--no-scans") == 0) scans = 0;
        else if (ARG("--worst")) { if (cli_int(a, v, 0, 100000, &worst) != 0) return CLI_EXIT_USAGE; }
        else if (strcmp(a, "--callgrind") == 0) callgrind = 1;
        else if (ARG("--fault")) {
            if (strcmp(v, "heap") == 0) fault = 1;
            else if (strcmp(v, "drift") == 0) fault = 2;
            else if (strcmp(v, "leak") == 0) fault = 3;
            else {
                fprintf(stderr, "good-soak: --fault must be heap, drift or leak, not '%s'\n", v);
                return CLI_EXIT_USAGE;
            }
        }
        else if (i + 1 >= argc && (strcmp(a, "--root") == 0 || strcmp(a, "--seqs") == 0 || strcmp(a, "--passes") == 0 ||
                                   strcmp(a, "--every") == 0 || strcmp(a, "--rss-tol-kb") == 0 ||
                                   strcmp(a, "--worst") == 0 || strcmp(a, "--fault") == 0)) return cli_missing(a);
        else return cli_unknown(a);
#undef ARG
    }
    if ((i = fuse_cli_done(&opt, "good-soak")) >= 0) { /* --print-config, as its usage says */
        return i;
    }
    if (root == NULL || (fault != 0 && passes < 2)) {
        fprintf(stderr, "good-soak: %s\n", root == NULL ? "--root DIR is required" : "--fault needs --passes 2 or more");
        return CLI_EXIT_USAGE;
    }
    if (stat(root, &sb) != 0) {
        if (getenv("GOOD_NO_SKIP") != NULL) {
            fprintf(stderr, "good-soak: %s is missing, and GOOD_NO_SKIP is set (CI must have it)\n", root);
            return 1;
        }
        printf("SKIPPED: %s not found (the real-data checks need ../shared/data beside the clone)\n", root);
        return 77;
    }
    if (seq_list != NULL) {
        const char *s = seq_list;
        while (*s != '\0' && n_seq < SOAK_MAX_SEQS) {
            size_t len = strcspn(s, ",");
            if (len == 0 || len >= sizeof seqs[0].name) { usage(stderr); return 2; }
            memcpy(seqs[n_seq].name, s, len);
            seqs[n_seq].name[len] = '\0';
            n_seq++;
            s += len;
            if (*s == ',') s++;
        }
    } else if ((n_seq = read_seqmap(root, seqs, SOAK_MAX_SEQS)) <= 0) {
        return 1;
    }

    /* ---- load everything once (the heap is allowed here) */
    for (i = 0; i < n_seq; i++) {
        soak_seq_t *q = &seqs[i];
        int f;
        if (kitti_seq_load(root, q->name, "pointrcnn", "rrc", &q->ks) != 0) {
            return 1;
        }
        q->scan = calloc((size_t)q->ks.n_frames + 1u, sizeof *q->scan);
        q->n_pts = calloc((size_t)q->ks.n_frames + 1u, sizeof *q->n_pts);
        q->kind = calloc((size_t)q->ks.n_frames + 1u, 1u);
        if (q->scan == NULL || q->n_pts == NULL || q->kind == NULL) {
            return 1;
        }
        for (f = 0; scans && f < q->ks.n_frames; f++) {
            char path[4096];
            size_t cap = 0;
            long np;
            const char *kind = kitti_scan_path(root, q->name, f, path, sizeof path);
            np = kind != NULL ? kitti_read_scan(path, &q->scan[f], &cap) : -1;
            if (np >= 0) {
                q->n_pts[f] = (size_t)np;
                q->kind[f] = strcmp(kind, "velodyne_reduced") == 0 ? 'r' : 'f';
                n_scans++;
            } else {
                free(q->scan[f]);
                q->scan[f] = NULL;
            }
        }
        frames_per_pass += (size_t)q->ks.n_frames;
        if (worst > 0) {
            const size_t nf = (size_t)q->ks.n_frames + 1u;
            q->t_min = malloc(nf * sizeof *q->t_min);
            q->t_max = calloc(nf, sizeof *q->t_max);
            q->evals = calloc(nf, sizeof *q->evals);
            q->n_out = calloc(nf, sizeof *q->n_out);
            q->t_ground = calloc(nf, sizeof *q->t_ground);
            q->t_add = calloc(nf, sizeof *q->t_add);
            if (q->t_min == NULL || q->t_max == NULL || q->evals == NULL || q->n_out == NULL || q->t_ground == NULL ||
                q->t_add == NULL) {
                return 1;
            }
            for (f = 0; f < q->ks.n_frames; f++) q->t_min[f] = 1e30;
        }
    }
    ws_bytes = good_fuser_workspace_bytes(&opt.cfg);
    if (ws_bytes > 0u && posix_memalign(&ws, 16, ws_bytes) != 0) {
        ws = NULL;
    }
    printf("good-soak: %d sequences, %zu frames per pass (%zu with a LiDAR scan), %d passes, tracker %s; "
           "workspace %zu bytes; RSS after loading %ld kB\n",
           n_seq, frames_per_pass, n_scans, passes, opt.track ? "on" : "off", ws_bytes, rss_kb());
    printf("| pass | RSS (kB) | heap calls in step | heap calls in init | objects | hash | frames/s |\n"
           "|---:|---:|---:|---:|---:|---|---:|\n");
    fflush(stdout);

    t_all = now_s();
    for (p = 1; p <= passes; p++) {
        uint64_t h = 14695981039346656037ull;
        size_t heap_step = 0, heap_init = 0, n_objects = 0;
        double t0 = now_s(), dt;
        long rss;
        int s, bad;
        for (s = 0; s < n_seq; s++) {
            soak_seq_t *q = &seqs[s];
            good_heap_counts_t c;
            good_status_t st;
            int f;
            good_heap_guard_begin();
            st = good_fuser_init(&fuser, &opt.cfg, &q->ks.good_calib);
            if (st >= 0 && ws != NULL) st = good_fuser_set_workspace(&fuser, ws, ws_bytes);
            if (st >= 0 && opt.track) st = good_track_init(&tracker, &opt.track_cfg);
            c = good_heap_guard_end();
            heap_init += good_heap_calls(&c);
            if (st < 0) {
                fprintf(stderr, "good-soak: %s: init: %s\n", q->name, good_status_str(st));
                return 1;
            }
            for (f = 0; f < q->ks.n_frames; f++) {
                const good_object_t *objs = fused;
                good_frame_t fr;
                good_fuser_stats_t fs;
                good_track_stats_t ts;
                good_fuser_track_result_t res;
                size_t no = 0, k;
                int32_t st32;
                const int inject = fault != 0 && p == 2 && s == 0 && f == 0;
                memset(&fr, 0, sizeof fr);
                fr.t_us = (int64_t)f * 100000; /* 10 Hz */
                fr.boxes3d = q->ks.b3 + q->ks.off3[f];
                fr.n_boxes3d = q->ks.off3[f + 1] - q->ks.off3[f];
                fr.cam[0].boxes = q->ks.b2 + q->ks.off2[f];
                fr.cam[0].n_boxes = q->ks.off2[f + 1] - q->ks.off2[f];
                fr.cam[0].present = true;
                fr.points = q->scan[f];
                fr.n_points = q->n_pts[f];
                if (inject && fault == 2) { /* the input boxes 1 mm along x (kept to restore them exactly) */
                    for (k = 0; k < fr.n_boxes3d && k < SOAK_MAX_SAVED; k++) {
                        saved_x[k] = q->ks.b3[q->ks.off3[f] + k].center[0];
                        q->ks.b3[q->ks.off3[f] + k].center[0] += 0.001f;
                    }
                }
                if (inject && fault == 3) { /* a leak the heap guard does not see */
                    char *leak = malloc(4u << 20);
                    if (leak != NULL) memset(leak, 1, 4u << 20);
                }
                double tf = 0.0;
                if (callgrind) {
                    CALLGRIND_TOGGLE_COLLECT;
                    good_soak_mark_begin();
                }
                if (worst > 0) {
                    tf = now_s();
                }
                good_heap_guard_begin();
                if (inject && fault == 1) {
                    void *volatile x = malloc(16);
                    free(x);
                }
                st = good_fuser_track_step(&fuser, opt.track ? &tracker : NULL, &fr, NULL, fused, GOOD_MAX_OBJECTS,
                                           tracked, sizeof tracked / sizeof tracked[0], &res, &fs, &ts);
                objs = res.objs;
                no = res.n_objs;
                c = good_heap_guard_end();
                if (worst > 0) {
                    tf = now_s() - tf;
                    if (tf < q->t_min[f]) {
                        q->t_min[f] = tf;
                        q->t_ground[f] = fs.t_ground_us;
                        q->t_add[f] = fs.t_add_us;
                    }
                    if (tf > q->t_max[f]) q->t_max[f] = tf;
                    q->evals[f] = fs.refine_evals;
                    q->n_out[f] = (uint32_t)no;
                }
                if (callgrind) {
                    char label[48];
                    good_soak_mark_end();
                    CALLGRIND_TOGGLE_COLLECT;
                    snprintf(label, sizeof label, "%.15s %d", q->name, f);
                    CALLGRIND_DUMP_STATS_AT(label);
                }
                heap_step += good_heap_calls(&c);
                if (inject && fault == 2) {
                    for (k = 0; k < fr.n_boxes3d && k < SOAK_MAX_SAVED; k++) {
                        q->ks.b3[q->ks.off3[f] + k].center[0] = saved_x[k];
                    }
                }
                if (st < 0) {
                    fprintf(stderr, "good-soak: pass %d, %s frame %d: %s\n", p, q->name, f, good_status_str(st));
                    return 1;
                }
                st32 = (int32_t)st;
                h = fnv(h, &st32, sizeof st32);
                h = fnv(h, &no, sizeof no);
                for (k = 0; k < no; k++) {
                    h = hash_object(h, &objs[k]);
                }
                n_objects += no;
            }
            good_fuser_deinit(&fuser);
        }
        dt = now_s() - t0;
        rss = rss_kb();
        if (p == 1) {
            hash0 = h;
            rss0 = rss;
        }
        if (rss > rss_max) rss_max = rss;
        fail_heap |= heap_step != 0u;
        fail_drift |= h != hash0;
        fail_rss |= rss < 0 || rss - rss0 > rss_tol_kb;
        bad = heap_step != 0u || h != hash0 || rss < 0 || rss - rss0 > rss_tol_kb;
        if (bad || p == 1 || p == passes || p % every == 0) {
            printf("| %d | %ld | %zu | %zu | %zu | %016llx%s | %.0f |\n", p, rss, heap_step, heap_init, n_objects,
                   (unsigned long long)h, h != hash0 ? " (differs from pass 1)" : "",
                   dt > 0.0 ? (double)frames_per_pass / dt : 0.0);
            fflush(stdout);
        }
    }
    t_all = now_s() - t_all;
    printf("\ngood-soak: %d passes, %zu frames in %.1f s (%.0f frames/s); RSS pass 1 %ld kB, max %ld kB "
           "(+%ld kB, tolerance %ld); output %s; ",
           passes, frames_per_pass * (size_t)passes, t_all, (double)(frames_per_pass * (size_t)passes) / t_all, rss0,
           rss_max, rss_max - rss0, rss_tol_kb, fail_drift ? "DIFFERS from pass 1" : "identical in every pass");
    if (fail_heap || fail_drift || fail_rss) {
        printf("FAILED (%s%s%s)\n", fail_heap ? "heap calls;" : "", fail_drift ? "output drift;" : "",
               fail_rss ? "RSS growth;" : "");
    } else {
        printf("OK\n");
    }
    if (worst > 0) {
        worst_row_t *rows = malloc(frames_per_pass * sizeof *rows);
        size_t n = 0, k;
        double t_sum = 0.0, t_max = 0.0;
        if (rows == NULL) return 1;
        for (i = 0; i < n_seq; i++) {
            int f;
            for (f = 0; f < seqs[i].ks.n_frames; f++) {
                rows[n].seq = i;
                rows[n].frame = f;
                rows[n].t = seqs[i].t_min[f];
                t_sum += seqs[i].t_min[f];
                if (seqs[i].t_max[f] > t_max) t_max = seqs[i].t_max[f];
                n++;
            }
        }
        qsort(rows, n, sizeof *rows, by_time_desc);
        printf("\nworst-case frames: fuser + tracker, per frame the minimum over %d passes (the frame's cost), "
               "and the maximum (the machine's noise included); mean of the minima %.1f us, largest maximum %.1f us\n"
               "| rank | sequence | frame | min (us) | max (us) | 3D boxes | 2D boxes | points | refine evals | "
               "objects |\n|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
               passes, 1e6 * t_sum / (double)n, 1e6 * t_max);
        for (k = 0; k < n && k < (size_t)worst; k++) {
            const soak_seq_t *q = &seqs[rows[k].seq];
            const int f = rows[k].frame;
            printf("| %zu | %s | %d | %.1f | %.1f | %zu | %zu | %zu | %u | %u |\n", k + 1, q->name, f,
                   1e6 * q->t_min[f], 1e6 * q->t_max[f], q->ks.off3[f + 1] - q->ks.off3[f],
                   q->ks.off2[f + 1] - q->ks.off2[f], q->n_pts[f], q->evals[f], q->n_out[f]);
        }
        { /* the worst frame of each scan kind, with the ground and add stages' share (fastest pass) */
            static const char kinds[3] = {'f', 'r', 0};
            static const char *const names[3] = {"a full scan (velodyne/)", "a reduced scan (velodyne_reduced/)",
                                                 "no scan"};
            int j;
            for (j = 0; j < 3; j++) {
                for (k = 0; k < n; k++) {
                    const soak_seq_t *q = &seqs[rows[k].seq];
                    const int f = rows[k].frame;
                    if (q->kind[f] == kinds[j]) {
                        printf("worst frame with %s: %s %d, min %.1f us (ground %lld us, add %lld us), max %.1f us, "
                               "%zu 3D, %zu 2D boxes, %zu points\n",
                               names[j], q->name, f, 1e6 * q->t_min[f], (long long)q->t_ground[f],
                               (long long)q->t_add[f], 1e6 * q->t_max[f], q->ks.off3[f + 1] - q->ks.off3[f],
                               q->ks.off2[f + 1] - q->ks.off2[f], q->n_pts[f]);
                        break;
                    }
                }
            }
        }
        free(rows);
    }
    for (i = 0; i < n_seq; i++) {
        int f;
        free(seqs[i].t_min);
        free(seqs[i].t_max);
        free(seqs[i].evals);
        free(seqs[i].t_ground);
        free(seqs[i].t_add);
        free(seqs[i].n_out);
        for (f = 0; f < seqs[i].ks.n_frames; f++) free(seqs[i].scan[f]);
        free(seqs[i].scan);
        free(seqs[i].n_pts);
        free(seqs[i].kind);
        kitti_seq_free(&seqs[i].ks);
    }
    free(ws);
    return fail_heap || fail_drift || fail_rss ? 1 : 0;
}
