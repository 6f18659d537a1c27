/* SPDX-License-Identifier: MIT */
/* CAN output for the fusion tools: see can_out.h. */
#include "can_out.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void can_out_init(can_out_t *c)
{
    memset(c, 0, sizeof *c);
    good_can_config_default(&c->cfg);
}

void can_out_usage(FILE *f)
{
    fputs("CAN output (lib/io_can/good_objects_classic.dbc, _fd.dbc):\n"
          "  --can-log FILE        candump log of the frames ((time) iface ID#DATA)\n"
          "  --can IFACE           write them to a SocketCAN interface (non-blocking, drops when full)\n"
          "  --can-fd              CAN FD layout (64-byte messages, 3 objects each)\n"
          "  --can-base-id N       11-bit id of the header message (default 0x500)\n"
          "  --can-max-objects N   objects per frame, highest scores kept (default 64)\n"
          "  --can-period-ms N     send at most every N ms of frame time (default: every frame)\n"
          "  --can-log-iface NAME  interface name written in the log (default: --can IFACE or can0)\n"
          "  --can-ref FILE        debug: exact values of every object sent, one line each\n",
          f);
}

static int parse_ulong(const char *flag, const char *v, unsigned long max, unsigned long *out)
{
    char *end = NULL;
    unsigned long x;
    errno = 0;
    x = strtoul(v, &end, 0);
    if (errno != 0 || end == v || *end != '\0' || x > max) {
        fprintf(stderr, "%s: bad value '%s' (0..%lu)\n", flag, v, max);
        return -1;
    }
    *out = x;
    return 0;
}

int can_out_arg(can_out_t *c, int argc, char **argv, int *i)
{
    const char *a = argv[*i];
    const char *v = *i + 1 < argc ? argv[*i + 1] : NULL;
    unsigned long x;
    if (strcmp(a, "--can-fd") == 0) {
        c->cfg.layout = (uint8_t)GOOD_CAN_LAYOUT_FD;
        return 1;
    }
    if (strncmp(a, "--can", 5) != 0) return 0;
    if (strcmp(a, "--can-log") != 0 && strcmp(a, "--can") != 0 && strcmp(a, "--can-ref") != 0 &&
        strcmp(a, "--can-base-id") != 0 && strcmp(a, "--can-max-objects") != 0 &&
        strcmp(a, "--can-period-ms") != 0 && strcmp(a, "--can-log-iface") != 0) {
        return 0;
    }
    if (v == NULL) {
        fprintf(stderr, "%s needs a value\n", a);
        return -1;
    }
    (*i)++;
    if (strcmp(a, "--can-log") == 0) {
        c->log_path = v;
    } else if (strcmp(a, "--can") == 0) {
        c->iface = v;
    } else if (strcmp(a, "--can-ref") == 0) {
        c->ref_path = v;
    } else if (strcmp(a, "--can-log-iface") == 0) {
        if (strlen(v) < 1 || strlen(v) > 15) {
            fprintf(stderr, "--can-log-iface: 1..15 characters\n");
            return -1;
        }
        c->log_iface = v;
    } else if (strcmp(a, "--can-base-id") == 0) {
        if (parse_ulong(a, v, 0x7FBul, &x) < 0) return -1;
        c->cfg.base_id = (uint32_t)x;
    } else if (strcmp(a, "--can-max-objects") == 0) {
        if (parse_ulong(a, v, GOOD_CAN_MAX_OBJECTS, &x) < 0) return -1;
        if (x < 1) {
            fprintf(stderr, "--can-max-objects: 1..%u\n", (unsigned)GOOD_CAN_MAX_OBJECTS);
            return -1;
        }
        c->cfg.max_objects = (uint16_t)x;
    } else { /* --can-period-ms */
        if (parse_ulong(a, v, 3600000ul, &x) < 0) return -1;
        c->cfg.period_us = (uint32_t)(x * 1000ul);
    }
    return 1;
}

int can_out_open(can_out_t *c)
{
    good_status_t st;
    c->enabled = c->log_path != NULL || c->iface != NULL || c->ref_path != NULL;
    if (!c->enabled) return 0;
    if (c->log_iface == NULL) c->log_iface = c->iface != NULL ? c->iface : "can0";
    if ((st = good_can_enc_init(&c->enc, &c->cfg)) < 0) {
        fprintf(stderr, "can: bad CAN config: %s\n", good_status_str(st));
        return -1;
    }
    if (c->log_path != NULL && (c->log = fopen(c->log_path, "w")) == NULL) {
        perror(c->log_path);
        return -1;
    }
    if (c->ref_path != NULL) {
        if ((c->ref = fopen(c->ref_path, "w")) == NULL) {
            perror(c->ref_path);
            return -1;
        }
        fputs("# frame obj_index class provenance track_id x y z vx vy length width height yaw score velocity_var "
              "(the values encoded, LiDAR frame; vx vy nan while the velocity is not valid; velocity_var the "
              "tracker's (m/s)^2, not on the bus)\n",
              c->ref);
    }
    if (c->iface != NULL) {
#ifdef GOOD_CAN_OUT_SOCKET
        st = good_can_writer_open(&c->writer, c->iface, c->cfg.layout == (uint8_t)GOOD_CAN_LAYOUT_FD);
        if (st < 0) {
            fprintf(stderr, "can: cannot open SocketCAN interface '%s': %s (%s)\n", c->iface, good_status_str(st),
                    strerror(c->writer.stats.last_errno));
            return -1;
        }
        c->have_writer = true;
#else
        fprintf(stderr, "can: --can needs a build with GOOD_WITH_SOCKETCAN\n");
        return -1;
#endif
    }
    return 0;
}

int can_out_frame(can_out_t *c, const good_object_t *objs, size_t n, int64_t t_us)
{
    size_t k;
    if (!c->enabled) return 0;
    c->n_calls++;
    (void)good_can_enc_step(&c->enc, t_us, objs, n, &c->frame); /* notes are counted in enc.stats */
    if (c->frame.n_msgs == 0) return 0;                          /* within --can-period-ms */
#ifdef GOOD_CAN_OUT_SOCKET
    if (c->have_writer) {
        size_t sent = 0;
        if (good_can_writer_send(&c->writer, &c->frame, &sent) != GOOD_OK) {
            c->send_partial++;
            good_can_enc_note_dropped(&c->enc);
        }
    }
#endif
    if (c->log != NULL) {
        for (k = 0; k < c->frame.n_msgs; k++) {
            char line[200];
            size_t len = 0;
            if (good_can_log_line(&c->frame.msg[k], c->frame.fd, t_us, c->log_iface, line, sizeof line, &len) < 0 ||
                fwrite(line, 1, len, c->log) != len) {
                fprintf(stderr, "can: writing %s failed\n", c->log_path);
                return -1;
            }
            c->log_lines++;
        }
    }
    if (c->ref != NULL) {
        uint32_t fc = c->enc.stats.frames - 1u;
        for (k = 0; k < c->frame.n_objects; k++) {
            const good_object_t *o = &objs[c->frame.src[k]];
            double vx = o->velocity_valid != 0u ? (double)o->velocity[0] : (double)NAN;
            double vy = o->velocity_valid != 0u ? (double)o->velocity[1] : (double)NAN;
            fprintf(c->ref, "%u %zu %d %u %u %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", fc, k,
                    o->box.class_id, o->provenance, o->track_id, (double)o->box.center[0], (double)o->box.center[1],
                    (double)o->box.center[2], vx, vy, (double)o->box.size_m[0], (double)o->box.size_m[1],
                    (double)o->box.size_m[2], (double)o->box.yaw, (double)o->box.score, (double)o->velocity_var);
        }
    }
    return 0;
}

void can_out_print_stats(const can_out_t *c, FILE *f)
{
    const good_can_enc_stats_t *e = &c->enc.stats;
    if (!c->enabled) return;
    fprintf(f, "can_frames %u\ncan_frames_skipped %u\ncan_frames_truncated %u\ncan_objects %u\n"
               "can_objects_truncated %u\ncan_values_clamped %u\ncan_values_invalid %u\ncan_log_lines %llu\n",
            e->frames, e->frames_skipped, e->frames_truncated, e->objects, e->objects_truncated, e->values_clamped,
            e->values_invalid, (unsigned long long)c->log_lines);
    if (c->have_writer) {
        const good_can_writer_stats_t *w = &c->writer.stats;
        fprintf(f, "can_msgs_sent %u\ncan_msgs_dropped %u\ncan_frames_partial %u\ncan_queue_full %u\n"
                   "can_net_down %u\ncan_other_error %u\n",
                w->msgs_sent, w->msgs_dropped, w->frames_partial, w->n_queue_full, w->n_net_down, w->n_other_error);
    }
}

int can_out_close(can_out_t *c)
{
    int rc = 0;
    if (c->log != NULL && fclose(c->log) != 0) rc = -1;
    if (c->ref != NULL && fclose(c->ref) != 0) rc = -1;
    c->log = c->ref = NULL;
#ifdef GOOD_CAN_OUT_SOCKET
    if (c->have_writer) good_can_writer_close(&c->writer);
#endif
    c->have_writer = false;
    return rc;
}
