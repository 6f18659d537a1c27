/* SPDX-License-Identifier: MIT */
/*
 * Writes the seed corpora of the three harnesses from a real LCM log (the
 * bundled examples/data/kitti_0001 excerpt by default):
 *   fuzz-seeds LOG OUTDIR
 * OUTDIR/lcm:      raw payloads of each channel, plus objects_t / diag_t
 *                  encoded from fused frames;
 * OUTDIR/assembly: windows of the log's message stream as push / pop records
 *                  (points chunks cut to 64 points to keep seeds small);
 * OUTDIR/step:     the log's frames as assembled by the collector, 3 per seed,
 *                  with the log's calibration (scans thinned to <= 4096 points).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <lcm/eventlog.h>

#include "fuzz_input.h"
#include "good/good_lcm.h"
#include "good/good_fuser.h"
#include "good_msg_det2d_t.h"
#include "good_msg_det3d_t.h"
#include "good_msg_points_t.h"

typedef struct buf {
    unsigned char *p;
    size_t n, cap;
} buf_t;

static void put(buf_t *b, const void *src, size_t n)
{
    if (b->n + n > b->cap) {
        b->cap = (b->n + n) * 2u + 4096u;
        b->p = realloc(b->p, b->cap);
        if (b->p == NULL) {
            perror("realloc");
            exit(1);
        }
    }
    memcpy(b->p + b->n, src, n);
    b->n += n;
}

static void put_box3d(buf_t *b, const good_box3d_t *x)
{
    float f[8] = {x->center[0], x->center[1], x->center[2], x->size_m[0], x->size_m[1], x->size_m[2], x->yaw,
                  x->score};
    put(b, f, sizeof f);
    put(b, &x->class_id, sizeof x->class_id);
}

static void put_box2d(buf_t *b, const good_box2d_t *x)
{
    float f[5] = {x->u_min, x->v_min, x->u_max, x->v_max, x->score};
    put(b, f, sizeof f);
    put(b, &x->class_id, sizeof x->class_id);
}

static void put_camera(buf_t *b, const good_camera_t *cam)
{
    put(b, cam->P, sizeof cam->P);
    put(b, cam->T_cam_lidar.R, sizeof cam->T_cam_lidar.R);
    put(b, cam->T_cam_lidar.t, sizeof cam->T_cam_lidar.t);
    put(b, &cam->width_px, sizeof(float));
    put(b, &cam->height_px, sizeof(float));
    put(b, &cam->class_mask, sizeof cam->class_mask);
}

static void write_file(const char *dir, const char *kind, int idx, const buf_t *b)
{
    char path[1024];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s/seed-%03d", dir, kind, idx);
    f = fopen(path, "wb");
    if (f == NULL || fwrite(b->p, 1, b->n, f) != b->n || fclose(f) != 0) {
        fprintf(stderr, "fuzz-seeds: cannot write %s: %s\n", path, strerror(errno));
        exit(1);
    }
}

static void mkdirs(const char *dir)
{
    const char *sub[] = {"", "/lcm", "/assembly", "/step"};
    char path[1024];
    size_t i;
    for (i = 0; i < 4u; i++) {
        snprintf(path, sizeof path, "%s%s", dir, sub[i]);
        if (mkdir(path, 0755) != 0 && errno != EEXIST) {
            fprintf(stderr, "fuzz-seeds: mkdir %s: %s\n", path, strerror(errno));
            exit(1);
        }
    }
}

static int channel_sel(const char *ch)
{
    if (strcmp(ch, GOOD_LCM_CH_DET3D) == 0) return 0;
    if (strcmp(ch, GOOD_LCM_CH_DET2D) == 0) return 1;
    if (strcmp(ch, GOOD_LCM_CH_POINTS) == 0) return 2;
    if (strcmp(ch, GOOD_LCM_CH_CALIB) == 0) return 3;
    return -1;
}

/* ---- assembly records (fuzz_assembly.c) ---- */
static void assembly_record(buf_t *b, int sel, const lcm_eventlog_event_t *ev, int64_t *prev_rx, int64_t *prev_t,
                            int64_t *prev_sweep)
{
    static good_msg_det3d_t d3;
    static good_msg_det2d_t d2;
    static good_msg_points_t pt;
    const int64_t rx = ev->timestamp;
    int16_t drx = (int16_t)((rx - *prev_rx) / 1000);
    uint8_t op = (uint8_t)sel, n;
    int32_t dt;
    int8_t ds;
    int i;
    *prev_rx = rx;
    if (sel == 0) {
        if (good_msg_det3d_t_decode(ev->data, 0, (int)ev->datalen, &d3) < 0) return;
        dt = (int32_t)(d3.utime - *prev_t);
        ds = (int8_t)(d3.sweep_id - *prev_sweep);
        *prev_t = d3.utime;
        *prev_sweep = d3.sweep_id;
        n = (uint8_t)d3.n;
        put(b, &op, 1);
        put(b, &drx, 2);
        put(b, &dt, 4);
        put(b, &ds, 1);
        put(b, &n, 1);
        for (i = 0; i < d3.n; i++) {
            good_box3d_t x;
            memcpy(x.center, d3.boxes[i].center, sizeof x.center);
            memcpy(x.size_m, d3.boxes[i].size_m, sizeof x.size_m);
            x.yaw = d3.boxes[i].yaw;
            x.score = d3.boxes[i].score;
            x.class_id = d3.boxes[i].class_id;
            put_box3d(b, &x);
        }
    } else if (sel == 1) {
        uint8_t cam;
        if (good_msg_det2d_t_decode(ev->data, 0, (int)ev->datalen, &d2) < 0) return;
        cam = (uint8_t)d2.camera;
        dt = (int32_t)(d2.utime - *prev_t);
        n = (uint8_t)d2.n;
        put(b, &op, 1);
        put(b, &drx, 2);
        put(b, &cam, 1);
        put(b, &dt, 4);
        put(b, &n, 1);
        for (i = 0; i < d2.n; i++) {
            good_box2d_t x = {d2.boxes[i].u_min, d2.boxes[i].v_min, d2.boxes[i].u_max, d2.boxes[i].v_max,
                              d2.boxes[i].score, d2.boxes[i].class_id};
            put_box2d(b, &x);
        }
    } else if (sel == 2) {
        uint32_t n_total = 64;
        uint16_t chunk = 0, n_chunks = 1, np = 64;
        if (good_msg_points_t_decode(ev->data, 0, (int)ev->datalen, &pt) < 0) return;
        dt = (int32_t)(pt.utime - *prev_t);
        ds = (int8_t)(pt.sweep_id - *prev_sweep);
        put(b, &op, 1);
        put(b, &drx, 2);
        put(b, &dt, 4);
        put(b, &ds, 1);
        put(b, &n_total, 4);
        put(b, &chunk, 2);
        put(b, &n_chunks, 2);
        put(b, &np, 2);
        put(b, pt.xyzi, 64u * 4u * sizeof(float));
    }
    /* a pop after each message at its receive time */
    op = 3;
    drx = 0;
    put(b, &op, 1);
    put(b, &drx, 2);
}

typedef struct seeds {
    const char *dir;
    good_lcm_io_t *io;
    good_fuser_t *fuser;
    buf_t step, b;
    int i_step, i_lcm, frames_in_seed;
    int64_t prev_frame_t;
} seeds_t;

/* One assembled frame into the current step seed (3 frames per seed). */
static void step_frame(seeds_t *sd, const good_frame_t *fr, const good_lcm_collector_info_t *info)
{
    static good_object_t out[GOOD_MAX_OBJECTS];
    size_t k, n_out = 0, stride;
    uint8_t n3, n2[2] = {0, 0}, present = 0;
    uint16_t npts;
    int32_t dt;
    if (sd->frames_in_seed == 0) {
        const good_calib_t *cal = good_lcm_io_calib(sd->io, NULL);
        uint16_t flags = 0;
        uint8_t ncam = cal->n_cameras;
        sd->step.n = 0;
        put(&sd->step, &flags, 2);
        put(&sd->step, &ncam, 1);
        for (k = 0; k < ncam; k++) put_camera(&sd->step, &cal->cam[k]);
        sd->prev_frame_t = fr->t_us - 100000;
    }
    dt = (int32_t)(fr->t_us - sd->prev_frame_t);
    sd->prev_frame_t = fr->t_us;
    n3 = (uint8_t)fr->n_boxes3d;
    for (k = 0; k < 2u; k++) {
        n2[k] = (uint8_t)fr->cam[k].n_boxes;
        present = (uint8_t)(present | (fr->cam[k].present ? 1u << k : 0u));
    }
    stride = fr->n_points > FZ_STEP_MAX_POINTS ? (fr->n_points + FZ_STEP_MAX_POINTS - 1u) / FZ_STEP_MAX_POINTS : 1u;
    npts = (uint16_t)((fr->n_points + stride - 1u) / stride);
    put(&sd->step, &dt, 4);
    put(&sd->step, &n3, 1);
    put(&sd->step, n2, 2);
    put(&sd->step, &present, 1);
    put(&sd->step, &npts, 2);
    for (k = 0; k < n3; k++) put_box3d(&sd->step, &fr->boxes3d[k]);
    for (k = 0; k < 2u; k++) {
        size_t j;
        for (j = 0; j < n2[k]; j++) put_box2d(&sd->step, &fr->cam[k].boxes[j]);
    }
    for (k = 0; k < fr->n_points; k += stride) put(&sd->step, &fr->points[4u * k], 4u * sizeof(float));
    if (sd->i_step < 2 && sd->frames_in_seed == 0) {
        /* objects_t seeds from fused frames */
        const void *enc;
        size_t len;
        uint8_t s = 5;
        good_fuser_step(sd->fuser, fr, out, GOOD_MAX_OBJECTS, &n_out, NULL);
        if (good_lcm_io_encode_objects(sd->io, fr->t_us, info->sweep_id, info->cameras_present, out, n_out, &enc,
                                       &len) == GOOD_OK) {
            sd->b.n = 0;
            put(&sd->b, &s, 1);
            put(&sd->b, enc, len);
            write_file(sd->dir, "lcm", sd->i_lcm++, &sd->b);
        }
    }
    /* the first 40 seeds hold one frame (faster to fuzz), the last 10 three (time steps, the tracker) */
    if (++sd->frames_in_seed == (sd->i_step < 40 ? 1 : (int)FZ_STEP_FRAMES)) {
        if (sd->i_step < 50) write_file(sd->dir, "step", sd->i_step++, &sd->step);
        sd->frames_in_seed = 0;
    }
}

int main(int argc, char **argv)
{
    static good_lcm_collector_config_t ccfg;
    static good_lcm_collector_t col;
    static good_lcm_io_t io;
    static float ws[GOOD_LCM_COLLECTOR_WORKSPACE_BYTES(2, 131072) / sizeof(float)];
    static good_fuser_config_t fcfg;
    static good_fuser_t fuser;
    static float fws[1u << 19];
    good_lcm_io_config_t iocfg;
    lcm_eventlog_t *log;
    lcm_eventlog_event_t *ev;
    int n_lcm[4] = {0, 0, 0, 0}, i_asm = 0, in_window = 0;
    int64_t prev_rx = 0, prev_t = 0, prev_sweep = 0;
    buf_t asmb = {0};
    bool fuser_ready = false, ready;
    good_frame_t fr;
    good_lcm_collector_info_t info;
    const uint8_t hdr[6] = {1, 1, 50, 80, 0, 0}; /* 1 camera, 2 slots, window 50 ms, timeout 81 ms */
    seeds_t sd;

    if (argc != 3) {
        fprintf(stderr, "usage: fuzz-seeds LOG OUTDIR\n");
        return 2;
    }
    memset(&sd, 0, sizeof sd);
    sd.dir = argv[2];
    sd.io = &io;
    sd.fuser = &fuser;
    mkdirs(argv[2]);
    log = lcm_eventlog_create(argv[1], "r");
    if (log == NULL) {
        fprintf(stderr, "fuzz-seeds: cannot open %s\n", argv[1]);
        return 1;
    }
    good_lcm_collector_config_default(&ccfg);
    if (good_lcm_collector_init(&col, &ccfg, ws, sizeof ws) != GOOD_OK) return 1;
    good_lcm_io_config_default(&iocfg);
    if (good_lcm_io_init(&io, &iocfg, &col) != GOOD_OK) return 1;
    good_fuser_config_default(&fcfg);

    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        const int sel = channel_sel(ev->channel);
        const int64_t rx = ev->timestamp;
        if (sel >= 0 && n_lcm[sel] < (sel == 2 ? 2 : 4)) {
            uint8_t s = (uint8_t)sel;
            sd.b.n = 0;
            put(&sd.b, &s, 1);
            put(&sd.b, ev->data, (size_t)ev->datalen);
            write_file(argv[2], "lcm", sd.i_lcm++, &sd.b);
            n_lcm[sel]++;
        }
        if (sel >= 0 && sel != 3) {
            if (in_window == 0) {
                asmb.n = 0;
                put(&asmb, hdr, sizeof hdr);
                prev_rx = rx;
            }
            assembly_record(&asmb, sel, ev, &prev_rx, &prev_t, &prev_sweep);
            if (++in_window == 12) {
                if (i_asm < 40) write_file(argv[2], "assembly", i_asm++, &asmb);
                in_window = 0;
            }
        }
        (void)good_lcm_io_ingest(&io, ev->channel, ev->data, (size_t)ev->datalen, rx);
        lcm_eventlog_free_event(ev);
        if (!fuser_ready) {
            uint32_t seq = 0;
            const good_calib_t *cal = good_lcm_io_calib(&io, &seq);
            if (seq > 0u && good_fuser_init(&fuser, &fcfg, cal) == GOOD_OK &&
                good_fuser_set_workspace(&fuser, fws, sizeof fws) == GOOD_OK) {
                fuser_ready = true;
            }
        }
        while (fuser_ready && good_lcm_collector_pop(&col, rx, &fr, &info, &ready) == GOOD_OK && ready) {
            step_frame(&sd, &fr, &info);
        }
    }
    while (fuser_ready && good_lcm_collector_flush(&col, &fr, &info, &ready) == GOOD_OK && ready) {
        step_frame(&sd, &fr, &info);
    }
    lcm_eventlog_destroy(log);
    printf("fuzz-seeds: %d lcm, %d assembly, %d step seeds in %s\n", sd.i_lcm, i_asm, sd.i_step, argv[2]);
    free(sd.b.p);
    free(asmb.p);
    free(sd.step.p);
    return 0;
}
