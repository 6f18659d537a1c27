/* SPDX-License-Identifier: MIT */
/*
 * Zero heap calls over a whole real sequence: KITTI tracking 0001 (447
 * frames, PointRCNN + RRC) through good_fuser_step with every stage on,
 * counted by the heap guard (NLopt included). Loading the files uses the
 * heap (tools code, before the guard starts). Runs on host and under qemu.
 *
 *   test_kitti_nomalloc DATA_DIR   (DATA_DIR = ../shared/data)
 * Exit 77 (skipped) when DATA_DIR is absent, unless GOOD_NO_SKIP is set (.ci/run sets it): then it fails.
 */
#include "good_test.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "good/good_fuser.h"
#include "heap_guard.h"
#include "kitti_io.h"

static char g_root[4096];

static void test_kitti_nomalloc_whole_sequence_zero_heap(void **state)
{
    static good_fuser_t fuser;
    static good_fuser_config_t cfg;
    static good_object_t out[GOOD_MAX_OBJECTS];
    kitti_seq_t seq;
    good_heap_counts_t c;
    unsigned long refined = 0, evals = 0, objects = 0;
    int f;
    (void)state;
    assert_int_equal(kitti_seq_load(g_root, "0001", "pointrcnn", "rrc", &seq), 0);
    good_fuser_config_default(&cfg);
    assert_int_equal(good_fuser_init(&fuser, &cfg, &seq.good_calib), GOOD_OK);
    good_heap_guard_begin();
    for (f = 0; f < seq.n_frames; f++) {
        good_frame_t fr;
        good_fuser_stats_t st;
        size_t n;
        memset(&fr, 0, sizeof fr);
        fr.t_us = (int64_t)f * 100000;
        fr.boxes3d = seq.b3 + seq.off3[f];
        fr.n_boxes3d = seq.off3[f + 1] - seq.off3[f];
        fr.cam[0].boxes = seq.b2 + seq.off2[f];
        fr.cam[0].n_boxes = seq.off2[f + 1] - seq.off2[f];
        fr.cam[0].present = true;
        assert_true(good_fuser_step(&fuser, &fr, out, GOOD_MAX_OBJECTS, &n, &st) >= 0);
        refined += st.n_refined;
        evals += st.refine_evals;
        objects += n;
    }
    c = good_heap_guard_end();
    print_message("sequence 0001: %d frames, %lu objects, %lu refined boxes, %lu BOBYQA evaluations: "
                  "%zu heap calls\n", seq.n_frames, objects, refined, evals, good_heap_calls(&c));
    assert_int_equal(good_heap_calls(&c), 0);
    assert_true(refined > 1000u && evals > 10000u); /* the optimiser really ran */
    good_fuser_deinit(&fuser);
    kitti_seq_free(&seq);
}

int main(int argc, char **argv)
{
    struct stat sb;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kitti_nomalloc_whole_sequence_zero_heap),
    };
    snprintf(g_root, sizeof g_root, "%s/kitti_tracking", argc > 1 ? argv[1] : "../shared/data");
    if (stat(g_root, &sb) != 0) {
        if (getenv("GOOD_NO_SKIP") != NULL) {
            fprintf(stderr, "test_kitti_nomalloc: %s is missing, and GOOD_NO_SKIP is set (CI must have it)\n", g_root);
            return 1;
        }
        printf("SKIPPED: %s not found (the real-data tests need ../shared/data beside the clone)\n", g_root);
        return 77;
    }
    return cmocka_run_group_tests(tests, NULL, NULL);
}
