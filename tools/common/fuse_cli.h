/* SPDX-License-Identifier: MIT */
#ifndef GOOD_FUSE_CLI_H
#define GOOD_FUSE_CLI_H
/*
 * The configuration and the stage switches shared by the fusion tools (good-kitti, good-replay, good-nusc):
 * one parser, so the same flags mean the same thing in each. Every flag is a shorthand for one or more keys
 * of the configuration (good_conf.h, docs/CONFIG.md) and goes through the same table: the same range
 * checks, the message naming the flag. The effective configuration is built in this order:
 *   1. the library defaults (good_fuser_config_default, good_track_config_default, ...);
 *   2. the built-in section of the detector named by `--det3d NAME` (good_conf_builtin: pointgnn's score
 *      map, gates and bounds), then what the tool sets for its data (good-nusc's score maps);
 *   3. each `--config FILE` in turn (its lines without a detector, then its `detector.NAME.` section);
 *   4. the flags, in their order on the command line (wherever --config is: a flag overrides the file).
 * `--print-config` writes the result in the file format (it loads back to the same bytes).
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "good/good_can.h"
#include "good/good_conf.h"
#include "good/good_fuser.h"
#include "good/good_lcm.h"
#include "good/good_track.h"

/* The detector's files, `det3d.*` keys (good-kitti's tracking layout). */
typedef struct fuse_det_input {
    char dir[64];      /* det3d.dir: the folder under ROOT/detections/ ("": the detector's name) */
    uint32_t classes;  /* det3d.classes: the class folders read (bits of class ids) */
    uint8_t format;    /* det3d.format: FUSE_DET_FORMAT_* */
} fuse_det_input_t;

enum { FUSE_DET_FORMAT_KITTI = 0, /* KITTI tracking result lines (PointRCNN's), rotation_y as written */
       FUSE_DET_FORMAT_POINTGNN = 1 /* Point-GNN's: the same columns, rotation_y off by pi */ };

typedef struct fuse_cli {
    good_fuser_config_t cfg; /* the fuser's config after the flags */
    bool track;              /* run the tracker after the fuser (`run.track`; --no-track clears) */
    good_track_config_t track_cfg; /* the tracker's config */
    fuse_det_input_t det;    /* det3d.* */
    const char *stats_path;  /* --stats FILE */
    const char *objects_path; /* --objects FILE */
    int quiet;               /* --quiet */
    const char *det3d;       /* --det3d NAME (looked up anywhere in argv by fuse_cli_init), or NULL */
    const char *const *class_names; /* class id -> name, for the keys and --kod-thr / --track-class (KITTI's) */
    size_t n_class_names;
    good_can_config_t *can_cfg;           /* the tool's CAN config (can.* keys), or NULL */
    good_lcm_collector_config_t *col_cfg; /* the tool's frame assembly (collector.* keys), or NULL */
    int config_flags;        /* --config FILE and --print-config [--doc] are taken (fuse_cli_config called) */
    int print_config;        /* 1: --print-config; 2: with --doc */
    good_conf_t conf;        /* the parser's context (pointers into this struct) */
} fuse_cli_t;

/* Library defaults, then the built-in section of `--det3d NAME`. 0, or CLI_EXIT_USAGE (message on stderr). */
int fuse_cli_init(fuse_cli_t *o, int argc, char **argv);

/* Every --config FILE of argv, in order (after the tool's own defaults and its can_cfg / col_cfg). From then
 * on fuse_cli_arg takes --config, --print-config and --doc. 0, or CLI_EXIT_USAGE (message on stderr). */
int fuse_cli_config(fuse_cli_t *o, int argc, char **argv);

/* Consumes argv[*i] (and its value, advancing *i) when it is a shared flag.
 * Returns 1 when consumed, 0 when not a shared flag, -1 on a bad value (message on stderr naming the flag). */
int fuse_cli_arg(fuse_cli_t *o, int argc, char **argv, int *i);

/* Sets key to value on behalf of flag (a tool's own shorthand, e.g. --cameras): 0, or -1 (message). */
int fuse_cli_set(fuse_cli_t *o, const char *flag, const char *key, const char *value);

/* After the flags: the checks across keys (fuser.ground_plane = fuser.ground.plane). 0, or -1 (message). */
int fuse_cli_check(fuse_cli_t *o);

/* The effective configuration in the file format (doc: the markdown table of docs/CONFIG.md). */
void fuse_cli_print_config(fuse_cli_t *o, FILE *f, const char *prog, int doc);

/* After the flags, in every fusion tool: fuse_cli_check, then --print-config [--doc] (printed on stdout,
 * nothing run). -1: go on; else the exit code to return (CLI_EXIT_USAGE, CLI_EXIT_OK, CLI_EXIT_RUNTIME). */
int fuse_cli_done(fuse_cli_t *o, const char *prog);

/* The shared part of the usage text. */
void fuse_cli_usage(FILE *f);

#endif /* GOOD_FUSE_CLI_H */
