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
#include "kitti_io.h"

static void usage(void)
{
    fputs("usage: good-kitti --root DIR --seq SEQ --det3d pointrcnn|pointgnn --det2d rrc --out FILE\n"
          "  stage switches: --no-kod --no-refine --no-add --no-track --baseline (every stage off)\n"
          "  --matching one-sided|mutual   (default mutual)\n"
          "  extensions: --alpha A  --gate-rel R  --gate-iou I  --maxeval N  --max-refine N  --vars MASK\n"
          "              --score-fuse lidar|noisy-or|mean|boost  --score-boost B\n"
          "              --kod-thr CLASS=T (normalised score; repeatable)  --kod-min-height PX\n"
          "              --kod-max-occlusion SHARE\n"
          "              --w-ground W  --w-ratio W\n"
          "              --bound-xy M  --bound-yaw R  --bound-size REL\n"
          "              --stats FILE  --objects FILE (provenance per result line)  --quiet\n",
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
    const char *objects_path = NULL;
    FILE *objects = NULL;
    static good_fuser_t fuser; /* the library's state: static storage */
    static good_fuser_config_t cfg;
    good_calib_t calib;
    kitti_calib_t kc;
    kitti_seq_t ks;
    float M_img_lidar[12];
    int i, n_frames, frame, quiet = 0, img_w, img_h;
    FILE *out;
    totals_t tot;
    double us_total = 0.0, us_max = 0.0;
    good_status_t st;

    good_fuser_config_default(&cfg);
    cfg.clock_us = clock_us;
    /* per-detector defaults, set before the arguments so that these override them */
    for (i = 1; i + 1 < argc; i++) {
        if (strcmp(argv[i], "--det3d") == 0 && strcmp(argv[i + 1], "pointgnn") == 0) {
            /* Point-GNN's raw scores are about 0..160; on the dev sequences noisy-OR
             * ranked best, and keep-or-delete above 0.3 cost BEV hard AP (docs/EVALUATION.md) */
            cfg.score3d.kind = GOOD_SCORE_LOGISTIC;
            cfg.score3d.offset = 25.0f; /* about the median raw score: 0.5 */
            cfg.score3d.scale = 20.0f;  /* the 90th percentile (95) maps to 0.97, not to 1 - 1e-7 */
            cfg.score_fuse = GOOD_FUSE_NOISY_OR;
            cfg.kod_threshold[GOOD_CLASS_CAR] = 0.3f;
        }
    }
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
        else if (ARG("--objects")) objects_path = v;
        else if (strcmp(a, "--no-kod") == 0) cfg.enable_kod = false;
        else if (strcmp(a, "--no-refine") == 0) cfg.enable_refine = false;
        else if (strcmp(a, "--no-add") == 0 || strcmp(a, "--no-track") == 0) { /* stages not built yet: off */ }
        else if (strcmp(a, "--baseline") == 0) {
            /* every stage off: the 3D detections pass through with their own (normalised) score */
            cfg.enable_match = false;
            cfg.enable_kod = false;
            cfg.enable_refine = false;
        }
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
        else if (ARG("--max-refine")) cfg.max_refine = (uint16_t)atoi(v);
        else if (ARG("--kod-min-height")) cfg.kod_min_height_px = strtof(v, NULL);
        else if (ARG("--kod-max-occlusion")) cfg.kod_max_occlusion = strtof(v, NULL);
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
    if (kitti_seq_load(root, seq, det3d, det2d, &ks) != 0) {
        return 1;
    }
    kc = ks.calib;
    calib = ks.good_calib;
    img_w = ks.img_w;
    img_h = ks.img_h;
    n_frames = ks.n_frames;
    good_camera_matrix(&calib.cam[0], M_img_lidar);
    if ((st = good_fuser_init(&fuser, &cfg, &calib)) < 0) {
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
