/* SPDX-License-Identifier: MIT */
#ifndef GOOD_TOOLS_CAN_OUT_H
#define GOOD_TOOLS_CAN_OUT_H
/*
 * CAN output for the fusion tools (good-kitti, good-replay): one call per frame encodes the fused
 * objects per the project's DBC (lib/io_can/good_objects_{classic,fd}.dbc) and writes them
 *   --can-log FILE   as a candump log (`(time) iface ID#DATA`, python-can's LogReader reads it)
 *   --can IFACE      to a SocketCAN interface (non-blocking: a full queue drops the rest of the frame)
 * Options: --can-fd (CAN FD layout), --can-base-id N (11-bit, default 0x500), --can-max-objects N,
 * --can-period-ms N (send at most every N ms of frame time), --can-log-iface NAME (interface name in
 * the log, default the --can interface or can0), --can-ref FILE (debug: the exact float values of
 * every object sent, one line per object, for tests/check_can_dbc.py).
 *
 * Usage: can_out_init; can_out_arg in the argument loop; can_out_open; can_out_frame per frame;
 * can_out_print_stats; can_out_close.
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "good/good_can.h"

typedef struct can_out {
    const char *log_path;   /* --can-log */
    const char *iface;      /* --can */
    const char *ref_path;   /* --can-ref */
    const char *log_iface;  /* --can-log-iface */
    good_can_config_t cfg;  /* after --can-fd, --can-base-id, --can-max-objects, --can-period-ms */
    bool enabled;           /* some CAN output was asked for */
    good_can_enc_t enc;
    good_can_frame_t frame;
    FILE *log;
    FILE *ref;
    bool have_writer;
    good_can_writer_t writer; /* used when built with the SocketCAN writer (GOOD_CAN_OUT_SOCKET) */
    uint64_t n_calls;       /* can_out_frame calls */
    uint64_t log_lines;     /* candump lines written */
    uint64_t send_partial;  /* frames of which the writer dropped messages */
} can_out_t;

/* Defaults (no output). */
void can_out_init(can_out_t *c);

/* Consumes argv[*i] (and its value, advancing *i) when it is a CAN flag.
 * Returns 1 when consumed, 0 when not a CAN flag, -1 on a bad value (message on stderr). */
int can_out_arg(can_out_t *c, int argc, char **argv, int *i);

/* Opens the log / interface / reference file. Returns 0, or -1 after a message on stderr. */
int can_out_open(can_out_t *c);

/* Encodes and writes one frame (a no-op when nothing was asked for). Never waits on the bus: a full
 * queue or a downed interface is counted, not an error. Returns 0, or -1 when a file write failed. */
int can_out_frame(can_out_t *c, const good_object_t *objs, size_t n, int64_t t_us);

/* Counters as `can_<name> <value>` lines (nothing when disabled). */
void can_out_print_stats(const can_out_t *c, FILE *f);

/* Closes everything; returns -1 when a file could not be flushed. */
int can_out_close(can_out_t *c);

/* The usage text of the CAN flags. */
void can_out_usage(FILE *f);

#endif /* GOOD_TOOLS_CAN_OUT_H */
