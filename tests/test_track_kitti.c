/* SPDX-License-Identifier: MIT */
/*
 * The tracker over a whole real sequence: KITTI tracking 0001 (447 frames), every PointRCNN box of every
 * class as an object (raw scores squashed to [0, 1]), zero heap calls counted by the heap guard, every
 * input accounted for, ids that stay with one class and appear once per frame. Runs on host and under qemu.
 *
 *   test_track_kitti DATA_DIR   (DATA_DIR = ../shared/data)
 * Exit 77 (skipped) when DATA_DIR is absent, unless GOOD_NO_SKIP is set (.ci/run sets it): then it fails.
 */
#include "good_test.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "good/good_track.h"
#include "heap_guard.h"
#include "kitti_io.h"

static char g_root[4096];

#define MAX_IDS 100000
static int16_t g_id_class[MAX_IDS];
static int g_id_frame[MAX_IDS];

static void test_track_kitti_whole_sequence_zero_heap(void **state)
{
    static good_track_config_t cfg;
    static good_track_state_t st;
    static good_object_t in[GOOD_MAX_BOXES_3D], out[GOOD_TRACK_MAX_DETS + GOOD_MAX_TRACKS];
    kitti_seq_t seq;
    good_heap_counts_t c;
    unsigned long n_in = 0, n_acc = 0, n_id = 0, max_id = 0;
    int f;
    (void)state;
    assert_int_equal(kitti_seq_load(g_root, "0001", "pointrcnn", "rrc", &seq), 0);
    good_track_config_default(&cfg);
    assert_int_equal(good_track_init(&st, &cfg), GOOD_OK);
    memset(g_id_class, -1, sizeof g_id_class);
    for (f = 0; f < MAX_IDS; f++) g_id_frame[f] = -1;
    good_heap_guard_begin();
    for (f = 0; f < seq.n_frames; f++) {
        const size_t n = seq.off3[f + 1] - seq.off3[f];
        good_track_stats_t s;
        size_t k, no;
        for (k = 0; k < n && k < GOOD_MAX_BOXES_3D; k++) {
            memset(&in[k], 0, sizeof in[k]);
            in[k].box = seq.b3[seq.off3[f] + k];
            in[k].box.score = 1.0f / (1.0f + expf(-in[k].box.score)); /* raw PointRCNN score -> (0, 1) */
            in[k].camera = -1;
            in[k].idx_3d = (int16_t)k;
            in[k].idx_2d = -1;
        }
        assert_true(good_track_step(&st, (int64_t)f * 100000, in, k, NULL, out, sizeof out / sizeof out[0], &no,
                                    &s) >= 0);
        n_in += s.n_in;
        n_acc += s.drop_invalid + s.drop_class + s.drop_capacity + s.drop_output + s.n_out_confirmed +
                 s.n_out_tentative + s.n_out_untracked;
        assert_int_equal(no, s.n_out_confirmed + s.n_out_tentative + s.n_out_untracked + s.n_out_coast);
        for (k = 0; k < no; k++) {
            const uint32_t id = out[k].track_id;
            if (id == 0) continue;
            assert_true(id < MAX_IDS);
            n_id++;
            if (id > max_id) max_id = id;
            if (g_id_class[id] < 0) g_id_class[id] = out[k].box.class_id;
            assert_int_equal(g_id_class[id], out[k].box.class_id); /* one class per id */
            assert_true(g_id_frame[id] != f);                      /* once per frame */
            g_id_frame[id] = f;
        }
    }
    c = good_heap_guard_end();
    print_message("sequence 0001: %d frames, %lu objects in, %lu out with a track id, %lu ids: %zu heap calls\n",
                  seq.n_frames, n_in, n_id, max_id, good_heap_calls(&c));
    assert_int_equal(good_heap_calls(&c), 0);
    assert_int_equal(n_in, n_acc);
    assert_true(n_in > 5000u && n_id > n_in / 3); /* the tracker really tracked */
    kitti_seq_free(&seq);
}

int main(int argc, char **argv)
{
    struct stat sb;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_track_kitti_whole_sequence_zero_heap),
    };
    snprintf(g_root, sizeof g_root, "%s/kitti_tracking", argc > 1 ? argv[1] : "../shared/data");
    if (stat(g_root, &sb) != 0) {
        if (getenv("GOOD_NO_SKIP") != NULL) {
            fprintf(stderr, "test_track_kitti: %s is missing, and GOOD_NO_SKIP is set (CI must have it)\n", g_root);
            return 1;
        }
        printf("SKIPPED: %s not found (the real-data tests need ../shared/data beside the clone)\n", g_root);
        return 77;
    }
    return cmocka_run_group_tests(tests, NULL, NULL);
}
