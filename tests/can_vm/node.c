/* SPDX-License-Identifier: MIT */
/*
 * The sender inside the CAN test VM (statically linked): encodes synthetic fused objects with the
 * project's encoder and writes them through the SocketCAN writer, one frame every --period-ms.
 *
 *   can_vm_node IFACE [--fd] [--frames N] [--objects N] [--period-ms N] [--down-at K --up-at M]
 *
 * --down-at / --up-at take IFACE down before frame K and up again before frame M (SIOCSIFFLAGS, as
 * `ip link set IFACE down` does), so the writer meets ENETDOWN mid-run. Stdout: for every message the
 * writer reported sent, `SENT <candump log line>`; for every object of every frame, `REF frame k values`;
 * at the end `NODE frames .. sent .. dropped .. net_down .. queue_full .. max_send_us ..`. Exit 0 unless
 * the writer could not be opened.
 */
#define _DEFAULT_SOURCE 1
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>

#include "good/good_can.h"

static int64_t now_us(int clk)
{
    struct timespec ts;
    clock_gettime(clk, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static int set_up(const char *ifname, int up)
{
    struct ifreq ifr;
    int s = socket(AF_INET, SOCK_DGRAM, 0), rc = -1;
    if (s < 0) return -1;
    memset(&ifr, 0, sizeof ifr);
    strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
    if (ioctl(s, SIOCGIFFLAGS, &ifr) == 0) {
        if (up) ifr.ifr_flags = (short)(ifr.ifr_flags | IFF_UP);
        else ifr.ifr_flags = (short)(ifr.ifr_flags & ~IFF_UP);
        rc = ioctl(s, SIOCSIFFLAGS, &ifr);
    }
    close(s);
    return rc;
}

static good_object_t g_objs[GOOD_CAN_MAX_OBJECTS];
static good_can_frame_t g_frame;
static good_can_enc_t g_enc;
static good_can_writer_t g_w;

int main(int argc, char **argv)
{
    const char *ifname;
    int fd_mode = 0, frames = 40, n = 10, period_ms = 10, down_at = -1, up_at = -1, i, f, k;
    int64_t max_send_us = 0;
    good_can_config_t cfg;
    good_status_t st;
    if (argc < 2) {
        fprintf(stderr, "usage: can_vm_node IFACE [--fd] [--frames N] [--objects N] [--period-ms N] "
                        "[--down-at K --up-at M]\n");
        return 2;
    }
    ifname = argv[1];
    for (i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--fd") == 0) fd_mode = 1;
        else if (strcmp(argv[i], "--frames") == 0 && i + 1 < argc) frames = atoi(argv[++i]);
        else if (strcmp(argv[i], "--objects") == 0 && i + 1 < argc) n = atoi(argv[++i]);
        else if (strcmp(argv[i], "--period-ms") == 0 && i + 1 < argc) period_ms = atoi(argv[++i]);
        else if (strcmp(argv[i], "--down-at") == 0 && i + 1 < argc) down_at = atoi(argv[++i]);
        else if (strcmp(argv[i], "--up-at") == 0 && i + 1 < argc) up_at = atoi(argv[++i]);
        else return 2;
    }
    if (n < 0 || n > (int)GOOD_CAN_MAX_OBJECTS) return 2;
    good_can_config_default(&cfg);
    cfg.layout = (uint8_t)(fd_mode ? GOOD_CAN_LAYOUT_FD : GOOD_CAN_LAYOUT_CLASSIC);
    if (good_can_enc_init(&g_enc, &cfg) < 0) return 1;
    if ((st = good_can_writer_open(&g_w, ifname, fd_mode != 0)) < 0) {
        printf("NODE open %s failed: %s errno %d (%s)\n", ifname, good_status_str(st), g_w.stats.last_errno,
               strerror(g_w.stats.last_errno));
        return 1;
    }
    for (f = 0; f < frames; f++) {
        int64_t t = now_us(CLOCK_REALTIME), t0, t1;
        size_t sent = 0, m;
        if (f == down_at) printf("NODE down %d\n", set_up(ifname, 0));
        if (f == up_at) printf("NODE up %d\n", set_up(ifname, 1));
        for (k = 0; k < n; k++) { /* deterministic objects that move with the frame */
            good_object_t *o = &g_objs[k];
            memset(o, 0, sizeof *o);
            o->box.center[0] = 3.0f + 2.5f * (float)k + 0.13f * (float)f;
            o->box.center[1] = -12.0f + 1.7f * (float)k - 0.05f * (float)f;
            o->box.center[2] = -0.9f + 0.01f * (float)k;
            o->box.size_m[0] = 0.5f + 0.37f * (float)k;
            o->box.size_m[1] = 0.6f + 0.11f * (float)k;
            o->box.size_m[2] = 1.2f + 0.07f * (float)k;
            o->box.yaw = -3.1f + 0.29f * (float)k + 0.001f * (float)f;
            o->box.score = 0.05f + 0.09f * (float)k;
            o->box.class_id = (int16_t)(k % 3);
            o->provenance = (uint8_t)(k % 4);
            o->track_id = (uint32_t)(k % 3 ? 100 + k : 0);
            o->velocity[0] = 1.3f * (float)(k - 5);
            o->velocity[1] = -0.7f * (float)(k - 3);
            o->velocity_valid = (uint8_t)(o->track_id != 0u); /* estimated: as good_track_step marks it */
        }
        if (good_can_enc_step(&g_enc, t, g_objs, (size_t)n, &g_frame) < 0) return 1;
        t0 = now_us(CLOCK_MONOTONIC);
        st = good_can_writer_send(&g_w, &g_frame, &sent);
        t1 = now_us(CLOCK_MONOTONIC);
        if (t1 - t0 > max_send_us) max_send_us = t1 - t0;
        if (st != GOOD_OK) good_can_enc_note_dropped(&g_enc);
        for (m = 0; m < sent; m++) {
            char line[200];
            size_t len;
            if (good_can_log_line(&g_frame.msg[m], g_frame.fd, t, ifname, line, sizeof line, &len) == GOOD_OK) {
                printf("SENT %s", line);
            }
        }
        if (sent > 0) {
            for (k = 0; k < (int)g_frame.n_objects; k++) {
                const good_object_t *o = &g_objs[g_frame.src[k]];
                printf("REF %u %d %d %u %u %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", g_enc.stats.frames - 1u,
                       k, o->box.class_id, o->provenance, o->track_id, (double)o->box.center[0],
                       (double)o->box.center[1], (double)o->box.center[2],
                       o->velocity_valid ? (double)o->velocity[0] : (double)NAN,
                       o->velocity_valid ? (double)o->velocity[1] : (double)NAN, (double)o->box.size_m[0],
                       (double)o->box.size_m[1], (double)o->box.size_m[2], (double)o->box.yaw, (double)o->box.score);
            }
        }
        if (period_ms > 0) usleep((useconds_t)period_ms * 1000u);
    }
    printf("NODE frames %u sent %u dropped %u partial %u net_down %u queue_full %u other %u last_errno %d "
           "max_send_us %lld\n",
           g_w.stats.frames, g_w.stats.msgs_sent, g_w.stats.msgs_dropped, g_w.stats.frames_partial,
           g_w.stats.n_net_down, g_w.stats.n_queue_full, g_w.stats.n_other_error, g_w.stats.last_errno,
           (long long)max_send_us);
    good_can_writer_close(&g_w);
    return 0;
}
