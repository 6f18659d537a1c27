/* SPDX-License-Identifier: MIT */
#ifndef GOOD_FUSE_CLI_H
#define GOOD_FUSE_CLI_H
/*
 * The stage switches and extensions shared by the fusion tools (good-kitti,
 * good-replay): one parser, so the same flags mean the same thing in each.
 */
#include <stdbool.h>
#include <stdio.h>

#include "good/good_fuser.h"
#include "good/good_track.h"

typedef struct fuse_cli {
    good_fuser_config_t cfg; /* the fuser's config after the flags */
    bool track;              /* run the tracker after the fuser (--no-track clears) */
    good_track_config_t track_cfg; /* the tracker's config after the --track-* flags */
    const char *stats_path;  /* --stats FILE */
    const char *objects_path; /* --objects FILE */
    int quiet;               /* --quiet */
    int (*class_id)(const char *name); /* class names of --kod-thr / --track-class (default kitti_class_id) */
} fuse_cli_t;

/* Library defaults, then the per-detector defaults that `--det3d NAME` implies
 * (looked up anywhere in argv, so that later flags override them). */
void fuse_cli_init(fuse_cli_t *o, int argc, char **argv);

/* Consumes argv[*i] (and its value, advancing *i) when it is a shared flag.
 * Returns 1 when consumed, 0 when not a shared flag, -1 on a bad value (message on stderr). */
int fuse_cli_arg(fuse_cli_t *o, int argc, char **argv, int *i);

/* The shared part of the usage text. */
void fuse_cli_usage(FILE *f);

#endif /* GOOD_FUSE_CLI_H */
