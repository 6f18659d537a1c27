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
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "good/good.h"
#include "good/good_pipeline.h"
#include "kitti_io.h"

static void usage(void)
{
    fputs("usage: good-kitti --root DIR --seq SEQ --det3d pointrcnn|pointgnn --det2d rrc --out FILE\n"
          "  stage switches: --no-kod --no-refine --no-add --no-track --baseline (every stage off)\n"
          "  --matching one-sided|mutual   (default mutual)\n"
          "  extensions: --alpha A  --gate-rel R  --gate-iou I  --maxeval N  --vars MASK (7-bit)\n"
          "              --score-fuse lidar|noisy-or|mean|boost  --score-boost B\n"
          "              --kod-thr CLASS=T (normalised score; repeatable)  --w-ground W  --w-ratio W\n"
          "              --bound-xy M  --bound-yaw R  --bound-size REL\n"
          "              --stats FILE  --quiet\n",
          stderr);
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
    X(n_matched) X(n_matched_2d) X(n_unmatched_2d) X(n_refined) X(n_matched_unrefined) X(n_kept)          \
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

static int parse_class_thr(const char *s, float *thr)
{
    char name[32];
    const char *eq = strchr(s, '=');
    int c;
    if (eq == NULL || (size_t)(eq - s) >= sizeof name) {
        return -1;
    }
    memcpy(name, s, (size_t)(eq - s));
    name[eq - s] = '\0';
    c = kitti_class_id(name);
    if (c < 0) {
        return -1;
    }
    thr[c] = strtof(eq + 1, NULL);
    return 0;
}

int main(int argc, char **argv)
{
    const char *root = NULL, *seq = NULL, *det3d = NULL, *det2d = NULL, *out_path = NULL, *stats_path = NULL;
    static good_fuser_t fuser; /* the library's state: static storage */
    static good_fuser_config_t cfg;
    good_calib_t calib;
    kitti_calib_t kc;
    kitti_det_list_t d3 = {0}, d2 = {0};
    size_t n_bad = 0, i3 = 0, i2 = 0;
    int i, n_frames, frame, quiet = 0, img_w = 1242, img_h = 375;
    char path[4096];
    FILE *out;
    totals_t tot;
    double us_total = 0.0, us_max = 0.0;
    good_status_t st;
    static const char *const cls3[3] = {"Car", "Pedestrian", "Cyclist"};

    good_fuser_config_default(&cfg);
    cfg.clock_us = clock_us;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
#define ARG(name) (strcmp(a, name) == 0 && v != NULL && (i++, 1))
        if (ARG("--root")) root = v;
        else if (ARG("--seq")) seq = v;
        else if (ARG("--det3d")) det3d = v;
        else if (ARG("--det2d")) det2d = v;
        else if (ARG("--out")) out_path = v;
        else if (ARG("--stats")) stats_path = v;
        else if (strcmp(a, "--no-kod") == 0) cfg.enable_kod = false;
        else if (strcmp(a, "--no-refine") == 0) cfg.enable_refine = false;
        else if (strcmp(a, "--no-add") == 0 || strcmp(a, "--no-track") == 0) { /* stages not built yet: off */ }
        else if (strcmp(a, "--baseline") == 0) { cfg.enable_kod = false; cfg.enable_refine = false; }
        else if (strcmp(a, "--quiet") == 0) quiet = 1;
        else if (ARG("--matching")) {
            if (strcmp(v, "one-sided") == 0) cfg.match.mode = GOOD_MATCH_ONE_SIDED;
            else if (strcmp(v, "mutual") == 0) cfg.match.mode = GOOD_MATCH_MUTUAL;
            else { usage(); return 2; }
        }
        else if (ARG("--alpha")) cfg.match.alpha = strtof(v, NULL);
        else if (ARG("--gate-rel")) cfg.match.gate_rel = strtof(v, NULL);
        else if (ARG("--gate-iou")) cfg.match.gate_iou = strtof(v, NULL);
        else if (ARG("--maxeval")) cfg.refine.maxeval = (uint16_t)atoi(v);
        else if (ARG("--vars")) cfg.refine.var_mask = (uint8_t)strtol(v, NULL, 0);
        else if (ARG("--w-ground")) cfg.refine.w_ground = strtof(v, NULL);
        else if (ARG("--w-ratio")) cfg.refine.w_ratio = strtof(v, NULL);
        else if (ARG("--bound-xy")) cfg.refine.bound_xy_m = strtof(v, NULL);
        else if (ARG("--bound-yaw")) cfg.refine.bound_yaw_rad = strtof(v, NULL);
        else if (ARG("--bound-size")) cfg.refine.bound_size_rel = strtof(v, NULL);
        else if (ARG("--score-boost")) cfg.score_boost = strtof(v, NULL);
        else if (ARG("--score-fuse")) {
            if (strcmp(v, "lidar") == 0) cfg.score_fuse = GOOD_FUSE_LIDAR;
            else if (strcmp(v, "noisy-or") == 0) cfg.score_fuse = GOOD_FUSE_NOISY_OR;
            else if (strcmp(v, "mean") == 0) cfg.score_fuse = GOOD_FUSE_MEAN;
            else if (strcmp(v, "boost") == 0) cfg.score_fuse = GOOD_FUSE_BOOST;
            else { usage(); return 2; }
        }
        else if (ARG("--kod-thr")) {
            if (parse_class_thr(v, cfg.kod_threshold) != 0) { usage(); return 2; }
        }
        else { fprintf(stderr, "good-kitti: unknown or incomplete argument '%s'\n", a); usage(); return 2; }
#undef ARG
    }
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
    if (strcmp(det3d, "pointgnn") == 0) {
        /* Point-GNN's raw scores are about 0..160 */
        cfg.score3d.kind = GOOD_SCORE_LOGISTIC;
        cfg.score3d.offset = 10.0f;
        cfg.score3d.scale = 10.0f;
    }
    snprintf(path, sizeof path, "%s/training/calib/%s.txt", root, seq);
    if (kitti_read_calib(path, &kc) != 0) {
        return 1;
    }
    snprintf(path, sizeof path, "%s/training/image_02/%s/000000.png", root, seq);
    (void)kitti_png_size(path, &img_w, &img_h); /* else KITTI's usual 1242 x 375 */
    memset(&calib, 0, sizeof calib);
    calib.n_cameras = 1;
    kitti_camera(&kc, (float)img_w, (float)img_h, (1u << GOOD_CLASS_CAR) | (1u << GOOD_CLASS_PEDESTRIAN),
                 &calib.cam[0]);
    n_frames = kitti_seq_frames(root, seq);
    if (n_frames < 0) {
        fprintf(stderr, "good-kitti: sequence %s not in %s/seqmaps/dev.seqmap\n", seq, root);
        return 1;
    }
    for (i = 0; i < 3; i++) {
        if (strcmp(det3d, "pointgnn") == 0 && i > 0) {
            break; /* Point-GNN: Car only */
        }
        snprintf(path, sizeof path, "%s/detections/%s/%s/%s.txt", root, det3d, cls3[i], seq);
        if (kitti_read_dets(path, det3d, (int16_t)i, &d3, &n_bad) < 0) {
            return 1;
        }
    }
    for (i = 0; i < 2; i++) {
        snprintf(path, sizeof path, "%s/detections/%s/%s/%s.txt", root, det2d, cls3[i], seq);
        if (kitti_read_dets(path, "rrc", (int16_t)i, &d2, &n_bad) < 0) {
            return 1;
        }
    }
    if ((st = good_fuser_init(&fuser, &cfg, &calib)) < 0) {
        fprintf(stderr, "good-kitti: good_fuser_init: %s\n", good_status_str(st));
        return 1;
    }
    out = fopen(out_path, "w");
    if (out == NULL) {
        perror(out_path);
        return 1;
    }
    memset(&tot, 0, sizeof tot);
    {
        /* detections grouped by frame (the files are sorted by frame within a class) */
        static good_box3d_t b3[4096];
        static int b3_src[4096];
        static good_box2d_t b2[4096];
        static good_object_t objs[GOOD_MAX_OBJECTS];
        size_t k;
        int *order3 = calloc(d3.n + 1, sizeof *order3), *order2 = calloc(d2.n + 1, sizeof *order2);
        /* stable sort indices by frame */
        for (k = 0; k < d3.n; k++) order3[k] = (int)k;
        for (k = 0; k < d2.n; k++) order2[k] = (int)k;
        for (k = 1; k < d3.n; k++) {
            int x = order3[k];
            size_t j = k;
            while (j > 0 && d3.d[order3[j - 1]].frame > d3.d[x].frame) { order3[j] = order3[j - 1]; j--; }
            order3[j] = x;
        }
        for (k = 1; k < d2.n; k++) {
            int x = order2[k];
            size_t j = k;
            while (j > 0 && d2.d[order2[j - 1]].frame > d2.d[x].frame) { order2[j] = order2[j - 1]; j--; }
            order2[j] = x;
        }
        for (frame = 0; frame < n_frames; frame++) {
            good_frame_t fr;
            good_fuse_stats_t s;
            size_t n3 = 0, n2 = 0, no = 0;
            int64_t t0, t1;
            memset(&fr, 0, sizeof fr);
            while (i3 < d3.n && d3.d[order3[i3]].frame < frame) i3++;
            while (i3 < d3.n && d3.d[order3[i3]].frame == frame) {
                const kitti_det_t *d = &d3.d[order3[i3++]];
                if (n3 < 4096) {
                    kitti_cam_to_lidar(&kc, &d->cam, &b3[n3]);
                    b3[n3].score = d->score;
                    b3[n3].class_id = d->class_id;
                    b3_src[n3] = (int)n3;
                    n3++;
                }
            }
            while (i2 < d2.n && d2.d[order2[i2]].frame < frame) i2++;
            while (i2 < d2.n && d2.d[order2[i2]].frame == frame) {
                const kitti_det_t *d = &d2.d[order2[i2++]];
                if (n2 < 4096) {
                    b2[n2].u_min = d->box2d[0];
                    b2[n2].v_min = d->box2d[1];
                    b2[n2].u_max = d->box2d[2];
                    b2[n2].v_max = d->box2d[3];
                    b2[n2].score = d->score;
                    b2[n2].class_id = d->class_id;
                    n2++;
                }
            }
            fr.t_us = (int64_t)frame * 100000; /* 10 Hz */
            fr.boxes3d = b3;
            fr.n_boxes3d = n3;
            fr.cam[0].boxes = b2;
            fr.cam[0].n_boxes = n2;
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
                if (good_project_box3d(fuser.M[0], 0.1f, &o->box, (float)img_w, (float)img_h, &r, &fl) < 0 ||
                    !(fl & GOOD_PROJ_IN_IMAGE)) {
                    r.u_min = r.v_min = r.u_max = r.v_max = 0.0f; /* outside the image */
                }
                alpha = good_wrap_pi_d(cb.ry - atan2(cb.x, cb.z));
                fprintf(out, "%d -1 %s -1 -1 %.6f %.4f %.4f %.4f %.4f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n",
                        frame, kitti_class_name(o->box.class_id), alpha, (double)r.u_min, (double)r.v_min,
                        (double)r.u_max, (double)r.v_max, cb.h, cb.w, cb.l, cb.x, cb.y, cb.z, cb.ry,
                        (double)o->box.score);
            }
        }
        free(order3);
        free(order2);
        (void)b3_src;
    }
    fclose(out);
    {
        FILE *sf = stats_path ? fopen(stats_path, "w") : stderr;
        if (sf == NULL) {
            perror(stats_path);
            return 1;
        }
        if (!quiet || stats_path) {
            fprintf(sf, "seq %s det3d %s det2d %s malformed_lines %zu\n", seq, det3d, det2d, n_bad);
            print_stats(sf, &tot, n_frames, us_total, us_max);
        }
        if (stats_path) fclose(sf);
    }
    good_fuser_deinit(&fuser);
    kitti_det_list_free(&d3);
    kitti_det_list_free(&d2);
    return 0;
}
