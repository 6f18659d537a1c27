/* SPDX-License-Identifier: MIT */
/* The earlier names still compile and mean the same thing: good_pipeline.h (good_fuse_stats_t,
 * good_fuse_stats_consistent) and good_lcm.h's good_collector_* / GOOD_COLLECTOR_* (docs/DESIGN.md, "Names"). */
#include "good/good_pipeline.h" /* the old header, on purpose */
#include "good/good_lcm.h"
#include "good_test.h"

#include <stdlib.h>
#include <string.h>

static void test_compat_fuser_names(void **state)
{
    good_fuse_stats_t old_stats;
    struct good_fuse_stats *tagged = &old_stats;
    (void)state;
    memset(&old_stats, 0, sizeof old_stats);
    assert_int_equal(sizeof(good_fuse_stats_t), sizeof(good_fuser_stats_t));
    assert_true(good_fuse_stats_consistent(tagged)); /* all zero: every identity holds */
    old_stats.n_in_3d = 1;                            /* one box nobody accounts for */
    assert_false(good_fuse_stats_consistent(&old_stats));
}

static void test_compat_collector_names(void **state)
{
    static good_collector_t col;
    static good_collector_config_t cfg;
    void *ws;
    size_t bytes;
    (void)state;
    good_collector_config_default(&cfg);
    bytes = good_collector_workspace_bytes(&cfg);
    assert_int_equal(bytes, good_lcm_collector_workspace_bytes(&cfg));
    ws = malloc(bytes); /* init-time storage of the test, not the hot path */
    assert_non_null(ws);
    assert_int_equal(good_collector_init(&col, &cfg, ws, bytes), GOOD_OK);
    good_collector_reset(&col);
    assert_int_equal(good_lcm_collector_counters(&col)->n_time_resets, 0);
    free(ws);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_compat_fuser_names),
        cmocka_unit_test(test_compat_collector_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
