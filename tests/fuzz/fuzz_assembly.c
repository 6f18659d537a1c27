/* SPDX-License-Identifier: MIT */
/*
 * libFuzzer harness: frame assembly. The input is a collector configuration
 * and then a sequence of pushes (3D, 2D, points chunks) and pops with fuzzed
 * sensor times, sweep ids, receive times (which may jump back), counts and
 * boxes; the end of the input flushes the collector.
 *   [n_cameras u8][n_slots u8][window_ms u8][timeout_ms u8][offset_ms i8 x 2]
 *   records: [op u8][dt_rx_ms i16] then by op % 4:
 *     0 det3d:  [dt_t_us i32][d_sweep i8][n u8] n x box3d
 *     1 det2d:  [camera u8][dt_t_us i32][n u8] n x box2d
 *     2 points: [dt_t_us i32][d_sweep i8][n_total u32][chunk u16][n_chunks u16][n u16] n x 4 floats
 *     3 pop (op bit 2: flush)
 * Findings: a crash or sanitizer report, and any broken invariant:
 *   - every push counts once in rx_messages; a refused one in exactly one drop counter, an accepted one in none;
 *   - frames leave in increasing sweep time (until a clock jump back resets the collector), within the capacities, with finite points only, and only the
 *     configured cameras present;
 *   - after the final flush, every accepted 3D message left as a frame or is counted as an overflow, and every
 *     accepted 2D message joined an emitted frame or is counted (unmatched, or in an evicted frame).
 */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_check.h"
#include "fuzz_input.h"
#include "good/good_lcm.h"

#define MAX_POINTS 8192u

static good_lcm_collector_config_t g_cfg;
static good_lcm_collector_t g_col;
static float g_ws[GOOD_LCM_COLLECTOR_WORKSPACE_BYTES(GOOD_LCM_MAX_SLOTS, MAX_POINTS) / sizeof(float)];
static good_box3d_t g_b3[256];
static good_box2d_t g_b2[256];
static float g_xyzi[GOOD_LCM_CHUNK_POINTS * 4u];

typedef struct run {
    uint64_t resets;
    bool emitted;
    int64_t last_t;
    uint64_t accepted3d, accepted2d, cams_emitted;
} run_t;

static uint64_t drops(const good_lcm_counters_t *k)
{
    return k->drop_invalid + k->drop_late + k->drop_duplicate;
}

static void check_push(good_status_t st, const good_lcm_counters_t *before)
{
    const good_lcm_counters_t *after = good_lcm_collector_counters(&g_col);
    FZ_CHECK(after->rx_messages == before->rx_messages + 1u);
    if (st == GOOD_ERR_RANGE) {
        FZ_CHECK(drops(after) == drops(before) + 1u);
    } else {
        FZ_CHECK(st == GOOD_OK || st == GOOD_NOTE_TRUNCATED);
        FZ_CHECK(drops(after) == drops(before));
    }
}

static void check_frame(run_t *r, const good_frame_t *fr, const good_lcm_collector_info_t *info)
{
    size_t i;
    unsigned k;
    const uint64_t resets = good_lcm_collector_counters(&g_col)->n_time_resets;
    FZ_CHECK(!r->emitted || fr->t_us > r->last_t || resets != r->resets); /* a time reset restarts the order */
    r->resets = resets;
    r->emitted = true;
    r->last_t = fr->t_us;
    FZ_CHECK(fr->n_boxes3d <= GOOD_MAX_BOXES_3D);
    FZ_CHECK(fr->n_points <= g_cfg.max_points);
    FZ_CHECK(fr->n_points == 0u || info->points_complete);
    for (i = 0; i < 4u * fr->n_points; i++) {
        FZ_CHECK(isfinite(fr->points[i]));
    }
    for (k = 0; k < GOOD_MAX_CAMERAS; k++) {
        FZ_CHECK(fr->cam[k].n_boxes <= GOOD_MAX_BOXES_2D);
        FZ_CHECK(!fr->cam[k].present || k < g_cfg.n_cameras);
    }
    FZ_CHECK((info->cameras_present >> g_cfg.n_cameras) == 0u);
    for (k = 0; k < g_cfg.n_cameras; k++) {
        r->cams_emitted += (info->cameras_present >> k) & 1u;
    }
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    fz_cursor_t c = {data, size};
    uint8_t hdr[4];
    int8_t off[2];
    int64_t rx = 0, t = 1000000, sweep = 0;
    run_t r = {0, false, 0, 0, 0, 0};
    good_frame_t fr;
    good_lcm_collector_info_t info;
    bool ready;
    unsigned k;

    (void)fz_take(&c, hdr, sizeof hdr);
    (void)fz_take(&c, off, sizeof off);
    good_lcm_collector_config_default(&g_cfg);
    g_cfg.n_cameras = (uint8_t)(hdr[0] % 3u);
    g_cfg.n_slots = (uint8_t)(1u + hdr[1] % GOOD_LCM_MAX_SLOTS);
    g_cfg.window_us = (int64_t)hdr[2] * 1000;
    g_cfg.timeout_us = 1000 + (int64_t)hdr[3] * 1000;
    g_cfg.cam_offset_us[0] = (int64_t)off[0] * 1000;
    g_cfg.cam_offset_us[1] = (int64_t)off[1] * 1000;
    g_cfg.max_points = MAX_POINTS;
    g_cfg.resync_us = (hdr[3] & 1u) ? 0 : 1000000 + (int64_t)hdr[2] * 10000;
    FZ_CHECK(good_lcm_collector_init(&g_col, &g_cfg, g_ws, good_lcm_collector_workspace_bytes(&g_cfg)) == GOOD_OK);

    while (c.left > 0u) {
        good_lcm_counters_t before = *good_lcm_collector_counters(&g_col);
        good_status_t st;
        uint8_t op, n;
        int16_t drx;
        int32_t dt;
        int8_t ds;
        size_t i;
        (void)fz_take(&c, &op, sizeof op);
        (void)fz_take(&c, &drx, sizeof drx);
        rx += (int64_t)drx * 1000;
        switch (op % 4u) {
        case 0:
            (void)fz_take(&c, &dt, sizeof dt);
            (void)fz_take(&c, &ds, sizeof ds);
            (void)fz_take(&c, &n, sizeof n);
            t += dt;
            sweep += ds;
            for (i = 0; i < n; i++) {
                fz_box3d(&c, &g_b3[i]);
            }
            st = good_lcm_collector_push_det3d(&g_col, t, sweep, g_b3, n, rx);
            check_push(st, &before);
            if (st != GOOD_ERR_RANGE) {
                r.accepted3d++;
            }
            break;
        case 1: {
            uint8_t cam;
            (void)fz_take(&c, &cam, sizeof cam);
            (void)fz_take(&c, &dt, sizeof dt);
            (void)fz_take(&c, &n, sizeof n);
            for (i = 0; i < n; i++) {
                fz_box2d(&c, &g_b2[i]);
            }
            st = good_lcm_collector_push_det2d(&g_col, (uint8_t)(cam % 4u), t + dt, g_b2, n, rx);
            check_push(st, &before);
            if (st != GOOD_ERR_RANGE) {
                r.accepted2d++;
            }
            break;
        }
        case 2: {
            uint32_t n_total;
            uint16_t chunk, n_chunks, np;
            (void)fz_take(&c, &dt, sizeof dt);
            (void)fz_take(&c, &ds, sizeof ds);
            (void)fz_take(&c, &n_total, sizeof n_total);
            (void)fz_take(&c, &chunk, sizeof chunk);
            (void)fz_take(&c, &n_chunks, sizeof n_chunks);
            (void)fz_take(&c, &np, sizeof np);
            np = (uint16_t)(np % (GOOD_LCM_CHUNK_POINTS + 8u)); /* a few over the chunk size too */
            for (i = 0; i < np && i < GOOD_LCM_CHUNK_POINTS; i++) {
                (void)fz_take(&c, &g_xyzi[4u * i], 4u * sizeof(float));
            }
            st = good_lcm_collector_push_points(&g_col, t + dt, sweep + ds, n_total, chunk, n_chunks, g_xyzi, np, rx);
            check_push(st, &before);
            break;
        }
        default:
            ready = false;
            if (op & 4u) {
                FZ_CHECK(good_lcm_collector_flush(&g_col, &fr, &info, &ready) == GOOD_OK);
            } else {
                FZ_CHECK(good_lcm_collector_pop(&g_col, rx, &fr, &info, &ready) == GOOD_OK);
            }
            if (ready) {
                check_frame(&r, &fr, &info);
            }
            break;
        }
    }
    for (k = 0; k < 2u * GOOD_LCM_MAX_SLOTS + 1u; k++) {
        ready = false;
        FZ_CHECK(good_lcm_collector_flush(&g_col, &fr, &info, &ready) == GOOD_OK);
        if (!ready) {
            break;
        }
        check_frame(&r, &fr, &info);
    }
    FZ_CHECK(!ready);
    {
        const good_lcm_counters_t *e = good_lcm_collector_counters(&g_col);
        FZ_CHECK(r.accepted3d == e->n_frames + e->drop_overflow);
        FZ_CHECK(r.accepted2d == r.cams_emitted + e->drop_unmatched_2d + e->drop_2d_in_evicted);
    }
    return 0;
}
