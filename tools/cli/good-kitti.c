/* SPDX-License-Identifier: MIT */
/*
 * good-kitti: the fusion over one KITTI tracking sequence (stable command line), or over a list of
 * KITTI object frames (--layout object).
 *
 *   good-kitti --root DIR --seq SEQ --det3d NAME --det2d rrc --out FILE [--config FILE]... [--print-config]
 *              [--no-kod] [--no-refine] [--no-add] [--no-track] [--baseline]
 *              [--matching one-sided|mutual] [extensions, see usage()]
 *   good-kitti --layout object --root DIR --frames val|train|all|ID[,ID...] --det3d pointgnn|none
 *              --det2d fpointnet --out DIR [--image-size WxH] [the same stage switches and extensions]
 *
 * Reads the ../shared/data/kitti_tracking layout, converts the camera-frame
 * detections to the LiDAR frame, runs good_fuser_step per frame and writes
 * the KITTI tracking result format with a score column (camera coordinates
 * as label_02). Counters of the whole sequence go to stderr (or --stats).
 * --det3d NAME reads ROOT/detections/NAME (or the folder det3d.dir of the configuration) with the settings
 * of the configuration's `detector.NAME.` section (pointrcnn and pointgnn are built in: fuse_cli.h); a
 * third detector is a section of a --config file and its folder, not a code change (docs/CONFIG.md).
 * The object layout (../shared/data/kitti_object) has one calibration per frame and no sequence: each
 * frame gets a fuser of its own (initialised with its calibration, so nothing carries over), no tracker,
 * and its own DIR/NNNNNN.txt in the KITTI object result format; --stats adds one line per frame.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <sys/stat.h>

#include "good/good.h"
#include "good/good_fuser.h"
#include "good/good_track.h"
#include "cli_args.h"
#include "fuse_cli.h"
#include "can_out.h"
#include "kitti_io.h"
#include "tool_clock.h"

static void usage(FILE *f)
{
    fputs("usage: good-kitti --root DIR --seq SEQ --det3d NAME --det2d rrc --out FILE [--seqmap FILE]\n"
          "       (NAME: pointrcnn, pointgnn, or a detector of a --config file with ROOT/detections/NAME)\n"
          "       good-kitti --layout object --root DIR --frames val|train|all|ID[,ID...] --det3d pointgnn|none\n"
          "                  --det2d fpointnet --out DIR [--image-size WxH]\n"
          "  --layout tracking|object  (default tracking). object: KITTI object frames, each independent (a fuser\n"
          "              per frame, its own calib; no tracker: --no-track implied, --track-* refused), results in\n"
          "              DIR/NNNNNN.txt (KITTI object format); --image-size: the size of the frames without\n"
          "              training/image_2/NNNNNN.png (default 1242x375; --stats says which per frame)\n"
          "  --oxts none|auto|FILE  ego poses for the tracker (tracking layout; default none; auto:\n"
          "              ROOT/training/oxts/SEQ.txt where it exists, with calib's Tr_imu_to_velo; the devkit's\n"
          "              oxts-to-pose): tracks in the first frame's LiDAR frame, velocities over ground; without\n"
          "              poses, relative to the sensor\n"
          "  --poses-out FILE  the poses the tracker is given, a line per frame: frame R (9, row-major) t (3),\n"
          "              LiDAR(i) -> LiDAR(0)\n",
          f);
    fuse_cli_usage(f);
    can_out_usage(f);
    fputs("  calibration drift (the fuser's T_cam_lidar only; conversions and output keep the true one):\n"
          "              --calib-rot-deg roll|pitch|yaw=DEG  --calib-trans-m x|y|z=M  (LiDAR axes; repeatable,\n"
          "              composed in order: T_cam_lidar' = T_cam_lidar * D1 * D2 ...)\n"
          "exit codes: 0 ok, 1 runtime error (an input missing or unreadable, no frame fused), 2 usage\n",
          f);
}

/* --calib-rot-deg / --calib-trans-m: D = D * (rotation about a LiDAR axis | translation along one).
 * roll is about x (forward), pitch about y (left), yaw about z (up), counter-clockwise. */
static int calib_delta_arg(double D[12], const char *v, int is_rot)
{
    static const char *const rot_names[3] = {"roll", "pitch", "yaw"};
    static const char *const trans_names[3] = {"x", "y", "z"};
    const char *eq = strchr(v, '=');
    double k[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}, out[12], x;
    char *end;
    int ax = -1, r, c;
    if (eq == NULL) return -1;
    for (r = 0; r < 3; r++) {
        const char *n = is_rot ? rot_names[r] : trans_names[r];
        if (strlen(n) == (size_t)(eq - v) && strncmp(v, n, (size_t)(eq - v)) == 0) ax = r;
    }
    x = strtod(eq + 1, &end);
    if (ax < 0 || end == eq + 1 || *end != '\0' || !isfinite(x)) return -1;
    if (is_rot) {
        const double a = x * 3.14159265358979323846 / 180.0, ca = cos(a), sa = sin(a);
        const int i = (ax + 1) % 3, j = (ax + 2) % 3; /* the plane rotated: (y,z), (z,x), (x,y) */
        k[4 * i + i] = ca;
        k[4 * i + j] = -sa;
        k[4 * j + i] = sa;
        k[4 * j + j] = ca;
    } else {
        k[4 * ax + 3] = x;
    }
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 4; c++) {
            out[4 * r + c] = D[4 * r] * k[c] + D[4 * r + 1] * k[4 + c] + D[4 * r + 2] * k[8 + c] +
                             (c == 3 ? D[4 * r + 3] : 0.0);
        }
    }
    memcpy(D, out, sizeof out);
    return 0;
}

/* the fuser's calibration: calib with T_cam_lidar' = T_cam_lidar * D (double, from the file's values) */
static void drift_calib(const kitti_calib_t *kc, const double D[12], good_calib_t *calib_fuser)
{
    int r, c;
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 4; c++) {
            const double v = kc->T_cam_lidar[4 * r] * D[c] + kc->T_cam_lidar[4 * r + 1] * D[4 + c] +
                             kc->T_cam_lidar[4 * r + 2] * D[8 + c] + (c == 3 ? kc->T_cam_lidar[4 * r + 3] : 0.0);
            if (c < 3) calib_fuser->cam[0].T_cam_lidar.R[3 * r + c] = (float)v;
            else calib_fuser->cam[0].T_cam_lidar.t[r] = (float)v;
        }
    }
}

typedef struct totals {
    uint64_t v[64];
} totals_t;

#define STAT_FIELDS(X)                                                                                       \
    X(n_in_3d) X(n_in_2d) X(drop_3d_invalid) X(drop_3d_class) X(drop_3d_capacity) X(drop_3d_output)      \
    X(drop_2d_invalid) X(drop_2d_class) X(drop_2d_capacity) X(drop_2d_camera) X(drop_2d_outside)          \
    X(n_matched) X(n_matched_2d) X(n_unmatched_2d) X(n_refined) X(n_matched_unrefined) X(n_refine_skipped) X(n_refine_gated) X(n_kept) \
    X(n_deleted) X(n_added) X(add_off) X(add_ineligible) X(add_explained) X(add_horizon) X(add_no_points)      \
    X(add_duplicate) X(add_capacity) X(n_points_in) X(points_subsampled) X(points_rejected) X(points_decimated) \
    X(n_cameras_missing) X(n_out) X(refine_evals)

static void add_stats(totals_t *t, const good_fuser_stats_t *s)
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

/* One frame of the object layout, for --stats. */
typedef struct object_frame_info {
    int id, img_w, img_h;
    const char *img_from; /* "png", "option" (--image-size) or "default" */
    const char *scan;     /* "velodyne", "velodyne_reduced" or "none" */
    const char *det3d_file; /* "ok", "missing" or "none" (--det3d none) */
    good_fuser_stats_t s;
} object_frame_info_t;

static void print_frame_stats(FILE *f, const object_frame_info_t *fi)
{
    fprintf(f, "frame %06d image %dx%d %s scan %s det3d_file %s", fi->id, fi->img_w, fi->img_h, fi->img_from,
            fi->scan, fi->det3d_file);
#define PR(name) fprintf(f, " %s %llu", #name, (unsigned long long)fi->s.name);
    STAT_FIELDS(PR)
#undef PR
    fputc('\n', f);
}

/* What the object layout takes from the command line besides the shared flags. */
typedef struct object_args {
    const char *root, *frames, *det3d, *det2d, *out_dir;
    int img_w, img_h;     /* for frames without training/image_2/NNNNNN.png */
    int img_from_option;  /* --image-size was given */
    const double *calib_D;
    int calib_drift;
} object_args_t;

/* The 2D detections of every frame: grouped by frame id, read once. */
static int load_fpointnet(const char *root, kitti_det_list_t *d2, size_t *n_bad, int *n_missing)
{
    static const char *const files[2] = {"rgb_detection_val.txt", "rgb_detection_train.txt"};
    char path[4096];
    int k, r;
    for (k = 0; k < 2; k++) {
        (void)snprintf(path, sizeof path, "%s/detections/fpointnet_rgb_2d/%s", root, files[k]);
        if ((r = kitti_read_fpointnet(path, d2, n_bad)) < 0) {
            fprintf(stderr, "good-kitti: %s: no memory\n", path);
            return -1;
        }
        *n_missing += r == 1;
    }
    return 0;
}

/* --layout object: every frame of the list through a fuser initialised for it; 0, 1 (error) */
static int run_object(const object_args_t *a, fuse_cli_t *opt, can_out_t *can, good_fuser_t *fuser)
{
    static good_object_t fused[GOOD_MAX_OBJECTS];
    kitti_det_list_t d2 = {0}, d3 = {0};
    object_frame_info_t *info = NULL;
    int *ids = NULL;
    long n_ids, fi;
    size_t n_bad = 0, ws_bytes, scan_cap = 0, k;
    float *scan = NULL;
    void *ws = NULL;
    int n_scans = 0, n_scans_reduced = 0, n_det2d_missing = 0, n_det3d_missing = 0, n_png = 0, n_opt = 0, rc = 1;
    FILE *objects = NULL;
    totals_t tot;
    double us_total = 0.0, us_max = 0.0;
    good_status_t st;

    memset(&tot, 0, sizeof tot);
    if ((n_ids = kitti_object_frames(a->root, a->frames, &ids)) < 0) {
        return 1;
    }
    for (fi = 0; fi < n_ids; fi++) { /* every frame needs its calibration: check before writing anything */
        char path[4096];
        FILE *f;
        (void)snprintf(path, sizeof path, "%s/training/calib/%06d.txt", a->root, ids[fi]);
        if ((f = fopen(path, "r")) == NULL) {
            fprintf(stderr, "good-kitti: frame %06d has no calibration: %s: %s\n", ids[fi], path, strerror(errno));
            goto done;
        }
        fclose(f);
    }
    info = calloc((size_t)n_ids, sizeof *info);
    if (info == NULL || load_fpointnet(a->root, &d2, &n_bad, &n_det2d_missing) != 0) {
        goto done;
    }
    ws_bytes = good_fuser_workspace_bytes(&opt->cfg);
    if (ws_bytes == 0u || posix_memalign(&ws, 16, ws_bytes) != 0) {
        ws = NULL;
        fprintf(stderr, "good-kitti: workspace of %zu bytes: no memory\n", ws_bytes);
        goto done;
    }
    if (mkdir(a->out_dir, 0777) != 0 && errno != EEXIST) {
        perror(a->out_dir);
        goto done;
    }
    if (can_out_open(can) < 0) {
        goto done;
    }
    if (opt->objects_path != NULL) {
        if ((objects = fopen(opt->objects_path, "w")) == NULL) {
            perror(opt->objects_path);
            goto done;
        }
        kitti_write_objects_header(objects);
    }
    for (fi = 0; fi < n_ids; fi++) {
        object_frame_info_t *inf = &info[fi];
        const int id = ids[fi];
        char path[4096];
        kitti_calib_t kc;
        good_calib_t calib, calib_fuser;
        float M_img_lidar[12];
        good_box3d_t *b3 = NULL;
        good_box2d_t *b2 = NULL;
        size_t n3 = 0, n2 = 0, no;
        good_frame_t fr;
        good_fuser_track_result_t res;
        FILE *out;
        int64_t t0, t1;

        inf->id = id;
        (void)snprintf(path, sizeof path, "%s/training/calib/%06d.txt", a->root, id);
        if (kitti_read_calib(path, &kc) != 0) {
            goto done;
        }
        (void)snprintf(path, sizeof path, "%s/training/image_2/%06d.png", a->root, id);
        if (kitti_png_size(path, &inf->img_w, &inf->img_h) == 0) {
            inf->img_from = "png";
            n_png++;
        } else {
            inf->img_w = a->img_w;
            inf->img_h = a->img_h;
            inf->img_from = a->img_from_option ? "option" : "default";
            n_opt += a->img_from_option;
        }
        memset(&calib, 0, sizeof calib);
        calib.n_cameras = 1;
        kitti_camera(&kc, (float)inf->img_w, (float)inf->img_h,
                     (1u << GOOD_CLASS_CAR) | (1u << GOOD_CLASS_PEDESTRIAN) | (1u << GOOD_CLASS_CYCLIST), &calib.cam[0]);
        good_camera_matrix(&calib.cam[0], M_img_lidar); /* the output's 2D boxes: the true calibration */
        calib_fuser = calib;
        if (a->calib_drift) {
            drift_calib(&kc, a->calib_D, &calib_fuser);
        }
        /* this frame's detections: 3D from its own file, 2D from the lists read at start-up */
        d3.n = 0;
        if (strcmp(a->det3d, "none") == 0) {
            inf->det3d_file = "none";
        } else {
            int r;
            (void)snprintf(path, sizeof path, "%s/detections/pointgnn_car_val/%06d.txt", a->root, id);
            if ((r = kitti_read_object_result(path, id, &d3, &n_bad)) < 0) {
                fprintf(stderr, "good-kitti: %s: no memory\n", path);
                goto done;
            }
            inf->det3d_file = r == 1 ? "missing" : "ok";
            n_det3d_missing += r == 1;
        }
        b3 = calloc(d3.n + 1u, sizeof *b3);
        b2 = calloc(d2.n + 1u, sizeof *b2);
        if (b3 == NULL || b2 == NULL) {
            free(b3);
            free(b2);
            goto done;
        }
        for (k = 0; k < d3.n; k++) {
            kitti_cam_to_lidar(&kc, &d3.d[k].cam, &b3[n3]);
            b3[n3].score = d3.d[k].score;
            b3[n3].class_id = d3.d[k].class_id;
            n3++;
        }
        for (k = 0; k < d2.n; k++) { /* in file order */
            if (d2.d[k].frame == id) {
                good_box2d_t *b = &b2[n2++];
                b->u_min = d2.d[k].box2d[0];
                b->v_min = d2.d[k].box2d[1];
                b->u_max = d2.d[k].box2d[2];
                b->v_max = d2.d[k].box2d[3];
                b->score = d2.d[k].score;
                b->class_id = d2.d[k].class_id;
            }
        }
        memset(&fr, 0, sizeof fr);
        fr.t_us = (int64_t)fi * 100000; /* the list's order at 10 Hz: only the CAN output sees it */
        fr.boxes3d = b3;
        fr.n_boxes3d = n3;
        fr.cam[0].boxes = b2;
        fr.cam[0].n_boxes = n2;
        fr.cam[0].present = true;
        { /* training/velodyne/NNNNNN.bin, else velodyne_reduced/ */
            const char *kind = kitti_scan_path(a->root, NULL, id, path, sizeof path);
            const long np = kind != NULL ? kitti_read_scan(path, &scan, &scan_cap) : -1;
            inf->scan = "none";
            if (np >= 0) {
                fr.points = scan;
                fr.n_points = (size_t)np;
                inf->scan = kind;
                n_scans++;
                n_scans_reduced += strcmp(kind, "velodyne_reduced") == 0;
            }
        }
        /* a fuser of the frame's own: its calibration, and no state of the frame before */
        if ((st = good_fuser_init(fuser, &opt->cfg, &calib_fuser)) < 0 ||
            (st = good_fuser_set_workspace(fuser, ws, ws_bytes)) < 0) {
            fprintf(stderr, "good-kitti: frame %06d: good_fuser_init: %s\n", id, good_status_str(st));
            free(b3);
            free(b2);
            goto done;
        }
        t0 = tool_clock_us(NULL);
        st = good_fuser_track_step(fuser, NULL, &fr, NULL, fused, GOOD_MAX_OBJECTS, NULL, 0, &res, &inf->s, NULL);
        t1 = tool_clock_us(NULL);
        good_fuser_deinit(fuser);
        free(b3);
        free(b2);
        if (st < 0) {
            fprintf(stderr, "good-kitti: frame %06d: %s\n", id, good_status_str(st));
            goto done;
        }
        us_total += (double)(t1 - t0);
        if ((double)(t1 - t0) > us_max) us_max = (double)(t1 - t0);
        add_stats(&tot, &inf->s);
        no = res.n_objs;
        if (can_out_frame(can, res.objs, no, fr.t_us) < 0) {
            goto done;
        }
        (void)snprintf(path, sizeof path, "%s/%06d.txt", a->out_dir, id);
        if ((out = fopen(path, "w")) == NULL) { /* an empty file when nothing is left */
            perror(path);
            goto done;
        }
        for (k = 0; k < no; k++) {
            kitti_write_object_result(out, objects, id, &kc, M_img_lidar, (float)inf->img_w, (float)inf->img_h,
                                      &res.objs[k]);
        }
        if (fclose(out) != 0) {
            perror(path);
            goto done;
        }
    }
    {
        FILE *sf = opt->stats_path ? fopen(opt->stats_path, "w") : stderr;
        if (sf == NULL) {
            perror(opt->stats_path);
            goto done;
        }
        if (!opt->quiet || opt->stats_path) {
            fprintf(sf, "layout object frames %s det3d %s det2d %s malformed_lines %zu scans %d scans_full %d "
                        "scans_reduced %d det3d_files_missing %d det2d_files_missing %d images_png %d "
                        "images_option %d images_default %d\n",
                    a->frames, a->det3d, a->det2d, n_bad, n_scans, n_scans - n_scans_reduced, n_scans_reduced,
                    n_det3d_missing, n_det2d_missing, n_png, n_opt, (int)n_ids - n_png - n_opt);
            print_stats(sf, &tot, (int)n_ids, us_total, us_max);
            can_out_print_stats(can, sf);
            for (fi = 0; fi < n_ids; fi++) {
                print_frame_stats(sf, &info[fi]);
            }
        }
        if (opt->stats_path) fclose(sf);
    }
    if (can_out_close(can) < 0) {
        fprintf(stderr, "good-kitti: closing the CAN output failed\n");
        goto done;
    }
    rc = 0;
done:
    if (objects != NULL) {
        fclose(objects);
    }
    kitti_det_list_free(&d2);
    kitti_det_list_free(&d3);
    free(info);
    free(ids);
    free(scan);
    free(ws);
    return rc;
}

/* --oxts auto|FILE: the poses of the sequence's frames (LiDAR(i) -> LiDAR(0)), as the tracker takes them, into
 * *poses (malloc'd, or NULL when auto finds no file), their count into *n_poses. Returns 0, or -1 (message on
 * stderr; nothing held). */
static int load_poses(const char *root, const char *seq, const char *oxts, int n_frames, good_pose3_t **poses,
                      long *n_poses)
{
    char path[4096], cpath[4096];
    struct stat sb;
    double Tiv[12], (*T)[12];
    long n_bad = 0, i;
    int k;
    const int auto_ = strcmp(oxts, "auto") == 0;
    *poses = NULL;
    *n_poses = 0;
    if (auto_) {
        (void)snprintf(path, sizeof path, "%s/training/oxts/%s.txt", root, seq);
    } else {
        (void)snprintf(path, sizeof path, "%s", oxts);
    }
    (void)snprintf(cpath, sizeof cpath, "%s/training/calib/%s.txt", root, seq);
    if (stat(path, &sb) != 0) {
        if (auto_) {
            return 0; /* no oxts: the sensor frame */
        }
        fprintf(stderr, "good-kitti: --oxts %s: no such file\n", path);
        return -1;
    }
    if (kitti_read_imu_to_velo(cpath, Tiv) != 0) {
        fprintf(stderr, "good-kitti: %s: no Tr_imu_to_velo (or Tr_imu_velo) for the poses of %s\n", cpath, path);
        return -1;
    }
    T = malloc(sizeof *T * (size_t)(n_frames > 0 ? n_frames : 1));
    *poses = malloc(sizeof **poses * (size_t)(n_frames > 0 ? n_frames : 1));
    if (T == NULL || *poses == NULL) {
        fprintf(stderr, "good-kitti: no memory for %d poses\n", n_frames);
        free(T);
        free(*poses);
        *poses = NULL;
        return -1;
    }
    *n_poses = kitti_read_oxts_poses(path, Tiv, T, n_frames, &n_bad);
    for (i = 0; i < *n_poses; i++) { /* double (map differences) -> the tracker's float pose */
        for (k = 0; k < 9; k++) {
            (*poses)[i].R[k] = (float)T[i][4 * (k / 3) + k % 3];
        }
        for (k = 0; k < 3; k++) {
            (*poses)[i].t[k] = (float)T[i][4 * k + 3];
        }
    }
    free(T);
    if (*n_poses < 0) {
        fprintf(stderr, "good-kitti: %s: unreadable, or Tr_imu_to_velo is singular\n", path);
        free(*poses);
        *poses = NULL;
        *n_poses = 0;
        return -1;
    }
    if (*n_poses < n_frames) {
        fprintf(stderr, "good-kitti: %s: poses for frames 0-%ld of %d (%ld unreadable lines): the rest run in the "
                        "sensor frame\n", path, *n_poses - 1, n_frames, n_bad);
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *root = NULL, *seq = NULL, *det3d = NULL, *det2d = NULL, *out_path = NULL, *stats_path;
    const char *objects_path, *layout = "tracking", *frames_spec = NULL, *image_size = NULL;
    const char *seqmap = NULL; /* --seqmap FILE: the frame count (else ROOT/seqmaps/dev.seqmap, labels, ...) */
    const char *oxts = "none", *poses_out = NULL; /* --oxts (opt in: not measured on KITTI here), --poses-out */
    good_pose3_t *poses = NULL;                   /* LiDAR(i) -> LiDAR(0), from the oxts */
    long n_poses = 0;
    static fuse_cli_t opt; /* the config lives here: the fuser keeps a pointer to it */
    static can_out_t can;  /* --can-log / --can: CAN output of the final objects */
    FILE *objects = NULL;
    static good_fuser_t fuser; /* the library's state: static storage */
    static good_track_state_t tracker; /* the tracker's state (about 180 KB): static storage */
    good_track_stats_t ts_tot;
    good_calib_t calib;
    good_calib_t calib_fuser; /* what the fuser is given: calib, or calib with a drifted T_cam_lidar */
    double calib_D[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}; /* --calib-*: the drift, LiDAR frame */
    int calib_drift = 0;
    kitti_calib_t kc;
    kitti_seq_t ks;
    void *ws;
    size_t ws_bytes, scan_cap = 0;
    float *scan = NULL;
    int n_scans = 0, n_scans_reduced = 0;
    float M_img_lidar[12];
    int i, n_frames, frame, quiet, img_w, img_h;
    FILE *out;
    totals_t tot;
    double us_total = 0.0, us_max = 0.0;
    good_status_t st;

    cli_set_prog("good-kitti");
    if (cli_std_flags(argc, argv, usage)) {
        return CLI_EXIT_OK;
    }
    if ((i = fuse_cli_init(&opt, argc, argv)) != 0) {
        return i;
    }
    can_out_init(&can);
    opt.can_cfg = &can.cfg; /* the can.* keys */
    if ((i = fuse_cli_config(&opt, argc, argv)) != 0) {
        return i;
    }
    opt.cfg.clock_us = tool_clock_us;
    for (i = 1; i + 1 < argc; i++) { /* the layout decides which flags are taken */
        if (strcmp(argv[i], "--layout") == 0) layout = argv[i + 1];
    }
    if (strcmp(layout, "tracking") != 0 && strcmp(layout, "object") != 0) {
        fprintf(stderr, "good-kitti: --layout must be tracking or object\n");
        return 2;
    }
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int r;
#define ARG(name) (strcmp(a, name) == 0 && v != NULL && (i++, 1))
        if (layout[0] == 'o' && strncmp(a, "--track-", 8) == 0) {
            fprintf(stderr, "good-kitti: %s: the object layout has no tracker (its frames are not a sequence)\n", a);
            return 2;
        }
        r = fuse_cli_arg(&opt, argc, argv, &i);
        if (r > 0) continue;
        if (r < 0) return CLI_EXIT_USAGE;
        if ((r = can_out_arg(&can, argc, argv, &i)) != 0) {
            if (r < 0) return CLI_EXIT_USAGE;
            continue;
        }
        if (ARG("--root")) root = v;
        else if (ARG("--layout")) layout = v;
        else if (layout[0] == 'o' && ARG("--frames")) frames_spec = v;
        else if (layout[0] == 'o' && ARG("--image-size")) image_size = v;
        else if (layout[0] == 't' && ARG("--seq")) seq = v;
        else if (layout[0] == 't' && ARG("--seqmap")) seqmap = v;
        else if (layout[0] == 't' && ARG("--oxts")) oxts = v;
        else if (layout[0] == 't' && ARG("--poses-out")) poses_out = v;
        else if (ARG("--det3d")) det3d = v;
        else if (ARG("--det2d")) det2d = v;
        else if (ARG("--out")) out_path = v;
        else if (ARG("--calib-rot-deg") || ARG("--calib-trans-m")) {
            if (calib_delta_arg(calib_D, v, strcmp(a, "--calib-rot-deg") == 0) != 0) {
                fprintf(stderr, "good-kitti: bad value '%s' for %s\n", v, a);
                return 2;
            }
            calib_drift = 1;
        }
        else if ((layout[0] == 'o' && (strcmp(a, "--seq") == 0 || strcmp(a, "--seqmap") == 0 ||
                                       strcmp(a, "--oxts") == 0 || strcmp(a, "--poses-out") == 0)) ||
                 (layout[0] == 't' && (strcmp(a, "--frames") == 0 || strcmp(a, "--image-size") == 0))) {
            const char *other = layout[0] == 'o' ? "tracking" : "object";
            fprintf(stderr, "good-kitti: %s is an option of the %s layout (--layout %s)\n", a, other, other);
            return 2;
        }
        else if (strcmp(a, "--root") == 0 || strcmp(a, "--layout") == 0 || strcmp(a, "--frames") == 0 ||
                 strcmp(a, "--image-size") == 0 || strcmp(a, "--seq") == 0 || strcmp(a, "--det3d") == 0 ||
                 strcmp(a, "--det2d") == 0 || strcmp(a, "--out") == 0 || strcmp(a, "--calib-rot-deg") == 0 ||
                 strcmp(a, "--calib-trans-m") == 0 || strcmp(a, "--oxts") == 0 ||
                 strcmp(a, "--poses-out") == 0) return cli_missing(a);
        else return cli_unknown(a);
#undef ARG
    }
    if ((i = fuse_cli_done(&opt, "good-kitti")) >= 0) {
        return i;
    }
    stats_path = opt.stats_path;
    objects_path = opt.objects_path;
    quiet = opt.quiet;
    if (layout[0] == 'o') {
        object_args_t oa;
        char tail;
        memset(&oa, 0, sizeof oa);
        oa.root = root;
        oa.frames = frames_spec;
        oa.det3d = det3d;
        oa.det2d = det2d;
        oa.out_dir = out_path;
        oa.img_w = 1242; /* KITTI's usual size where no image is at hand */
        oa.img_h = 375;
        oa.calib_D = calib_D;
        oa.calib_drift = calib_drift;
        if (!root || !frames_spec || !det3d || !det2d || !out_path) {
            fprintf(stderr, "good-kitti: --layout object needs --root, --frames, --det3d, --det2d and --out (see --help)\n");
            return CLI_EXIT_USAGE;
        }
        if (strcmp(det3d, "pointgnn") != 0 && strcmp(det3d, "none") != 0) {
            fprintf(stderr, "good-kitti: --layout object: --det3d must be pointgnn or none\n");
            return 2;
        }
        if (strcmp(det2d, "fpointnet") != 0) {
            fprintf(stderr, "good-kitti: --layout object: --det2d must be fpointnet\n");
            return 2;
        }
        if (image_size != NULL) {
            if (sscanf(image_size, "%dx%d%c", &oa.img_w, &oa.img_h, &tail) != 2 || oa.img_w <= 0 || oa.img_h <= 0) {
                fprintf(stderr, "good-kitti: bad value '%s' for --image-size (WxH, e.g. 1242x375)\n", image_size);
                return 2;
            }
            oa.img_from_option = 1;
        }
        opt.track = false; /* the frames are independent */
        return run_object(&oa, &opt, &can, &fuser);
    }
    if (!root || !seq || !det3d || !det2d || !out_path) {
        fprintf(stderr, "good-kitti: needs --root, --seq, --det3d, --det2d and --out (see --help)\n");
        return CLI_EXIT_USAGE;
    }
    if (strcmp(det2d, "rrc") != 0) {
        fprintf(stderr, "good-kitti: --det2d must be rrc\n");
        return 2;
    }
    { /* the detector's folder: det3d.dir, or its name */
        const char *dir3d = opt.det.dir[0] != '\0' ? opt.det.dir : det3d;
        char path[4096];
        struct stat sb;
        (void)snprintf(path, sizeof path, "%s/detections/%s", root, dir3d);
        if (stat(path, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
            fprintf(stderr, "good-kitti: --det3d %s: no folder %s (det3d.dir names another)\n", det3d, path);
            return CLI_EXIT_RUNTIME;
        }
        if (kitti_seq_load_det(root, seq, dir3d, opt.det.classes,
                               opt.det.format == FUSE_DET_FORMAT_POINTGNN ? "pointgnn" : "kitti", det2d, seqmap,
                               &ks) != 0) {
            return 1;
        }
    }
    kc = ks.calib;
    calib = ks.good_calib;
    img_w = ks.img_w;
    img_h = ks.img_h;
    n_frames = ks.n_frames;
    good_camera_matrix(&calib.cam[0], M_img_lidar); /* the output's 2D boxes: the true calibration */
    calib_fuser = calib;
    if (calib_drift) {
        drift_calib(&kc, calib_D, &calib_fuser); /* only the fuser sees it */
    }
    if ((st = good_fuser_init(&fuser, &opt.cfg, &calib_fuser)) < 0) {
        fprintf(stderr, "good-kitti: good_fuser_init: %s\n", good_status_str(st));
        return 1;
    }
    if (opt.track && (st = good_track_init(&tracker, &opt.track_cfg)) < 0) {
        fprintf(stderr, "good-kitti: good_track_init: %s\n", good_status_str(st));
        return 1;
    }
    memset(&ts_tot, 0, sizeof ts_tot);
    if (strcmp(oxts, "none") != 0 &&
        load_poses(root, seq, oxts, n_frames, &poses, &n_poses) != 0) { /* ego poses from the oxts */
        kitti_seq_free(&ks);
        return 1;
    }
    if (poses_out != NULL) {
        FILE *pf = fopen(poses_out, "w");
        long k;
        if (pf == NULL) {
            perror(poses_out);
            kitti_seq_free(&ks);
            free(poses);
            return 1;
        }
        for (k = 0; k < n_poses; k++) { /* what the tracker is given */
            const float *R = poses[k].R, *t = poses[k].t;
            fprintf(pf, "%ld %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", k, (double)R[0],
                    (double)R[1], (double)R[2], (double)R[3], (double)R[4], (double)R[5], (double)R[6], (double)R[7],
                    (double)R[8], (double)t[0], (double)t[1], (double)t[2]);
        }
        fclose(pf);
    }
    /* the ground grid and the add stage's buffers: one allocation at start-up */
    ws_bytes = good_fuser_workspace_bytes(&opt.cfg);
    ws = NULL;
    if (ws_bytes > 0u && posix_memalign(&ws, 16, ws_bytes) != 0) {
        ws = NULL;
    }
    if (ws == NULL || (st = good_fuser_set_workspace(&fuser, ws, ws_bytes)) < 0) {
        fprintf(stderr, "good-kitti: workspace of %zu bytes: %s\n", ws_bytes, ws ? good_status_str(st) : "no memory");
        return 1;
    }
    if (can_out_open(&can) < 0) {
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
        kitti_write_objects_header(objects);
    }
    memset(&tot, 0, sizeof tot);
    for (frame = 0; frame < n_frames; frame++) {
        static good_object_t fused[GOOD_MAX_OBJECTS];
        static good_object_t tracked[GOOD_TRACK_MAX_DETS + GOOD_MAX_TRACKS];
        const good_object_t *objs = fused;
        good_frame_t fr;
        good_fuser_stats_t s;
        size_t no = 0, k;
        int64_t t0, t1;
        memset(&fr, 0, sizeof fr);
        fr.t_us = (int64_t)frame * 100000; /* 10 Hz */
        fr.boxes3d = ks.b3 + ks.off3[frame];
        fr.n_boxes3d = ks.off3[frame + 1] - ks.off3[frame];
        fr.cam[0].boxes = ks.b2 + ks.off2[frame];
        fr.cam[0].n_boxes = ks.off2[frame + 1] - ks.off2[frame];
        fr.cam[0].present = true;
        { /* LiDAR where training/velodyne/SEQ/ (else velodyne_reduced/SEQ/) has this frame's scan */
            char path[4096];
            const char *kind = kitti_scan_path(root, seq, frame, path, sizeof path);
            const long np = kind != NULL ? kitti_read_scan(path, &scan, &scan_cap) : -1;
            if (np >= 0) {
                fr.points = scan;
                fr.n_points = (size_t)np;
                n_scans++;
                n_scans_reduced += strcmp(kind, "velodyne_reduced") == 0;
            }
        }
        t0 = tool_clock_us(NULL);
        {
            /* the tracker after the fuser: tracked boxes replace their detections */
            good_fuser_track_result_t res;
            good_track_stats_t ts;
            const good_pose3_t *pose = frame < n_poses ? &poses[frame] : NULL; /* none: the sensor frame */
            st = good_fuser_track_step(&fuser, opt.track ? &tracker : NULL, &fr, pose, fused, GOOD_MAX_OBJECTS,
                                       tracked, sizeof tracked / sizeof tracked[0], &res, &s, &ts);
            objs = res.objs;
            no = res.n_objs;
            if (res.tracked) {
                ts_tot.n_in += ts.n_in;
                ts_tot.drop_invalid += ts.drop_invalid;
                ts_tot.drop_class += ts.drop_class;
                ts_tot.drop_capacity += ts.drop_capacity;
                ts_tot.drop_output += ts.drop_output;
                ts_tot.n_matched += ts.n_matched;
                ts_tot.n_matched_fallback += ts.n_matched_fallback;
                ts_tot.n_births += ts.n_births;
                ts_tot.n_birth_refused += ts.n_birth_refused;
                ts_tot.n_evicted += ts.n_evicted;
                ts_tot.n_deaths += ts.n_deaths;
                ts_tot.n_resets += ts.n_resets;
                ts_tot.n_out_confirmed += ts.n_out_confirmed;
                ts_tot.n_out_tentative += ts.n_out_tentative;
                ts_tot.n_out_untracked += ts.n_out_untracked;
                ts_tot.n_out_coast += ts.n_out_coast;
            }
        }
        t1 = tool_clock_us(NULL);
        if (st < 0) {
            fprintf(stderr, "good-kitti: frame %d: %s\n", frame, good_status_str(st));
            return 1;
        }
        us_total += (double)(t1 - t0);
        if ((double)(t1 - t0) > us_max) us_max = (double)(t1 - t0);
        add_stats(&tot, &s);
        /* CAN output of the frame's final objects (after the tracker when it runs) */
        if (can_out_frame(&can, objs, no, fr.t_us) < 0) {
            return 1;
        }
        for (k = 0; k < no; k++) {
            kitti_write_object(out, objects, frame, &kc, M_img_lidar, (float)img_w, (float)img_h, &objs[k]);
        }
    }
    fclose(out);
    if (objects != NULL) {
        fclose(objects);
    }
    if (n_frames <= 0) {
        fprintf(stderr, "good-kitti: fused 0 frames: the %s of %s give sequence %s %d frames; read %zu 3D "
                        "and %zu 2D detections, %d scans\n",
                ks.frames_from != NULL ? ks.frames_from : "frame count", root, seq, n_frames, ks.n3_read, ks.n2_read,
                n_scans);
        return CLI_EXIT_RUNTIME;
    }
    {
        FILE *sf = stats_path ? fopen(stats_path, "w") : stderr;
        if (sf == NULL) {
            perror(stats_path);
            return 1;
        }
        if (!quiet || stats_path) {
            fprintf(sf, "seq %s det3d %s det2d %s malformed_lines %zu scans %d scans_full %d scans_reduced %d\n", seq,
                    det3d, det2d, ks.n_bad_lines, n_scans, n_scans - n_scans_reduced, n_scans_reduced);
            print_stats(sf, &tot, n_frames, us_total, us_max);
            fprintf(sf, "frames_from %s\n", ks.frames_from); /* seqmap, labels, detections, image_02, velodyne */
            fprintf(sf, "poses %ld\n", n_poses); /* frames with an oxts pose (0: the sensor frame) */
            can_out_print_stats(&can, sf);
            if (opt.track) {
                fprintf(sf, "track_in %u\ntrack_drop_invalid %u\ntrack_drop_class %u\ntrack_drop_capacity %u\n"
                            "track_drop_output %u\ntrack_matched %u\ntrack_matched_fallback %u\ntrack_births %u\n"
                            "track_birth_refused %u\ntrack_evicted %u\ntrack_deaths %u\ntrack_resets %u\n"
                            "track_out_confirmed %u\ntrack_out_tentative %u\ntrack_out_untracked %u\n"
                            "track_out_coast %u\n",
                        ts_tot.n_in, ts_tot.drop_invalid, ts_tot.drop_class, ts_tot.drop_capacity,
                        ts_tot.drop_output, ts_tot.n_matched, ts_tot.n_matched_fallback, ts_tot.n_births,
                        ts_tot.n_birth_refused, ts_tot.n_evicted, ts_tot.n_deaths, ts_tot.n_resets,
                        ts_tot.n_out_confirmed, ts_tot.n_out_tentative, ts_tot.n_out_untracked, ts_tot.n_out_coast);
            }
        }
        if (stats_path) fclose(sf);
    }
    if (can_out_close(&can) < 0) {
        fprintf(stderr, "good-kitti: closing the CAN output failed\n");
        return 1;
    }
    good_fuser_deinit(&fuser);
    kitti_seq_free(&ks);
    free(scan);
    free(ws);
    free(poses);
    return 0;
}
