/* SPDX-License-Identifier: MIT */
/*
 * libFuzzer harness: one LCM payload through decode + validation.
 * [selector u8][payload]: the selector picks the channel given to
 * good_lcm_io_ingest (det3d, det2d, points, calib, an unknown one, the pose), or one of
 * the subscriber-side decoders (good_lcm_decode_objects, _diag_counts).
 * Findings: a crash or sanitizer report, and any broken invariant:
 *   - ingest counts the payload once (rx_messages + 1);
 *   - a rejected payload is in exactly one drop counter, an accepted one in none;
 *   - an accepted det3d / points message gives a frame (flush) within the capacities,
 *     whose points are all finite;
 *   - a decoded objects_t re-encodes and decodes to the same objects;
 *   - a pose payload is counted once in the pose counters (accepted, or in one drop counter), never in the
 *     collector's, and an accepted pose gives a finite pose at its own time.
 */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_check.h"
#include "good/good_lcm.h"

#define MAX_POINTS 8192u

static good_lcm_collector_config_t g_ccfg;
static good_lcm_collector_t g_col;
static good_lcm_io_t g_io;
static float g_pts[GOOD_LCM_COLLECTOR_WORKSPACE_BYTES(2, MAX_POINTS) / sizeof(float)];
static good_lcm_objects_t g_objs, g_objs2;
static union {
    int64_t a;
    unsigned char b[GOOD_LCM_SCRATCH_BYTES];
} g_scratch;
static bool g_ready;

static uint64_t drops(const good_lcm_counters_t *k)
{
    return k->drop_invalid + k->drop_unknown_channel + k->drop_late + k->drop_duplicate;
}

static void setup(void)
{
    good_lcm_io_config_t iocfg;
    good_lcm_collector_config_default(&g_ccfg);
    g_ccfg.n_cameras = 2;
    g_ccfg.max_points = MAX_POINTS;
    FZ_CHECK(good_lcm_collector_init(&g_col, &g_ccfg, g_pts, sizeof g_pts) == GOOD_OK);
    good_lcm_io_config_default(&iocfg);
    FZ_CHECK(good_lcm_io_init(&g_io, &iocfg, &g_col) == GOOD_OK);
    g_ready = true;
}

static void check_objects_roundtrip(const unsigned char *p, size_t n)
{
    const void *enc;
    size_t len = 0, i;
    good_status_t st = good_lcm_decode_objects(p, n, g_scratch.b, &g_objs);
    if (st != GOOD_OK && st != GOOD_NOTE_TRUNCATED) {
        FZ_CHECK(st == GOOD_ERR_RANGE);
        return;
    }
    FZ_CHECK(g_objs.n <= GOOD_LCM_WIRE_OBJECTS);
    FZ_CHECK(good_lcm_io_encode_objects(&g_io, g_objs.t_us, g_objs.sweep_id, g_objs.cameras_present, g_objs.obj,
                                        g_objs.n, &enc, &len) == GOOD_OK);
    FZ_CHECK(good_lcm_decode_objects(enc, len, g_scratch.b, &g_objs2) == GOOD_OK);
    FZ_CHECK(g_objs2.n == g_objs.n && g_objs2.t_us == g_objs.t_us && g_objs2.sweep_id == g_objs.sweep_id);
    for (i = 0; i < g_objs.n; i++) {
        /* bit-exact (NaN payloads included): compare the bytes of the box */
        FZ_CHECK(memcmp(&g_objs.obj[i].box.center, &g_objs2.obj[i].box.center, sizeof g_objs.obj[i].box.center) ==
                 0);
        FZ_CHECK(g_objs.obj[i].track_id == g_objs2.obj[i].track_id);
    }
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    static const char *const ch[] = {GOOD_LCM_CH_DET3D, GOOD_LCM_CH_DET2D, GOOD_LCM_CH_POINTS, GOOD_LCM_CH_CALIB,
                                     "GOOD_UNKNOWN"};
    good_lcm_counters_t before;
    const good_lcm_counters_t *after;
    good_status_t st;
    unsigned sel;
    if (!g_ready) {
        setup();
    }
    if (size < 1u) {
        return 0;
    }
    sel = data[0] % 8u;
    if (sel == 7u) {
        const good_lcm_pose_counters_t *pc = good_lcm_poses_counters(good_lcm_io_poses(&g_io));
        const good_lcm_pose_counters_t pb = *pc;
        const good_lcm_counters_t cb = *good_lcm_collector_counters(&g_col);
        good_pose3_t T;
        int k;
        st = good_lcm_io_ingest(&g_io, GOOD_LCM_CH_POSE, data + 1, size - 1u, 1000);
        FZ_CHECK(pc->n_rx == pb.n_rx + 1u);
        FZ_CHECK(good_lcm_collector_counters(&g_col)->rx_messages == cb.rx_messages);
        if (st == GOOD_OK) {
            FZ_CHECK(pc->drop_invalid == pb.drop_invalid && pc->drop_late == pb.drop_late);
        } else {
            FZ_CHECK(st == GOOD_ERR_RANGE);
            FZ_CHECK(pc->drop_invalid + pc->drop_late == pb.drop_invalid + pb.drop_late + 1u);
        }
        if (st == GOOD_OK && size - 1u >= 16u) {
            int64_t t = 0; /* the pose's own time: the big-endian int64 after the 8-byte fingerprint */
            for (k = 0; k < 8; k++) {
                t = (int64_t)(((uint64_t)t << 8) | data[1 + 8 + k]);
            }
            FZ_CHECK(good_lcm_poses_at(good_lcm_io_poses(&g_io), t, &T) == GOOD_OK);
            for (k = 0; k < 9; k++) {
                FZ_CHECK(isfinite(T.R[k]));
            }
            FZ_CHECK(isfinite(T.t[0]) && isfinite(T.t[1]) && isfinite(T.t[2]));
        }
        return 0;
    }
    if (sel == 5u) {
        check_objects_roundtrip(data + 1, size - 1u);
        return 0;
    }
    if (sel == 6u) {
        int64_t sweep = 0, dinv = 0, nto = 0;
        int32_t nout = 0;
        st = good_lcm_decode_diag_counts(data + 1, size - 1u, g_scratch.b, &sweep, &nout, &dinv, &nto);
        FZ_CHECK(st == GOOD_OK || st == GOOD_ERR_RANGE);
        return 0;
    }
    good_lcm_collector_reset(&g_col);
    before = *good_lcm_collector_counters(&g_col);
    st = good_lcm_io_ingest(&g_io, ch[sel], data + 1, size - 1u, 1000);
    after = good_lcm_collector_counters(&g_col);
    FZ_CHECK(after->rx_messages == before.rx_messages + 1u);
    if (st == GOOD_ERR_RANGE) {
        FZ_CHECK(drops(after) == drops(&before) + 1u);
    } else {
        FZ_CHECK(st == GOOD_OK || st == GOOD_NOTE_TRUNCATED);
        FZ_CHECK(drops(after) == drops(&before));
    }
    if (st != GOOD_ERR_RANGE && (sel == 0u || sel == 2u)) {
        good_frame_t fr;
        good_lcm_collector_info_t info;
        bool ready = false;
        size_t i;
        FZ_CHECK(good_lcm_collector_flush(&g_col, &fr, &info, &ready) == GOOD_OK);
        FZ_CHECK(ready == (sel == 0u)); /* points alone are not a frame */
        if (ready) {
            FZ_CHECK(fr.n_boxes3d <= GOOD_MAX_BOXES_3D && fr.n_points <= MAX_POINTS);
            for (i = 0; i < 4u * fr.n_points; i++) {
                FZ_CHECK(isfinite(fr.points[i]));
            }
        }
    }
    return 0;
}
