/* SPDX-License-Identifier: MIT */
/*
 * good-kitti: the fusion over one KITTI tracking sequence (stable command line).
 *
 *   good-kitti --root DIR --seq SEQ --det3d pointrcnn|pointgnn --det2d rrc --out FILE
 *              [--no-kod] [--no-refine] [--no-add] [--no-track] [--baseline]
 *              [--matching one-sided|mutual] [extensions, see usage()]
 *
 * Reads the ../shared/data/kitti_tracking layout, converts the camera-frame
 * detections to the LiDAR frame, runs good_fuser_step per frame and writes
 * the KITTI tracking result format with a score column (camera coordinates
 * as label_02). Counters of the whole sequence go to stderr (or --stats).
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "good/good.h"
#include "good/good_pipeline.h"
#include "fuse_cli.h"
#include "kitti_io.h"

static void usage(void)
{
    fputs("usage: good-kitti --root DIR --seq SEQ --det3d pointrcnn|pointgnn --det2d rrc --out FILE\n", stderr);
    fuse_cli_usage(stderr);
}

static int64_t clock_us(void *ctx)
{
    struct timespec ts;
    (void)ctx;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

typedef struct totals {
    uint64_t v[32];
} totals_t;

#define STAT_FIELDS(X)                                                                                       \
    X(n_in_3d) X(n_in_2d) X(drop_3d_invalid) X(drop_3d_class) X(drop_3d_capacity) X(drop_3d_output)      \
    X(drop_2d_invalid) X(drop_2d_class) X(drop_2d_capacity) X(drop_2d_camera) X(drop_2d_outside)          \
    X(n_matched) X(n_matched_2d) X(n_unmatched_2d) X(n_refined) X(n_matched_unrefined) X(n_refine_skipped) X(n_kept)          \
    X(n_deleted) X(n_cameras_missing) X(n_out) X(refine_evals)

static void add_stats(totals_t *t, const good_fuse_stats_t *s)
{
    int i = 0;
#define ADD(f) t->v[i++] += s->f;
    STAT_FIELDS(ADD)
#undef ADD
}

static void print_stats(FILE *f, const totals_t *t, int frames, double us_total, double us_max)
{
    int i = 0;
    fprintf(f, "frames %d\n", frames);
#define PR(name) fprintf(f, "%s %llu\n", #name, (unsigned long long)t->v[i++]);
    STAT_FIELDS(PR)
#undef PR
    fprintf(f, "step_us_mean %.1f\nstep_us_max %.1f\n", frames ? us_total / frames : 0.0, us_max);
}

int main(int argc, char **argv)
{
    const char *root = NULL, *seq = NULL, *det3d = NULL, *det2d = NULL, *out_path = NULL, *stats_path;
    const char *objects_path;
    static fuse_cli_t opt; /* the config lives here: the fuser keeps a pointer to it */
    FILE *objects = NULL;
    static good_fuser_t fuser; /* the library's state: static storage */
    good_calib_t calib;
    kitti_calib_t kc;
    kitti_seq_t ks;
    float M_img_lidar[12];
    int i, n_frames, frame, quiet, img_w, img_h;
    FILE *out;
    totals_t tot;
    double us_total = 0.0, us_max = 0.0;
    good_status_t st;

    fuse_cli_init(&opt, argc, argv);
    opt.cfg.clock_us = clock_us;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int r = fuse_cli_arg(&opt, argc, argv, &i);
#define ARG(name) (strcmp(a, name) == 0 && v != NULL && (i++, 1))
        if (r > 0) continue;
        if (r < 0) { usage(); return 2; }
        if (ARG("--root")) root = v;
        else if (ARG("--seq")) seq = v;
        else if (ARG("--det3d")) det3d = v;
        else if (ARG("--det2d")) det2d = v;
        else if (ARG("--out")) out_path = v;
        else { fprintf(stderr, "good-kitti: unknown or incomplete argument '%s'\n", a); usage(); return 2; }
#undef ARG
    }
    stats_path = opt.stats_path;
    objects_path = opt.objects_path;
    quiet = opt.quiet;
    if (!root || !seq || !det3d || !det2d || !out_path) {
        usage();
        return 2;
    }
    if (strcmp(det3d, "pointrcnn") != 0 && strcmp(det3d, "pointgnn") != 0) {
        fprintf(stderr, "good-kitti: --det3d must be pointrcnn or pointgnn\n");
        return 2;
    }
    if (strcmp(det2d, "rrc") != 0) {
        fprintf(stderr, "good-kitti: --det2d must be rrc\n");
        return 2;
    }
    if (kitti_seq_load(root, seq, det3d, det2d, &ks) != 0) {
        return 1;
    }
    kc = ks.calib;
    calib = ks.good_calib;
    img_w = ks.img_w;
    img_h = ks.img_h;
    n_frames = ks.n_frames;
    good_camera_matrix(&calib.cam[0], M_img_lidar);
    if ((st = good_fuser_init(&fuser, &opt.cfg, &calib)) < 0) {
        fprintf(stderr, "good-kitti: good_fuser_init: %s\n", good_status_str(st));
        return 1;
    }
    out = fopen(out_path, "w");
    if (out == NULL) {
        perror(out_path);
        return 1;
    }
    if (objects_path != NULL) {
        objects = fopen(objects_path, "w");
        if (objects == NULL) {
            perror(objects_path);
            return 1;
        }
        fputs("# frame provenance camera idx_3d idx_2d score_3d score_2d match_conf refine_status "
              "(one line per result line, same order)\n", objects);
    }
    memset(&tot, 0, sizeof tot);
    for (frame = 0; frame < n_frames; frame++) {
        static good_object_t objs[GOOD_MAX_OBJECTS];
        good_frame_t fr;
        good_fuse_stats_t s;
        size_t no = 0, k;
        int64_t t0, t1;
        memset(&fr, 0, sizeof fr);
        fr.t_us = (int64_t)frame * 100000; /* 10 Hz */
        fr.boxes3d = ks.b3 + ks.off3[frame];
        fr.n_boxes3d = ks.off3[frame + 1] - ks.off3[frame];
        fr.cam[0].boxes = ks.b2 + ks.off2[frame];
        fr.cam[0].n_boxes = ks.off2[frame + 1] - ks.off2[frame];
        fr.cam[0].present = true;
        t0 = clock_us(NULL);
        st = good_fuser_step(&fuser, &fr, objs, GOOD_MAX_OBJECTS, &no, &s);
        t1 = clock_us(NULL);
        if (st < 0) {
            fprintf(stderr, "good-kitti: frame %d: %s\n", frame, good_status_str(st));
            return 1;
        }
        us_total += (double)(t1 - t0);
        if ((double)(t1 - t0) > us_max) us_max = (double)(t1 - t0);
        add_stats(&tot, &s);
        for (k = 0; k < no; k++) {
            const good_object_t *o = &objs[k];
            kitti_cam_box_t cb;
            good_box2d_t r;
            uint32_t fl = 0;
            double alpha;
            kitti_lidar_to_cam(&kc, &o->box, &cb);
            if (good_project_box3d(M_img_lidar, 0.1f, &o->box, (float)img_w, (float)img_h, &r, &fl) < 0 ||
                !(fl & GOOD_PROJ_IN_IMAGE)) {
                r.u_min = r.v_min = r.u_max = r.v_max = 0.0f; /* outside the image */
            }
            alpha = good_wrap_pi_d(cb.ry - atan2(cb.x, cb.z));
            fprintf(out, "%d -1 %s -1 -1 %.6f %.4f %.4f %.4f %.4f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.9g\n", frame,
                    kitti_class_name(o->box.class_id), alpha, (double)r.u_min, (double)r.v_min, (double)r.u_max,
                    (double)r.v_max, cb.h, cb.w, cb.l, cb.x, cb.y, cb.z, cb.ry, (double)o->box.score);
            if (objects != NULL) {
                static const char *const prov[4] = {"refined", "kept", "added", "tracked"};
                fprintf(objects, "%d %s %d %d %d %.6f %.6f %.6f %u\n", frame, prov[o->provenance & 3u], o->camera,
                        o->idx_3d, o->idx_2d, (double)o->score_3d, (double)o->score_2d, (double)o->match_conf,
                        o->refine_status);
            }
        }
    }
    fclose(out);
    if (objects != NULL) {
        fclose(objects);
    }
    {
        FILE *sf = stats_path ? fopen(stats_path, "w") : stderr;
        if (sf == NULL) {
            perror(stats_path);
            return 1;
        }
        if (!quiet || stats_path) {
            fprintf(sf, "seq %s det3d %s det2d %s malformed_lines %zu\n", seq, det3d, det2d, ks.n_bad_lines);
            print_stats(sf, &tot, n_frames, us_total, us_max);
        }
        if (stats_path) fclose(sf);
    }
    good_fuser_deinit(&fuser);
    kitti_seq_free(&ks);
    return 0;
}
