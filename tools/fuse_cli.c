/* SPDX-License-Identifier: MIT */
#include "fuse_cli.h"

#include <stdlib.h>
#include <string.h>

#include "kitti_io.h"

void fuse_cli_usage(FILE *f)
{
    fputs("  stage switches: --no-kod --no-refine --no-add --no-track --baseline (every stage off)\n"
          "  --matching one-sided|mutual   (default mutual)\n"
          "  extensions: --alpha A  --gate-rel R  --gate-iou I  --maxeval N  --max-refine N  --vars MASK\n"
          "              --score-fuse lidar|noisy-or|mean|boost  --score-boost B\n"
          "              --kod-thr CLASS=T (normalised score; repeatable)  --kod-min-height PX\n"
          "              --kod-max-occlusion SHARE\n"
          "              --w-ground W  --w-ratio W\n"
          "              --bound-xy M  --bound-yaw R  --bound-size REL\n"
          "              --stats FILE  --objects FILE (provenance per result line)  --quiet\n",
          f);
}

void fuse_cli_init(fuse_cli_t *o, int argc, char **argv)
{
    int i;
    memset(o, 0, sizeof *o);
    good_fuser_config_default(&o->cfg);
    o->track = true;
    o->add = true;
    for (i = 1; i + 1 < argc; i++) {
        if (strcmp(argv[i], "--det3d") == 0 && strcmp(argv[i + 1], "pointgnn") == 0) {
            /* Point-GNN's raw scores are about 0..160; on the dev sequences noisy-OR
             * ranked best, and keep-or-delete above 0.3 cost BEV hard AP (docs/EVALUATION.md) */
            o->cfg.score3d.kind = GOOD_SCORE_LOGISTIC;
            o->cfg.score3d.offset = 25.0f; /* about the median raw score: 0.5 */
            o->cfg.score3d.scale = 20.0f;  /* the 90th percentile (95) maps to 0.97, not to 1 - 1e-7 */
            o->cfg.score_fuse = GOOD_FUSE_NOISY_OR;
            o->cfg.kod_threshold[GOOD_CLASS_CAR] = 0.3f;
        }
    }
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
    else if (strcmp(a, "--no-refine") == 0) cfg->enable_refine = false;
    else if (strcmp(a, "--no-add") == 0) o->add = false;
    else if (strcmp(a, "--no-track") == 0) o->track = false;
    else if (strcmp(a, "--baseline") == 0) {
        /* every stage off: the 3D detections pass through with their own (normalised) score */
        cfg->enable_match = false;
        cfg->enable_kod = false;
        cfg->enable_refine = false;
        o->add = false;
        o->track = false;
    }
    else if (ARG("--matching")) {
        if (strcmp(v, "one-sided") == 0) cfg->match.mode = GOOD_MATCH_ONE_SIDED;
        else if (strcmp(v, "mutual") == 0) cfg->match.mode = GOOD_MATCH_MUTUAL;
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
    else if (ARG("--score-boost")) cfg->score_boost = strtof(v, NULL);
    else if (ARG("--score-fuse")) {
        if (strcmp(v, "lidar") == 0) cfg->score_fuse = GOOD_FUSE_LIDAR;
        else if (strcmp(v, "noisy-or") == 0) cfg->score_fuse = GOOD_FUSE_NOISY_OR;
        else if (strcmp(v, "mean") == 0) cfg->score_fuse = GOOD_FUSE_MEAN;
        else if (strcmp(v, "boost") == 0) cfg->score_fuse = GOOD_FUSE_BOOST;
        else goto bad;
    }
    else if (ARG("--kod-thr")) {
        if (parse_class_thr(v, cfg->kod_threshold) != 0) goto bad;
    }
    else return 0;
#undef ARG
    return 1;
bad:
    fprintf(stderr, "bad value '%s' for %s\n", argv[*i], a);
    return -1;
}
