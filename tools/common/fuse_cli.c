/* SPDX-License-Identifier: MIT */
#include "fuse_cli.h"

#include <stdlib.h>
#include <string.h>

#include "kitti_io.h"

void fuse_cli_usage(FILE *f)
{
    fputs("  stage switches: --no-kod --no-refine --no-add --no-track --baseline (every stage off)\n"
          "              --kod (keep-or-delete on where the detector's default is off: pointgnn)\n"
          "  --matching one-sided|mutual   (default mutual)\n"
          "  --multicam best|both          (a box matched in several cameras: the most confident one's pair, or\n"
          "                                every pair used, the highest 2D score; default best)\n"
          "  --match-norm class|paper      (default class: eq. 3-7 within each class; paper: over every box)\n"
          "  extensions: --alpha A  --gate-rel R  --gate-iou I  --maxeval N  --max-refine N  --vars MASK\n"
          "              --score-fuse lidar|noisy-or|mean|boost  --score-boost B\n"
          "              --kod-thr CLASS=T (normalised score; repeatable)  --kod-min-height PX\n"
          "              --kod-max-occlusion SHARE\n"
          "              --w-ground W  --w-ratio W  --no-ground (plane, not the grid)\n"
          "              --refine-on-plane (frames without a grid: ground term against the plane)\n"
          "              --add-mode paper|both|none  --add-z keep|reseat  --add-bottom-margin PX  --add-trunc-quantile Q\n"
          "              --add-yaw-points N (yaw fitted to the points, N steps over 90 degrees; 0 off)\n"
          "              --add-score-scale S  --add-min-score S  --add-min-height PX\n"
          "              --add-steps N  --add-step M  --add-min-points N  --add-explained-iou I  --add-camera-only\n"
          "              --bound-xy M  --bound-yaw R  --bound-size REL  --ratio-tol T (shape prior dead zone)\n"
          "              --refine-iou2d-min I  --refine-iou2d-max I  --refine-border PX (refine gates; off: 0 1 -1)\n"
          "              --refine-paper (the paper's refine: every matched box, the gates off)\n"
          "              --track-box detection|filtered  --track-assign greedy|hungarian (every class)\n"
          "              --track-tentative-scale S  --track-coast N  --track-coast-decay D  --track-fallback M\n"
          "              --track-class CLASS.FIELD=V (min_hits max_age coast coast_min_hits\n"
          "              confirm tentative fallback threshold filtered=0|1 max_speed vel_min_hits\n"
          "              size_avg=0|1|2 rescore=W rescore_hits=N rescore_mode=0|1|2|3 (mix raise noisy-or raise-peak) p0_vel=V)\n"
          "              --track-p0-vel V ((m/s)^2)  --track-gate-slack M  --track-ego-speed V (m/s)\n"
          "              --stats FILE  --objects FILE (provenance per result line)  --quiet\n",
          f);
}

void fuse_cli_init(fuse_cli_t *o, int argc, char **argv)
{
    int i;
    memset(o, 0, sizeof *o);
    good_fuser_config_default(&o->cfg);
    o->track = true;
    o->class_id = kitti_class_id;
    good_track_config_default(&o->track_cfg);
    for (i = 1; i + 1 < argc; i++) {
        if (strcmp(argv[i], "--det3d") == 0 && strcmp(argv[i + 1], "pointgnn") == 0) {
            /* Point-GNN's raw scores are about 0..160. Chosen by leave-one-sequence-out folds on the dev
             * sequences (crossval.py --family joint-pointgnn, 9 of 11 folds; docs/EVALUATION.md): refine only
             * where the 2D box disagrees with the projection (IoU < 0.9) and is off the border, no
             * keep-or-delete, the score s3 + 0.95 (1 - s3) s2. Noisy-OR (in-sample best pooled) lost on 5 of
             * the 11 sequences. */
            o->cfg.score3d.kind = GOOD_SCORE_LOGISTIC;
            o->cfg.score3d.offset = 25.0f; /* about the median raw score: 0.5 */
            o->cfg.score3d.scale = 20.0f;  /* the 90th percentile (95) maps to 0.97, not to 1 - 1e-7 */
            o->cfg.score_fuse = GOOD_FUSE_BOOST;
            o->cfg.score_boost = 0.95f;
            o->cfg.enable_kod = false;
            o->cfg.kod_threshold[GOOD_CLASS_CAR] = 0.3f; /* with --kod: the threshold measured for it */
            o->cfg.refine_gate_iou2d_max = 0.9f;
            o->cfg.refine_gate_border_px = 2.0f;
            /* the second joint pass (--family joint-refine, all 11 folds): a trust region for a precise
             * detector (half the position and yaw bounds, sizes within 10 %); the match gate at 0.3 is
             * the library's default */
            o->cfg.refine.bound_xy_m = 0.5f;
            o->cfg.refine.bound_yaw_rad = 0.15f;
            o->cfg.refine.bound_size_rel = 0.1f;
        }
    }
}

static int parse_class_thr(const fuse_cli_t *o, const char *s, float *thr)
{
    char name[32];
    const char *eq = strchr(s, '=');
    int c;
    if (eq == NULL || (size_t)(eq - s) >= sizeof name) {
        return -1;
    }
    memcpy(name, s, (size_t)(eq - s));
    name[eq - s] = '\0';
    c = o->class_id(name);
    if (c < 0 || c >= GOOD_MAX_CLASSES) {
        return -1;
    }
    thr[c] = strtof(eq + 1, NULL);
    return 0;
}

int fuse_cli_arg(fuse_cli_t *o, int argc, char **argv, int *i)
{
    good_fuser_config_t *cfg = &o->cfg;
    const char *a = argv[*i];
    const char *v = *i + 1 < argc ? argv[*i + 1] : NULL;
#define ARG(name) (strcmp(a, name) == 0 && v != NULL && ((*i)++, 1))
    if (ARG("--stats")) o->stats_path = v;
    else if (ARG("--objects")) o->objects_path = v;
    else if (strcmp(a, "--quiet") == 0) o->quiet = 1;
    else if (strcmp(a, "--no-kod") == 0) cfg->enable_kod = false;
    else if (strcmp(a, "--kod") == 0) cfg->enable_kod = true; /* Point-GNN's default is off */
    else if (strcmp(a, "--no-refine") == 0) cfg->enable_refine = false;
    else if (strcmp(a, "--no-add") == 0) cfg->enable_add = false;
    else if (strcmp(a, "--no-ground") == 0) cfg->enable_ground = false;
    else if (strcmp(a, "--refine-on-plane") == 0) cfg->refine_on_plane = true;
    else if (strcmp(a, "--refine-paper") == 0) { /* the paper's refine: every matched box, no gate */
        cfg->refine_gate_iou2d_min = 0.0f;
        cfg->refine_gate_iou2d_max = 1.0f;
        cfg->refine_gate_border_px = -1.0f;
        cfg->refine.ratio_tol = 0.0f;
    }
    else if (strcmp(a, "--add-camera-only") == 0) cfg->add.camera_only = true;
    else if (ARG("--add-mode")) {
        if (strcmp(v, "paper") == 0) cfg->add.mode = GOOD_ADD_PAPER;
        else if (strcmp(v, "both") == 0) cfg->add.mode = GOOD_ADD_BOTH_WAYS;
        else if (strcmp(v, "none") == 0) cfg->add.mode = GOOD_ADD_NO_SWEEP;
        else goto bad;
    }
    else if (ARG("--add-z")) {
        if (strcmp(v, "keep") == 0) cfg->add.reseat_z = false;
        else if (strcmp(v, "reseat") == 0) cfg->add.reseat_z = true;
        else goto bad;
    }
    else if (ARG("--add-bottom-margin")) cfg->add.bottom_margin_px = strtof(v, NULL);
    else if (ARG("--add-trunc-quantile")) cfg->add.trunc_quantile = strtof(v, NULL);
    else if (ARG("--add-yaw-points")) cfg->add.yaw_points = (uint8_t)atoi(v);
    else if (ARG("--add-score-scale")) cfg->add.score_scale = strtof(v, NULL);
    else if (ARG("--add-min-score")) {
        int c;
        for (c = 0; c < GOOD_MAX_CLASSES; c++) cfg->add.min_score_2d[c] = strtof(v, NULL);
    }
    else if (ARG("--add-min-height")) cfg->add.min_height_px = strtof(v, NULL);
    else if (ARG("--add-steps")) cfg->add.n_steps = (uint8_t)atoi(v);
    else if (ARG("--add-step")) cfg->add.step_m = strtof(v, NULL);
    else if (ARG("--add-min-points")) cfg->add.min_points = (uint16_t)atoi(v);
    else if (ARG("--add-explained-iou")) cfg->add.explained_iou = strtof(v, NULL);
    else if (strcmp(a, "--no-track") == 0) o->track = false;
    else if (ARG("--track-box")) {
        int c;
        uint8_t b;
        if (strcmp(v, "detection") == 0) b = GOOD_TRACK_BOX_DETECTION;
        else if (strcmp(v, "filtered") == 0) b = GOOD_TRACK_BOX_FILTERED;
        else goto bad;
        for (c = 0; c < GOOD_MAX_CLASSES; c++) o->track_cfg.cls[c].box_output = b;
    }
    else if (ARG("--track-assign")) {
        int c;
        uint8_t m;
        if (strcmp(v, "greedy") == 0) m = GOOD_TRACK_GREEDY;
        else if (strcmp(v, "hungarian") == 0) m = GOOD_TRACK_HUNGARIAN;
        else goto bad;
        for (c = 0; c < GOOD_MAX_CLASSES; c++) o->track_cfg.cls[c].assign = m;
    }
    else if (ARG("--track-tentative-scale")) {
        int c;
        for (c = 0; c < GOOD_MAX_CLASSES; c++) o->track_cfg.cls[c].tentative_score_scale = strtof(v, NULL);
    }
    else if (ARG("--track-coast")) {
        int c;
        for (c = 0; c < GOOD_MAX_CLASSES; c++) o->track_cfg.cls[c].emit_coast_frames = (uint8_t)atoi(v);
    }
    else if (ARG("--track-class")) {
        /* CLASS.FIELD=VALUE, FIELD one of min_hits max_age coast confirm tentative fallback threshold */
        char name[32];
        const char *dot = strchr(v, '.'), *eq = strchr(v, '=');
        int c;
        good_track_class_config_t *k;
        if (dot == NULL || eq == NULL || eq < dot || (size_t)(dot - v) >= sizeof name) goto bad;
        memcpy(name, v, (size_t)(dot - v));
        name[dot - v] = '\0';
        if ((c = o->class_id(name)) < 0 || c >= GOOD_MAX_CLASSES) goto bad;
        k = &o->track_cfg.cls[c];
#define FIELD(f) (strncmp(dot + 1, f "=", strlen(f) + 1) == 0)
        if (FIELD("min_hits")) k->min_hits = (uint8_t)atoi(eq + 1);
        else if (FIELD("max_age")) k->max_age = (uint8_t)atoi(eq + 1);
        else if (FIELD("coast")) k->emit_coast_frames = (uint8_t)atoi(eq + 1);
        else if (FIELD("coast_min_hits")) k->coast_min_hits = (uint16_t)atoi(eq + 1);
        else if (FIELD("filtered")) k->box_output = atoi(eq + 1) ? GOOD_TRACK_BOX_FILTERED : GOOD_TRACK_BOX_DETECTION;
        else if (FIELD("confirm")) k->confirm_score = strtof(eq + 1, NULL);
        else if (FIELD("tentative")) k->tentative_score_scale = strtof(eq + 1, NULL);
        else if (FIELD("fallback")) k->fallback_m = strtof(eq + 1, NULL);
        else if (FIELD("threshold")) k->threshold = strtof(eq + 1, NULL);
        else if (FIELD("max_speed")) k->max_speed_mps = strtof(eq + 1, NULL);
        else if (FIELD("vel_min_hits")) k->vel_min_hits = (uint8_t)atoi(eq + 1);
        else if (FIELD("size_avg")) k->size_avg = (uint8_t)atoi(eq + 1);
        else if (FIELD("rescore")) k->rescore_w = strtof(eq + 1, NULL);
        else if (FIELD("rescore_hits")) k->rescore_hits = (uint8_t)atoi(eq + 1);
        else if (FIELD("p0_vel")) k->p0_vel_m2s2 = strtof(eq + 1, NULL);
        else if (FIELD("rescore_mode")) k->rescore_mode = (uint8_t)atoi(eq + 1);
        else goto bad;
#undef FIELD
    }
    else if (ARG("--track-coast-decay")) o->track_cfg.coast_decay = strtof(v, NULL);
    else if (ARG("--track-p0-vel")) o->track_cfg.p0_vel_m2s2 = strtof(v, NULL);
    else if (ARG("--track-gate-slack")) o->track_cfg.gate_slack_m = strtof(v, NULL);
    else if (ARG("--track-ego-speed")) o->track_cfg.ego_speed_max_mps = strtof(v, NULL);
    else if (ARG("--track-fallback")) {
        int c;
        for (c = 0; c < GOOD_MAX_CLASSES; c++) o->track_cfg.cls[c].fallback_m = strtof(v, NULL);
    }
    else if (strcmp(a, "--baseline") == 0) {
        /* every stage off: the 3D detections pass through with their own (normalised) score */
        cfg->enable_match = false;
        cfg->enable_kod = false;
        cfg->enable_refine = false;
        cfg->enable_add = false;
        cfg->enable_ground = false;
        o->track = false;
    }
    else if (ARG("--multicam")) {
        if (strcmp(v, "best") == 0) cfg->multicam = GOOD_MULTICAM_BEST;
        else if (strcmp(v, "both") == 0) cfg->multicam = GOOD_MULTICAM_BOTH;
        else goto bad;
    }
    else if (ARG("--matching")) {
        if (strcmp(v, "one-sided") == 0) cfg->match.mode = GOOD_MATCH_ONE_SIDED;
        else if (strcmp(v, "mutual") == 0) cfg->match.mode = GOOD_MATCH_MUTUAL;
        else goto bad;
    }
    else if (ARG("--match-norm")) {
        if (strcmp(v, "class") == 0) cfg->match.norm_per_class = true;
        else if (strcmp(v, "paper") == 0) cfg->match.norm_per_class = false;
        else goto bad;
    }
    else if (ARG("--alpha")) cfg->match.alpha = strtof(v, NULL);
    else if (ARG("--gate-rel")) cfg->match.gate_rel = strtof(v, NULL);
    else if (ARG("--gate-iou")) cfg->match.gate_iou = strtof(v, NULL);
    else if (ARG("--maxeval")) cfg->refine.maxeval = (uint16_t)atoi(v);
    else if (ARG("--max-refine")) cfg->max_refine = (uint16_t)atoi(v);
    else if (ARG("--kod-min-height")) cfg->kod_min_height_px = strtof(v, NULL);
    else if (ARG("--kod-max-occlusion")) cfg->kod_max_occlusion = strtof(v, NULL);
    else if (ARG("--vars")) cfg->refine.var_mask = (uint8_t)strtol(v, NULL, 0);
    else if (ARG("--w-ground")) cfg->refine.w_ground = strtof(v, NULL);
    else if (ARG("--w-ratio")) cfg->refine.w_ratio = strtof(v, NULL);
    else if (ARG("--bound-xy")) cfg->refine.bound_xy_m = strtof(v, NULL);
    else if (ARG("--bound-yaw")) cfg->refine.bound_yaw_rad = strtof(v, NULL);
    else if (ARG("--bound-size")) cfg->refine.bound_size_rel = strtof(v, NULL);
    else if (ARG("--ratio-tol")) cfg->refine.ratio_tol = strtof(v, NULL);
    else if (ARG("--refine-iou2d-min")) cfg->refine_gate_iou2d_min = strtof(v, NULL);
    else if (ARG("--refine-iou2d-max")) cfg->refine_gate_iou2d_max = strtof(v, NULL);
    else if (ARG("--refine-border")) cfg->refine_gate_border_px = strtof(v, NULL);
    else if (ARG("--score-boost")) cfg->score_boost = strtof(v, NULL);
    else if (ARG("--score-fuse")) {
        if (strcmp(v, "lidar") == 0) cfg->score_fuse = GOOD_FUSE_LIDAR;
        else if (strcmp(v, "noisy-or") == 0) cfg->score_fuse = GOOD_FUSE_NOISY_OR;
        else if (strcmp(v, "mean") == 0) cfg->score_fuse = GOOD_FUSE_MEAN;
        else if (strcmp(v, "boost") == 0) cfg->score_fuse = GOOD_FUSE_BOOST;
        else goto bad;
    }
    else if (ARG("--kod-thr")) {
        if (parse_class_thr(o, v, cfg->kod_threshold) != 0) goto bad;
    }
    else return 0;
#undef ARG
    return 1;
bad:
    fprintf(stderr, "bad value '%s' for %s\n", argv[*i], a);
    return -1;
}
