/* SPDX-License-Identifier: MIT */
#include "fuse_cli.h"

#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "cli_args.h"

static const char *const k_kitti_classes[] = {"Car", "Pedestrian", "Cyclist"};
static const char *const k_det_format[] = {"kitti", "pointgnn"};
static const char *const k_ignore_none[] = {NULL};

/* The tools' own keys: the detector's files and whether the tracker runs. */
static const good_conf_key_t k_tool_keys[] = {
    {"det3d.dir", GOOD_CONF_USER0, GOOD_CONF_STR, GOOD_CONF_ONE, 1, (uint8_t)sizeof(((fuse_det_input_t *)0)->dir), 0,
     0, offsetof(fuse_det_input_t, dir), 0, 0, 0, NULL, "", "the 3D detections' folder under ROOT/detections/ (\"\": the --det3d name)"},
    {"det3d.classes", GOOD_CONF_USER0, GOOD_CONF_MASK, GOOD_CONF_ONE, 1, 4, 0, 0, offsetof(fuse_det_input_t, classes),
     0, 0, 0, NULL, "", "the class folders read (ROOT/detections/DIR/CLASS/SEQ.txt)"},
    {"det3d.format", GOOD_CONF_USER0, GOOD_CONF_ENUM, GOOD_CONF_ONE, 1, 1, 0, 2, offsetof(fuse_det_input_t, format), 0,
     0, 1, k_det_format, "", "the files' lines: KITTI tracking results (PointRCNN), or Point-GNN's (rotation_y + pi)"},
    {"run.track", GOOD_CONF_USER0 + 1, GOOD_CONF_BOOL, GOOD_CONF_ONE, 1, 1, 0, 0, 0, 0, 0, 1, NULL, "",
     "run the tracker after the fuser (--no-track: false)"},
};

/* Flags as shorthands: a flag with a value sets `key` to it (a `map` translates the flag's words); a switch
 * sets every `key=value` of `sets` (separated by ';'). */
typedef struct flag_key {
    const char *flag;
    const char *key;  /* NULL: a switch */
    const char *sets; /* switch: "k=v;k=v"; flag with a value: NULL, or a map "word:value|word:value" */
} flag_key_t;

static const flag_key_t k_flags[] = {
    {"--no-kod", NULL, "fuser.enable_kod=false"},
    {"--kod", NULL, "fuser.enable_kod=true"},
    {"--no-refine", NULL, "fuser.enable_refine=false"},
    {"--no-add", NULL, "fuser.enable_add=false"},
    {"--no-ground", NULL, "fuser.enable_ground=false"},
    {"--refine-on-plane", NULL, "fuser.refine_on_plane=true"},
    {"--refine-paper", NULL, /* the paper's refine: every matched box, no gate */
     "fuser.refine_gate_iou2d_min=0;fuser.refine_gate_iou2d_max=1;fuser.refine_gate_border_px=-1;"
     "fuser.refine.ratio_tol=0"},
    {"--add-camera-only", NULL, "fuser.add.camera_only=true"},
    {"--no-track", NULL, "run.track=false"},
    {"--baseline", NULL, /* every stage off: the 3D detections pass through with their own (normalised) score */
     "fuser.enable_match=false;fuser.enable_kod=false;fuser.enable_refine=false;fuser.enable_add=false;"
     "fuser.enable_ground=false;run.track=false"},
    {"--add-mode", "fuser.add.mode", NULL},
    {"--add-z", "fuser.add.reseat_z", "keep:false|reseat:true"},
    {"--add-bottom-margin", "fuser.add.bottom_margin_px", NULL},
    {"--add-trunc-quantile", "fuser.add.trunc_quantile", NULL},
    {"--add-yaw-points", "fuser.add.yaw_points", NULL},
    {"--add-score-scale", "fuser.add.score_scale", NULL},
    {"--add-min-score", "fuser.add.min_score_2d.*", NULL},
    {"--add-min-height", "fuser.add.min_height_px", NULL},
    {"--add-steps", "fuser.add.n_steps", NULL},
    {"--add-step", "fuser.add.step_m", NULL},
    {"--add-min-points", "fuser.add.min_points", NULL},
    {"--add-explained-iou", "fuser.add.explained_iou", NULL},
    {"--track-box", "track.cls.*.box_output", "detection:detection|filtered:filtered"},
    {"--track-assign", "track.cls.*.assign", "greedy:greedy|hungarian:hungarian"},
    {"--track-tentative-scale", "track.cls.*.tentative_score_scale", NULL},
    {"--track-coast", "track.cls.*.emit_coast_frames", NULL},
    {"--track-coast-decay", "track.coast_decay", NULL},
    {"--track-p0-vel", "track.p0_vel_m2s2", NULL},
    {"--track-gate-slack", "track.gate_slack_m", NULL},
    {"--track-ego-speed", "track.ego_speed_max_mps", NULL},
    {"--track-fallback", "track.cls.*.fallback_m", NULL},
    {"--multicam", "fuser.multicam", "best:best|both:both"},
    {"--matching", "fuser.match.mode", "one-sided:one-sided|mutual:mutual"},
    {"--match-norm", "fuser.match.norm_per_class", "class:true|paper:false"},
    {"--alpha", "fuser.match.alpha", NULL},
    {"--gate-rel", "fuser.match.gate_rel", NULL},
    {"--gate-iou", "fuser.match.gate_iou", NULL},
    {"--maxeval", "fuser.refine.maxeval", NULL},
    {"--xtol-rel", "fuser.refine.xtol_rel", NULL},
    {"--max-refine", "fuser.max_refine", NULL},
    {"--kod-min-height", "fuser.kod_min_height_px", NULL},
    {"--kod-max-occlusion", "fuser.kod_max_occlusion", NULL},
    {"--vars", "fuser.refine.var_mask", NULL},
    {"--w-ground", "fuser.refine.w_ground", NULL},
    {"--ground-view-margin", "fuser.ground_view_margin_m", NULL},
    {"--w-ratio", "fuser.refine.w_ratio", NULL},
    {"--bound-xy", "fuser.refine.bound_xy_m", NULL},
    {"--bound-yaw", "fuser.refine.bound_yaw_rad", NULL},
    {"--bound-size", "fuser.refine.bound_size_rel", NULL},
    {"--ratio-tol", "fuser.refine.ratio_tol", NULL},
    {"--refine-iou2d-min", "fuser.refine_gate_iou2d_min", NULL},
    {"--refine-iou2d-max", "fuser.refine_gate_iou2d_max", NULL},
    {"--refine-border", "fuser.refine_gate_border_px", NULL},
    {"--score-boost", "fuser.score_boost", NULL},
    {"--score-fuse", "fuser.score_fuse", "lidar:lidar|noisy-or:noisy-or|mean:mean|boost:boost"},
};

/* --track-class CLASS.FIELD=V: the short field names of the flag and the key each one is */
static const struct {
    const char *field, *key;
} k_track_fields[] = {
    {"min_hits", "min_hits"}, {"max_age", "max_age"}, {"coast", "emit_coast_frames"},
    {"coast_min_hits", "coast_min_hits"}, {"filtered", "box_output"}, {"confirm", "confirm_score"},
    {"tentative", "tentative_score_scale"}, {"fallback", "fallback_m"}, {"threshold", "threshold"},
    {"max_speed", "max_speed_mps"}, {"vel_min_hits", "vel_min_hits"}, {"size_avg", "size_avg"},
    {"rescore", "rescore_w"}, {"rescore_hits", "rescore_hits"}, {"p0_vel", "p0_vel_m2s2"},
    {"rescore_mode", "rescore_mode"},
};

void fuse_cli_usage(FILE *f)
{
    fputs("  configuration: --config FILE (key = value lines, docs/CONFIG.md; repeatable; the flags override it)\n"
          "              --print-config (the effective configuration on stdout, in that format; --doc: the table)\n"
          "  stage switches: --no-kod --no-refine --no-add --no-track --baseline (every stage off)\n"
          "              --kod (keep-or-delete on where the detector's default is off: pointgnn)\n"
          "  --matching one-sided|mutual   (default mutual)\n"
          "  --multicam best|both          (a box matched in several cameras: the most confident one's pair, or\n"
          "                                every pair used, the highest 2D score; default best)\n"
          "  --match-norm class|paper      (default class: eq. 3-7 within each class; paper: over every box)\n"
          "  extensions: --alpha A  --gate-rel R  --gate-iou I  --maxeval N  --xtol-rel X  --max-refine N  --vars MASK\n"
          "              --score-fuse lidar|noisy-or|mean|boost  --score-boost B\n"
          "              --kod-thr CLASS=T (normalised score; repeatable)  --kod-min-height PX\n"
          "              --kod-max-occlusion SHARE\n"
          "              --w-ground W  --w-ratio W  --no-ground (plane, not the grid)\n"
          "              --ground-view-margin M (the grid where the cameras look, grown by M m; < 0: all of it)\n"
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
          "              --stats FILE  --objects FILE (provenance per result line)  --quiet\n"
          "  every flag above is a key of the configuration (docs/CONFIG.md says which), with its range\n",
          f);
}

/* The context with the pointers of this fuse_cli_t (set before every use: the struct may have moved). */
static good_conf_t *conf_of(fuse_cli_t *o)
{
    good_conf_t *c = &o->conf;
    if (good_conf_init(c) != GOOD_OK) { /* only a tool built against another library's headers */
        fprintf(stderr, "good_conf_init: the library was built with other capacities (GOOD_ERR_ABI)\n");
        exit(1);
    }
    c->base[GOOD_CONF_FUSER] = &o->cfg;
    c->base[GOOD_CONF_TRACK] = &o->track_cfg;
    c->base[GOOD_CONF_COLLECTOR] = o->col_cfg;
    c->base[GOOD_CONF_CAN] = o->can_cfg;
    c->base[GOOD_CONF_USER0] = &o->det;
    c->base[GOOD_CONF_USER0 + 1] = &o->track;
    c->user_keys = k_tool_keys;
    c->n_user_keys = sizeof k_tool_keys / sizeof k_tool_keys[0];
    c->class_names = o->class_names;
    c->n_class_names = o->n_class_names;
    c->detector = o->det3d;
    c->ignore_prefixes = k_ignore_none;
    return c;
}

int fuse_cli_init(fuse_cli_t *o, int argc, char **argv)
{
    int i;
    good_conf_t *c;
    (void)memset(o, 0, sizeof *o);
    good_fuser_config_default(&o->cfg);
    o->track = true;
    o->class_names = k_kitti_classes;
    o->n_class_names = sizeof k_kitti_classes / sizeof k_kitti_classes[0];
    good_track_config_default(&o->track_cfg);
    o->det.classes = (1u << GOOD_CLASS_CAR) | (1u << GOOD_CLASS_PEDESTRIAN) | (1u << GOOD_CLASS_CYCLIST);
    o->det.format = FUSE_DET_FORMAT_KITTI;
    for (i = 1; i + 1 < argc; i++) {
        if (strcmp(argv[i], "--det3d") == 0) {
            o->det3d = argv[i + 1];
        }
    }
    c = conf_of(o);
    if (good_conf_parse(c, good_conf_builtin, strlen(good_conf_builtin)) < 0) {
        fprintf(stderr, "%s: the built-in detector sections: %s\n", cli_prog(), c->errmsg);
        return CLI_EXIT_USAGE;
    }
    return 0;
}

/* The whole file in a heap buffer (the tools may allocate; the parser does not). */
static char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t cap = 0, n = 0;
    if (f == NULL) {
        return NULL;
    }
    for (;;) {
        size_t got;
        if (n + 4096u + 1u > cap) {
            char *nb;
            cap = 2u * cap + 8192u;
            if ((nb = realloc(buf, cap)) == NULL) {
                free(buf);
                fclose(f);
                return NULL;
            }
            buf = nb;
        }
        got = fread(buf + n, 1, cap - n - 1u, f);
        n += got;
        if (got == 0u) {
            break;
        }
    }
    if (ferror(f)) {
        free(buf);
        fclose(f);
        return NULL;
    }
    fclose(f);
    buf[n] = '\0';
    *len = n;
    return buf;
}

int fuse_cli_config(fuse_cli_t *o, int argc, char **argv)
{
    int i;
    o->config_flags = 1;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--config") == 0) {
            good_conf_t *c;
            size_t len = 0;
            char *text;
            if (i + 1 >= argc) {
                return cli_missing("--config");
            }
            if ((text = read_file(argv[i + 1], &len)) == NULL) {
                fprintf(stderr, "%s: --config %s: cannot read it\n", cli_prog(), argv[i + 1]);
                return CLI_EXIT_USAGE;
            }
            c = conf_of(o);
            if (memchr(text, '\0', len) != NULL) {
                fprintf(stderr, "%s: --config %s: not a text file\n", cli_prog(), argv[i + 1]);
                free(text);
                return CLI_EXIT_USAGE;
            }
            if (good_conf_parse(c, text, len) < 0) {
                fprintf(stderr, "%s: --config %s: %s\n", cli_prog(), argv[i + 1], c->errmsg);
                free(text);
                return CLI_EXIT_USAGE;
            }
            free(text);
            i++;
        }
    }
    return 0;
}

int fuse_cli_set(fuse_cli_t *o, const char *flag, const char *key, const char *value)
{
    good_conf_t *c = conf_of(o);
    if (good_conf_set(c, key, value, flag) < 0) {
        fprintf(stderr, "%s: %s (the key %s)\n", cli_prog(), c->errmsg, key);
        return -1;
    }
    return 0;
}

/* A flag's word through its map "word:value|word:value": the value, or NULL. */
static const char *map_word(const char *map, const char *word, char *buf, size_t cap)
{
    const char *p = map;
    const size_t wn = strlen(word);
    while (p != NULL && *p != '\0') {
        const char *colon = strchr(p, ':'), *bar = strchr(p, '|');
        const char *end = bar != NULL ? bar : p + strlen(p);
        if (colon != NULL && colon < end && (size_t)(colon - p) == wn && strncmp(p, word, wn) == 0 &&
            (size_t)(end - colon - 1) < cap) {
            (void)memcpy(buf, colon + 1, (size_t)(end - colon - 1));
            buf[end - colon - 1] = '\0';
            return buf;
        }
        p = bar != NULL ? bar + 1 : NULL;
    }
    return NULL;
}

/* "k=v;k=v" */
static int apply_sets(fuse_cli_t *o, const char *flag, const char *sets)
{
    char key[96], val[32];
    const char *p = sets;
    while (*p != '\0') {
        const char *eq = strchr(p, '='), *semi = strchr(p, ';');
        const char *end = semi != NULL ? semi : p + strlen(p);
        if (eq == NULL || (size_t)(eq - p) >= sizeof key || (size_t)(end - eq - 1) >= sizeof val) {
            return -1;
        }
        (void)memcpy(key, p, (size_t)(eq - p));
        key[eq - p] = '\0';
        (void)memcpy(val, eq + 1, (size_t)(end - eq - 1));
        val[end - eq - 1] = '\0';
        if (fuse_cli_set(o, flag, key, val) != 0) {
            return -1;
        }
        p = semi != NULL ? semi + 1 : end;
    }
    return 0;
}

/* --kod-thr CLASS=T and --track-class CLASS.FIELD=V: the key of the class's field */
static int class_flag(fuse_cli_t *o, const char *flag, const char *v)
{
    char key[128], cls[40];
    const char *eq = strchr(v, '=');
    if (strcmp(flag, "--kod-thr") == 0) {
        if (eq == NULL || eq == v || (size_t)(eq - v) >= sizeof cls) {
            fprintf(stderr, "%s: %s: '%s' is not CLASS=THRESHOLD\n", cli_prog(), flag, v);
            return -1;
        }
        (void)snprintf(key, sizeof key, "fuser.kod_threshold.%.*s", (int)(eq - v), v);
    } else {
        const char *dot = strchr(v, '.');
        size_t k, fn;
        const char *field = NULL;
        if (dot == NULL || eq == NULL || eq < dot || dot == v || (size_t)(dot - v) >= sizeof cls) {
            fprintf(stderr, "%s: %s: '%s' is not CLASS.FIELD=VALUE\n", cli_prog(), flag, v);
            return -1;
        }
        fn = (size_t)(eq - dot - 1);
        for (k = 0; k < sizeof k_track_fields / sizeof k_track_fields[0]; k++) {
            if (strlen(k_track_fields[k].field) == fn && strncmp(dot + 1, k_track_fields[k].field, fn) == 0) {
                field = k_track_fields[k].key;
            }
        }
        if (field == NULL) {
            fprintf(stderr, "%s: %s: '%.*s' is not a field of --track-class\n", cli_prog(), flag, (int)fn, dot + 1);
            return -1;
        }
        (void)snprintf(key, sizeof key, "track.cls.%.*s.%s", (int)(dot - v), v, field);
    }
    {
        good_conf_t *c = conf_of(o);
        char label[64];
        (void)snprintf(label, sizeof label, "%s %.40s", flag, v);
        if (good_conf_set(c, key, eq + 1, label) < 0) {
            fprintf(stderr, "%s: %s (the key %s)\n", cli_prog(), c->errmsg, key);
            return -1;
        }
    }
    return 0;
}

int fuse_cli_arg(fuse_cli_t *o, int argc, char **argv, int *i)
{
    const char *a = argv[*i];
    const char *v = *i + 1 < argc ? argv[*i + 1] : NULL;
    size_t k;
    if (strcmp(a, "--stats") == 0 || strcmp(a, "--objects") == 0 || strcmp(a, "--kod-thr") == 0 ||
        strcmp(a, "--track-class") == 0 || (o->config_flags && strcmp(a, "--config") == 0)) {
        if (v == NULL) {
            (void)cli_missing(a);
            return -1;
        }
        (*i)++;
        if (strcmp(a, "--stats") == 0) o->stats_path = v;
        else if (strcmp(a, "--objects") == 0) o->objects_path = v;
        else if (strcmp(a, "--config") == 0) { /* read by fuse_cli_config */ }
        else if (class_flag(o, a, v) != 0) return -1;
        return 1;
    }
    if (strcmp(a, "--quiet") == 0) {
        o->quiet = 1;
        return 1;
    }
    if (o->config_flags && strcmp(a, "--print-config") == 0) {
        o->print_config = o->print_config > 1 ? o->print_config : 1;
        return 1;
    }
    if (o->config_flags && strcmp(a, "--doc") == 0) {
        o->print_config = 2;
        return 1;
    }
    for (k = 0; k < sizeof k_flags / sizeof k_flags[0]; k++) {
        const flag_key_t *f = &k_flags[k];
        if (strcmp(a, f->flag) != 0) {
            continue;
        }
        if (f->key == NULL) {
            return apply_sets(o, a, f->sets) == 0 ? 1 : -1;
        }
        if (v == NULL) {
            (void)cli_missing(a);
            return -1;
        }
        (*i)++;
        if (f->sets != NULL) { /* the flag's own words */
            char buf[32];
            const char *val = map_word(f->sets, v, buf, sizeof buf);
            if (val == NULL) {
                char words[96] = "";
                const char *p = f->sets;
                size_t n = 0;
                while (*p != '\0' && n + 1u < sizeof words) { /* "a:x|b:y" -> "a|b" */
                    const char *colon = strchr(p, ':'), *bar = strchr(p, '|');
                    const size_t wl = colon != NULL ? (size_t)(colon - p) : strlen(p);
                    n += (size_t)snprintf(words + n, sizeof words - n, "%s%.*s", n ? "|" : "", (int)wl, p);
                    if (bar == NULL) break;
                    p = bar + 1;
                }
                fprintf(stderr, "%s: %s: '%s' is not one of %s\n", cli_prog(), a, v, words);
                return -1;
            }
            return fuse_cli_set(o, a, f->key, val) == 0 ? 1 : -1;
        }
        return fuse_cli_set(o, a, f->key, v) == 0 ? 1 : -1;
    }
    return 0;
}

int fuse_cli_check(fuse_cli_t *o)
{
    if (memcmp(o->cfg.ground_plane, o->cfg.ground.plane, sizeof o->cfg.ground_plane) != 0) {
        fprintf(stderr, "%s: fuser.ground_plane must equal fuser.ground.plane (set both)\n", cli_prog());
        return -1;
    }
    return 0;
}

int fuse_cli_done(fuse_cli_t *o, const char *prog)
{
    if (fuse_cli_check(o) != 0) {
        return CLI_EXIT_USAGE;
    }
    if (o->print_config) { /* the effective configuration: nothing is read or run */
        fuse_cli_print_config(o, stdout, prog, o->print_config > 1);
        return fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_RUNTIME;
    }
    return -1;
}

static void emit_line(void *ctx, const char *line)
{
    FILE *f = (FILE *)ctx;
    fputs(line, f);
    fputc('\n', f);
}

void fuse_cli_print_config(fuse_cli_t *o, FILE *f, const char *prog, int doc)
{
    good_conf_t *c = conf_of(o);
    if (doc) {
        fputs("| key | type | unit | range | default | meaning |\n|---|---|---|---|---|---|\n", f);
        size_t k;
        good_conf_print(c, GOOD_CONF_PRINT_DOC, emit_line, f);
        fputs("\n| flag | the key(s) it sets |\n|---|---|\n", f);
        for (k = 0; k < sizeof k_flags / sizeof k_flags[0]; k++) {
            const flag_key_t *g = &k_flags[k];
            if (g->key == NULL) {
                fprintf(f, "| `%s` | `%s` |\n", g->flag, g->sets);
            } else if (g->sets != NULL) { /* the words, and the value each one sets where it differs */
                const char *p = g->sets;
                fprintf(f, "| `%s WORD` | `%s`; WORD: ", g->flag, g->key);
                while (p != NULL && *p != '\0') {
                    const char *colon = strchr(p, ':'), *bar = strchr(p, '|');
                    const int wl = (int)(colon - p), vl = (int)((bar != NULL ? bar : p + strlen(p)) - colon - 1);
                    fprintf(f, "%s`%.*s`", p == g->sets ? "" : ", ", wl, p);
                    if (wl != vl || strncmp(p, colon + 1, (size_t)wl) != 0) {
                        fprintf(f, " (`%.*s`)", vl, colon + 1);
                    }
                    p = bar != NULL ? bar + 1 : NULL;
                }
                fputs(" |\n", f);
            } else {
                fprintf(f, "| `%s V` | `%s` |\n", g->flag, g->key);
            }
        }
        fputs("| `--kod-thr CLASS=T` | `fuser.kod_threshold.CLASS` |\n"
              "| `--track-class CLASS.FIELD=V` | `track.cls.CLASS.KEY`; FIELD (KEY where it differs): ", f);
        for (k = 0; k < sizeof k_track_fields / sizeof k_track_fields[0]; k++) {
            fprintf(f, "%s`%s`", k ? ", " : "", k_track_fields[k].field);
            if (strcmp(k_track_fields[k].field, k_track_fields[k].key) != 0) {
                fprintf(f, " (`%s`)", k_track_fields[k].key);
            }
        }
        fputs(" |\n| `--cameras N` (good-replay, good-node) | `collector.n_cameras` |\n"
              "| `--window-us W` (good-replay) | `collector.window_us` |\n"
              "| `--timeout-us T` (good-replay) | `collector.timeout_us` |\n", f);
        return;
    }
    fprintf(f, "# %s --print-config: the effective configuration (defaults, --det3d %s, --config, flags)\n", prog,
            o->det3d != NULL ? o->det3d : "(none)");
    good_conf_print(c, 0u, emit_line, f);
}
