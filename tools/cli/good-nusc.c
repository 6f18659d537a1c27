/* SPDX-License-Identifier: MIT */
/*
 * good-nusc: the fusion over a nuScenes pack (stable command line, docs/NUSCENES.md).
 *
 *   good-nusc --pack DIR --det3d centerpoint|megvii|pointpillars --cam-det fastbev --out RESULTS.json
 *             [--baseline] [good-kitti's stage switches and extensions: --no-kod --no-refine --no-add
 *             --no-track --matching one-sided|mutual ...] [--track-frame global|sensor]
 *             [--cam-min-score S] [--velocity auto|det3d] [--stats FILE] [--quiet]
 *
 * DIR is laid out as ../shared/data/nuscenes_minival: samples.json (poses, calibration of LIDAR_TOP and
 * the six cameras) and detections/NAME.json (nuScenes submission files, global frame). Per sample: the
 * 3D detector's boxes go global -> ego -> LIDAR_TOP; the camera detector's 3D boxes (Fast-BEV: a camera
 * detector's 3D output, not independent 2D detections) are projected into each of the six cameras (the 8
 * corners, the cuboid cut at the near plane, the extent clipped to the image, the score kept; a box no
 * part of which is in front of a camera gives that camera nothing, counted); good_fuser_step with six
 * cameras, then good_track_step (tracks in the global frame, from the poses, unless --track-frame
 * sensor), and the objects go back to the global frame as a submission file (wlh, [qw qx qy qz], the
 * velocity from the tracker rotated to global, attribute_name ''). Counters of the run (and the
 * accounting of every input box) go to stderr or --stats.
 *
 * Built against good_nusc_lib: the library compiled with tools/common/nusc_config.h (512 3D boxes,
 * 128 2D boxes per camera, 10 classes).
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuse_cli.h"
#include "good/good.h"
#include "good/good_fuser.h"
#include "good/good_track.h"
#include "cli_args.h"
#include "nusc_io.h"
#include "tool_clock.h"

GOOD_STATIC_ASSERT(GOOD_MAX_CLASSES >= NUSC_N_CLASSES, nusc_classes);
GOOD_STATIC_ASSERT(GOOD_MAX_CAMERAS >= NUSC_N_CAMERAS, nusc_cameras);

#define NUSC_MAX_BOXES_PER_SAMPLE 500 /* the devkit's max_boxes_per_sample */
#define NEAR_M 0.1                    /* near plane of the 2D boxes made from the camera detector (m) */
/* 2D boxes handed to the fuser per camera: a submission holds at most 500 boxes per sample, so every box of
 * a valid camera-detector file fits; the fuser keeps its GOOD_MAX_BOXES_2D highest (drop_2d_capacity) */
#define CAM_INPUT_CAP 512

static const char *const known_det3d[] = {"centerpoint", "megvii", "pointpillars"};
static const char *const known_camdet[] = {"fastbev"};

static void usage(FILE *f)
{
    fputs("usage: good-nusc --pack DIR --det3d centerpoint|megvii|pointpillars --cam-det fastbev --out RESULTS.json\n"
          "                 [--baseline] [stage switches] [--track-frame global|sensor] [--cam-min-score S]\n"
          "                 [--velocity auto|det3d]\n"
          "  --pack DIR        a pack laid out as ../shared/data/nuscenes_minival (samples.json, detections/)\n"
          "  --det3d NAME      3D detector: detections/NAME.json (centerpoint, megvii, pointpillars; another\n"
          "                    file name there is taken with the same defaults)\n"
          "  --cam-det NAME    camera detector whose 3D boxes are projected into the six cameras (fastbev)\n"
          "  --track-frame F   global (default): tracks in the global frame from the poses (lidar -> global =\n"
          "                    ego2global lidar2ego); sensor: tracks in the LiDAR frame, no ego motion\n"
          "  --cam-min-score S camera boxes below this score are not used (default 0: all of them)\n"
          "  --velocity V      auto (default): the tracker's where it runs, else the 3D detector's;\n"
          "                    det3d: always the 3D detector's own (0 for boxes the fuser added)\n"
          "  class names for --kod-thr / --track-class: the nuScenes detection names (car, pedestrian, ...)\n"
          "  exit 0; 1 a pack file that cannot be read or is not valid JSON (the message gives the offset);\n"
          "  2 a usage error (an unknown flag, a bad value, an unknown detector)\n",
          f);
    fuse_cli_usage(f);
}

/* The pack's detection file of a detector name; -1 (message) when it is not there. */
static int det_path(const char *pack, const char *name, const char *const *known, size_t n_known, const char *what,
                    char *path, size_t cap)
{
    FILE *f;
    size_t i;
    if (strchr(name, '/') != NULL || name[0] == '\0' || name[0] == '.') {
        fprintf(stderr, "good-nusc: %s '%s': give a detector name (a file name under DIR/detections/), not a path\n",
                what, name);
        return -1;
    }
    (void)snprintf(path, cap, "%s/detections/%s.json", pack, name);
    if ((f = fopen(path, "r")) != NULL) {
        fclose(f);
        return 0;
    }
    fprintf(stderr, "good-nusc: unknown %s '%s': %s does not exist (known:", what, name, path);
    for (i = 0; i < n_known; i++) fprintf(stderr, " %s", known[i]);
    fprintf(stderr, ")\n");
    return -1;
}

typedef struct totals {
    good_fuser_stats_t f;        /* sums of the fuser's counters */
    good_track_stats_t t;        /* sums of the tracker's counters */
    unsigned long cam_in, cam_low_score, cam_unseen, cam_seen_2plus, cam_2d_capacity;
    unsigned long cam_made[NUSC_N_CAMERAS], cam_behind[NUSC_N_CAMERAS], cam_outside[NUSC_N_CAMERAS];
    unsigned long det3d_in, det3d_max, track_max_alive, fused_max, det3d_cands_2plus, out_written, out_over_limit, out_added, out_coast;
    double us_total, us_max, us_harness;
} totals_t;

static void add_fuser(good_fuser_stats_t *a, const good_fuser_stats_t *s)
{
#define ADD(f) a->f += s->f
    ADD(n_in_3d);
    ADD(n_in_2d);
    ADD(drop_3d_invalid);
    ADD(drop_3d_class);
    ADD(drop_3d_capacity);
    ADD(drop_3d_output);
    ADD(drop_2d_invalid);
    ADD(drop_2d_class);
    ADD(drop_2d_capacity);
    ADD(drop_2d_camera);
    ADD(drop_2d_outside);
    ADD(n_matched);
    ADD(n_matched_2d);
    ADD(n_unmatched_2d);
    ADD(n_refined);
    ADD(n_matched_unrefined);
    ADD(n_refine_skipped);
    ADD(n_refine_gated);
    ADD(n_kept);
    ADD(n_deleted);
    ADD(n_added);
    ADD(add_off);
    ADD(add_ineligible);
    ADD(add_explained);
    ADD(add_horizon);
    ADD(add_no_points);
    ADD(add_duplicate);
    ADD(add_capacity);
    ADD(n_cameras_missing);
    ADD(n_out);
    ADD(refine_evals);
    ADD(t_total_us);
#undef ADD
}

static void add_track(good_track_stats_t *a, const good_track_stats_t *s)
{
    a->n_in += s->n_in;
    a->drop_invalid += s->drop_invalid;
    a->drop_class += s->drop_class;
    a->drop_capacity += s->drop_capacity;
    a->drop_output += s->drop_output;
    a->n_matched += s->n_matched;
    a->n_matched_fallback += s->n_matched_fallback;
    a->n_births += s->n_births;
    a->n_birth_refused += s->n_birth_refused;
    a->n_evicted += s->n_evicted;
    a->n_deaths += s->n_deaths;
    a->n_resets += s->n_resets;
    a->n_out_confirmed += s->n_out_confirmed;
    a->n_out_tentative += s->n_out_tentative;
    a->n_out_untracked += s->n_out_untracked;
    a->n_out_coast += s->n_out_coast;
}

/* good_box3d_t -> a submission entry */
static void write_box(FILE *f, const char *tok, const double t[3], const double wlh[3], const double q[4],
                      const double v[2], int cls, double score, int first)
{
    fprintf(f,
            "%s\n  {\"sample_token\": \"%s\", \"translation\": [%.4f, %.4f, %.4f], \"size\": [%.4f, %.4f, %.4f], "
            "\"rotation\": [%.7f, %.7f, %.7f, %.7f], \"velocity\": [%.4f, %.4f], \"detection_name\": \"%s\", "
            "\"detection_score\": %.6f, \"attribute_name\": \"\"}",
            first ? "" : ",", tok, t[0], t[1], t[2], wlh[0], wlh[1], wlh[2], q[0], q[1], q[2], q[3], v[0], v[1],
            nusc_class_names[cls], score);
}

static int cmp_score_desc(const void *a, const void *b)
{
    const good_object_t *x = *(const good_object_t *const *)a, *y = *(const good_object_t *const *)b;
    return (x->box.score < y->box.score) - (x->box.score > y->box.score);
}

static void print_stats(FILE *sf, const totals_t *T, size_t n_samples, const char *det3d, const char *camdet,
                        int track, int track_global)
{
    const good_fuser_stats_t *s = &T->f;
    int c;
    fprintf(sf, "samples %zu det3d %s cam_det %s track %s\n", n_samples, det3d, camdet,
            track ? (track_global ? "global" : "sensor") : "off");
    fprintf(sf, "det3d_in %lu\ndet3d_max_per_sample %lu\ndet3d_candidate_in_2plus_cameras %lu\n", T->det3d_in,
            T->det3d_max, T->det3d_cands_2plus);
    fprintf(sf, "cam_in %lu\ncam_below_min_score %lu\ncam_seen_by_no_camera %lu\ncam_seen_by_2plus_cameras %lu\n",
            T->cam_in, T->cam_low_score, T->cam_unseen, T->cam_seen_2plus);
    for (c = 0; c < NUSC_N_CAMERAS; c++) {
        fprintf(sf, "cam_2d %s made %lu behind %lu outside %lu\n", nusc_camera_names[c], T->cam_made[c],
                T->cam_behind[c], T->cam_outside[c]);
    }
    fprintf(sf, "in_3d %u\ndrop_3d_invalid %u\ndrop_3d_class %u\ndrop_3d_capacity %u\ndrop_3d_output %u\n", s->n_in_3d,
            s->drop_3d_invalid, s->drop_3d_class, s->drop_3d_capacity, s->drop_3d_output);
    fprintf(sf, "in_2d %u\ndrop_2d_invalid %u\ndrop_2d_class %u\ndrop_2d_capacity %u\ndrop_2d_camera %u\n"
                "drop_2d_outside %u\n",
            s->n_in_2d, s->drop_2d_invalid, s->drop_2d_class, s->drop_2d_capacity, s->drop_2d_camera,
            s->drop_2d_outside);
    fprintf(sf, "matched %u\nmatched_2d %u\nunmatched_2d %u\nrefined %u\nrefine_gated %u\nmatched_unrefined %u\n"
                "refine_skipped %u\nkept %u\ndeleted %u\nadded %u\n",
            s->n_matched, s->n_matched_2d, s->n_unmatched_2d, s->n_refined, s->n_refine_gated,
            s->n_matched_unrefined, s->n_refine_skipped, s->n_kept, s->n_deleted, s->n_added);
    fprintf(sf, "add_off %u\nadd_ineligible %u\nadd_explained %u\nadd_horizon %u\nadd_no_points %u\n"
                "add_duplicate %u\nadd_capacity %u\nfused_out %u\nrefine_evals %u\n",
            s->add_off, s->add_ineligible, s->add_explained, s->add_horizon, s->add_no_points, s->add_duplicate,
            s->add_capacity, s->n_out, s->refine_evals);
    if (track) {
        fprintf(sf, "track_in %u\ntrack_drop_invalid %u\ntrack_drop_class %u\ntrack_drop_capacity %u\n"
                    "track_drop_output %u\ntrack_matched %u\ntrack_births %u\ntrack_birth_refused %u\n"
                    "track_evicted %u\ntrack_deaths %u\ntrack_resets %u\ntrack_out_confirmed %u\n"
                    "track_out_tentative %u\ntrack_out_untracked %u\ntrack_out_coast %u\n",
                T->t.n_in, T->t.drop_invalid, T->t.drop_class, T->t.drop_capacity, T->t.drop_output, T->t.n_matched,
                T->t.n_births, T->t.n_birth_refused, T->t.n_evicted, T->t.n_deaths, T->t.n_resets,
                T->t.n_out_confirmed, T->t.n_out_tentative, T->t.n_out_untracked, T->t.n_out_coast);
        fprintf(sf, "track_max_alive %lu\n", T->track_max_alive);
    }
    fprintf(sf, "fused_max_per_sample %lu\n", T->fused_max);
    fprintf(sf, "out_written %lu\nout_over_500 %lu\nout_added %lu\nout_coast %lu\n", T->out_written, T->out_over_limit,
            T->out_added, T->out_coast);
    fprintf(sf, "us_per_sample_fuse_track %.1f\nus_max_fuse_track %.1f\nus_per_sample_harness %.1f\n",
            n_samples ? T->us_total / (double)n_samples : 0.0, T->us_max,
            n_samples ? T->us_harness / (double)n_samples : 0.0);
}

int main(int argc, char **argv)
{
    const char *pack = NULL, *det3d = NULL, *camdet = NULL, *out_path = NULL;
    static fuse_cli_t opt;             /* the config lives here: the fuser keeps a pointer to it */
    static good_fuser_t fuser;         /* the library's state: static storage */
    static good_track_state_t tracker; /* the tracker's state: static storage */
    static good_object_t fused[GOOD_MAX_OBJECTS];
    static good_object_t tracked[GOOD_TRACK_MAX_DETS + GOOD_MAX_TRACKS];
    static good_box2d_t b2[NUSC_N_CAMERAS][CAM_INPUT_CAP];
    good_box3d_t *b3 = NULL; /* this sample's 3D boxes in the LiDAR frame (the fuser keeps its
                                GOOD_MAX_BOXES_3D highest, drop_3d_capacity) */
    size_t b3_cap = 0;
    static const good_object_t *order[GOOD_TRACK_MAX_DETS + GOOD_MAX_TRACKS];
    static totals_t T;
    int track_global = 1, velocity_det3d = 0, i, rc = 1;
    double cam_min_score = 0.0;
    char path[4096], p3[4096], pc[4096];
    nusc_sample_t *smp = NULL;
    size_t n_smp = 0, si;
    nusc_dets_t D3, DC;
    FILE *out = NULL;
    void *ws = NULL;
    size_t ws_bytes;
    double origin[3] = {0, 0, 0};
    const char *scene_prev = "";
    good_status_t st;

    memset(&D3, 0, sizeof D3);
    memset(&DC, 0, sizeof DC);
    cli_set_prog("good-nusc");
    if (cli_std_flags(argc, argv, usage)) return CLI_EXIT_OK;
    if ((i = fuse_cli_init(&opt, argc, argv)) != 0) {
        return i;
    }
    opt.class_names = nusc_class_names; /* --kod-thr / --track-class CLASS: the nuScenes names */
    opt.n_class_names = NUSC_N_CLASSES;
    opt.cfg.clock_us = tool_clock_us;
    /* nuScenes detectors score in [0, 1] (probabilities): the identity map, for 3D and 2D */
    opt.cfg.score3d.kind = GOOD_SCORE_LINEAR;
    opt.cfg.score3d.offset = 0.0f;
    opt.cfg.score3d.scale = 1.0f;
    opt.cfg.score2d = opt.cfg.score3d;
    /* KoD: the library's thresholds (Car 0.99, Pedestrian 0.95) are KITTI PointRCNN logistic scores and do
     * not carry over to these score scales; off by default here, as for Point-GNN (--kod turns it on,
     * --kod-thr CLASS=T sets the thresholds; docs/NUSCENES.md gives the measured rungs) */
    opt.cfg.enable_kod = false;
    if ((i = fuse_cli_config(&opt, argc, argv)) != 0) { /* --config FILE, as the usage says: over the above */
        return i;
    }
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int r = fuse_cli_arg(&opt, argc, argv, &i);
#define ARG(name) (strcmp(a, name) == 0 && v != NULL && (i++, 1))
        if (r > 0) continue;
        if (r < 0) {
            usage(stderr);
            return 2;
        }
        if (ARG("--pack")) pack = v;
        else if (ARG("--det3d")) det3d = v;
        else if (ARG("--cam-det")) camdet = v;
        else if (ARG("--out")) out_path = v;
        else if (ARG("--track-frame")) {
            if (strcmp(v, "global") == 0) track_global = 1;
            else if (strcmp(v, "sensor") == 0) track_global = 0;
            else {
                fprintf(stderr, "good-nusc: --track-frame must be global or sensor, not '%s'\n", v);
                return 2;
            }
        } else if (ARG("--cam-min-score")) {
            if (cli_double("--cam-min-score", v, 0.0, 1.0, &cam_min_score) != 0) return CLI_EXIT_USAGE;
        } else if (ARG("--velocity")) {
            if (strcmp(v, "auto") == 0) velocity_det3d = 0;
            else if (strcmp(v, "det3d") == 0) velocity_det3d = 1;
            else {
                fprintf(stderr, "good-nusc: --velocity must be auto or det3d, not '%s'\n", v);
                return 2;
            }
        } else {
            fprintf(stderr, "good-nusc: unknown or incomplete argument '%s'\n", a);
            usage(stderr);
            return 2;
        }
#undef ARG
    }
    if ((i = fuse_cli_done(&opt, "good-nusc")) >= 0) { /* --print-config: good-nusc's defaults included */
        return i;
    }
    if (!pack || !det3d || !camdet || !out_path) {
        fprintf(stderr, "good-nusc: --pack, --det3d, --cam-det and --out are required\n");
        usage(stderr);
        return 2;
    }
    (void)snprintf(path, sizeof path, "%s/samples.json", pack);
    if (nusc_load_samples(path, &smp, &n_smp) != 0) return 1;
    if (det_path(pack, det3d, known_det3d, 3, "--det3d", p3, sizeof p3) != 0 ||
        det_path(pack, camdet, known_camdet, 1, "--cam-det", pc, sizeof pc) != 0) {
        free(smp);
        return 2;
    }
    if (nusc_load_dets(p3, smp, n_smp, &D3) != 0 || nusc_load_dets(pc, smp, n_smp, &DC) != 0) goto done;
    if (opt.track && (st = good_track_init(&tracker, &opt.track_cfg)) < 0) {
        fprintf(stderr, "good-nusc: good_track_init: %s\n", good_status_str(st));
        goto done;
    }
    ws_bytes = good_fuser_workspace_bytes(&opt.cfg);
    if (ws_bytes > 0u && posix_memalign(&ws, 16, ws_bytes) != 0) ws = NULL;
    if (ws == NULL) {
        fprintf(stderr, "good-nusc: workspace of %zu bytes: no memory\n", ws_bytes);
        goto done;
    }
    if ((out = fopen(out_path, "w")) == NULL) {
        perror(out_path);
        goto done;
    }
    fprintf(out, "{\"meta\": {\"use_camera\": %s, \"use_lidar\": true, \"use_radar\": false, \"use_map\": false, "
                 "\"use_external\": false, \"detector\": \"good-nusc %s%s%s\"},\n \"results\": {",
            opt.cfg.enable_match ? "true" : "false", det3d, opt.cfg.enable_match ? " + " : " (baseline)",
            opt.cfg.enable_match ? camdet : "");
    for (si = 0; si < n_smp; si++) {
        const nusc_sample_t *s = &smp[si];
        const size_t n3 = D3.off[si + 1] - D3.off[si], nc = DC.off[si + 1] - DC.off[si];
        good_calib_t calib;
        good_frame_t fr;
        good_fuser_stats_t fs;
        good_track_stats_t ts;
        good_fuser_track_result_t res;
        good_pose3_t pose;
        double Tlg[16], Tgl[16];
        float M[NUSC_N_CAMERAS][12];
        size_t n2[NUSC_N_CAMERAS] = {0}, k, n_out, n_keep;
        int c, first = 1;
        int64_t t0, t1, th0;
        th0 = tool_clock_us(NULL);
        nusc_T_lidar_global(s, Tlg);
        nusc_T_global_lidar(s, Tgl);
        if (strcmp(s->scene, scene_prev) != 0) { /* a new scene: its first ego position is the tracker's origin */
            origin[0] = s->ego2global[3];
            origin[1] = s->ego2global[7];
            origin[2] = s->ego2global[11];
            if (opt.track && si > 0 && good_track_reset(&tracker) < 0) goto done;
            scene_prev = s->scene;
        }
        /* the calibration of this sample (the cameras at their own timestamps) */
        memset(&calib, 0, sizeof calib);
        calib.n_cameras = NUSC_N_CAMERAS;
        for (c = 0; c < NUSC_N_CAMERAS; c++) {
            nusc_camera(s, c, &calib.cam[c]);
            calib.cam[c].class_mask = (1u << NUSC_N_CLASSES) - 1u; /* the camera detector's ten classes */
            good_camera_matrix(&calib.cam[c], M[c]);
        }
        nusc_ground_plane(s, opt.cfg.ground.plane);
        memcpy(opt.cfg.ground_plane, opt.cfg.ground.plane, sizeof opt.cfg.ground_plane);
        if ((st = good_fuser_init(&fuser, &opt.cfg, &calib)) < 0) {
            fprintf(stderr, "good-nusc: sample %s: good_fuser_init: %s\n", s->token, good_status_str(st));
            goto done;
        }
        if ((st = good_fuser_set_workspace(&fuser, ws, ws_bytes)) < 0) {
            fprintf(stderr, "good-nusc: workspace: %s\n", good_status_str(st));
            goto done;
        }
        /* 3D boxes into the LiDAR frame */
        if (n3 > b3_cap) {
            good_box3d_t *nb = realloc(b3, n3 * sizeof *nb);
            if (nb == NULL) {
                fprintf(stderr, "good-nusc: out of memory\n");
                goto done;
            }
            b3 = nb;
            b3_cap = n3;
        }
        for (k = 0; k < n3; k++) {
            int seen = 0;
            nusc_box_to_frame(&D3.b[D3.off[si] + k], Tlg, &b3[k]);
            for (c = 0; c < NUSC_N_CAMERAS; c++) {
                float uv[2];
                if (good_project_point(M[c], 0.1f, b3[k].center, uv) == GOOD_OK && uv[0] >= 0.0f && uv[1] >= 0.0f &&
                    uv[0] <= calib.cam[c].width_px && uv[1] <= calib.cam[c].height_px) {
                    seen++;
                }
            }
            T.det3d_cands_2plus += seen >= 2;
        }
        T.det3d_in += n3;
        if (n3 > T.det3d_max) T.det3d_max = n3;
        /* the camera detector's boxes, projected into each camera */
        for (k = 0; k < nc; k++) {
            const nusc_box_t *b = &DC.b[DC.off[si] + k];
            int seen = 0;
            T.cam_in++;
            if (b->score < cam_min_score) {
                T.cam_low_score++;
                continue;
            }
            for (c = 0; c < NUSC_N_CAMERAS; c++) {
                double uv[4];
                const nusc_proj_t pr = nusc_project_box(s, c, b, NEAR_M, uv);
                if (pr == NUSC_PROJ_BEHIND) {
                    T.cam_behind[c]++;
                    continue;
                }
                if (pr == NUSC_PROJ_OUTSIDE) {
                    T.cam_outside[c]++;
                    continue;
                }
                seen++;
                T.cam_made[c]++;
                if (n2[c] < CAM_INPUT_CAP) {
                    good_box2d_t *o = &b2[c][n2[c]++];
                    o->u_min = (float)uv[0];
                    o->v_min = (float)uv[1];
                    o->u_max = (float)uv[2];
                    o->v_max = (float)uv[3];
                    o->score = (float)b->score;
                    o->class_id = (int16_t)b->cls;
                } else {
                    T.cam_2d_capacity++; /* over 500 boxes in one camera: refused below */
                }
            }
            T.cam_unseen += seen == 0;
            T.cam_seen_2plus += seen >= 2;
        }
        if (T.cam_2d_capacity > 0) {
            fprintf(stderr, "good-nusc: sample %s: more than %d camera boxes in one camera (not a submission file: "
                            "at most 500 boxes per sample)\n",
                    s->token, CAM_INPUT_CAP);
            goto done;
        }
        memset(&fr, 0, sizeof fr);
        fr.t_us = s->t_us;
        fr.boxes3d = b3;
        fr.n_boxes3d = n3;
        for (c = 0; c < NUSC_N_CAMERAS; c++) {
            fr.cam[c].boxes = b2[c];
            fr.cam[c].n_boxes = n2[c];
            fr.cam[c].present = true;
        }
        /* the tracker's fixed frame: global, shifted to the scene's first ego position (float precision) */
        for (k = 0; k < 9; k++) pose.R[k] = (float)Tgl[4 * (k / 3) + k % 3];
        for (k = 0; k < 3; k++) pose.t[k] = (float)(Tgl[4 * k + 3] - origin[k]);
        t0 = tool_clock_us(NULL);
        st = good_fuser_track_step(&fuser, opt.track ? &tracker : NULL, &fr, track_global ? &pose : NULL, fused,
                                   GOOD_MAX_OBJECTS, tracked, sizeof tracked / sizeof tracked[0], &res, &fs, &ts);
        t1 = tool_clock_us(NULL);
        good_fuser_deinit(&fuser);
        if (st < 0) {
            fprintf(stderr, "good-nusc: sample %s: %s\n", s->token, good_status_str(st));
            goto done;
        }
        if (!good_fuser_stats_consistent(&fs)) {
            fprintf(stderr, "good-nusc: sample %s: the fuser's accounting does not add up\n", s->token);
            goto done;
        }
        if (res.tracked && !good_track_stats_consistent(&ts, res.n_objs)) {
            fprintf(stderr, "good-nusc: sample %s: the tracker's accounting does not add up\n", s->token);
            goto done;
        }
        T.us_total += (double)(t1 - t0);
        if ((double)(t1 - t0) > T.us_max) T.us_max = (double)(t1 - t0);
        add_fuser(&T.f, &fs);
        if (res.tracked) add_track(&T.t, &ts);
        if (res.tracked && ts.n_tracks > T.track_max_alive) T.track_max_alive = ts.n_tracks;
        if (res.n_fused > T.fused_max) T.fused_max = res.n_fused;
        /* the submission: the highest scores first, at most 500 */
        n_out = res.n_objs;
        for (k = 0; k < n_out; k++) order[k] = &res.objs[k];
        qsort(order, n_out, sizeof order[0], cmp_score_desc);
        n_keep = n_out < NUSC_MAX_BOXES_PER_SAMPLE ? n_out : NUSC_MAX_BOXES_PER_SAMPLE;
        T.out_over_limit += n_out - n_keep;
        fprintf(out, "%s\n \"%s\": [", si ? "," : "", s->token);
        for (k = 0; k < n_keep; k++) {
            const good_object_t *o = order[k];
            double t[3], wlh[3], q[4], v[2] = {0.0, 0.0};
            nusc_box_from_frame(&o->box, Tgl, t, wlh, q);
            if (res.tracked && !velocity_det3d) {
                nusc_vel_to_global(o->velocity, Tgl, v);
            } else if (o->idx_3d >= 0) {
                const nusc_box_t *d3 = &D3.b[D3.off[si]] + (uint16_t)o->idx_3d;
                v[0] = d3->v[0];
                v[1] = d3->v[1];
            }
            T.out_added += o->provenance == GOOD_PROV_ADDED;
            T.out_coast += o->provenance == GOOD_PROV_TRACKED;
            if (o->box.class_id < 0 || o->box.class_id >= NUSC_N_CLASSES) {
                fprintf(stderr, "good-nusc: sample %s: an object of class %d\n", s->token, o->box.class_id);
                goto done;
            }
            write_box(out, s->token, t, wlh, q, v, o->box.class_id, (double)o->box.score, first);
            first = 0;
        }
        T.out_written += n_keep;
        fprintf(out, "]");
        T.us_harness += (double)(tool_clock_us(NULL) - th0);
    }
    fprintf(out, "\n}}\n");
    if (fclose(out) != 0) {
        out = NULL;
        perror(out_path);
        goto done;
    }
    out = NULL;
    {
        FILE *sf = opt.stats_path ? fopen(opt.stats_path, "w") : stderr;
        if (sf == NULL) {
            perror(opt.stats_path);
            goto done;
        }
        if (!opt.quiet || opt.stats_path) print_stats(sf, &T, n_smp, det3d, camdet, opt.track, track_global);
        if (opt.stats_path) fclose(sf);
    }
    rc = 0;
done:
    if (out != NULL) fclose(out);
    free(ws);
    free(b3);
    free(smp);
    nusc_dets_free(&D3);
    nusc_dets_free(&DC);
    return rc;
}
