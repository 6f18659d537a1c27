/* SPDX-License-Identifier: MIT */
/* A user config header overrides the capacities (built with -DGOOD_USER_CONFIG=user_cfg.h,
 * together with its own copy of the core and match stage). */
#include "good_test.h"

#include <string.h>

#include "good/good.h"

static void test_user_config_overrides_capacities(void **state)
{
    good_match_config_t cfg;
    static good_match_state_t st;
    good_match_cand_t c[GOOD_MAX_BOXES_3D + 1];
    good_box2d_t b[1] = {{0, 0, 10, 10, 1, 0}};
    good_match_pair_t out[GOOD_MAX_BOXES_3D + 1];
    size_t n;
    (void)state;
    assert_int_equal(GOOD_MAX_CAMERAS, 2);
    assert_int_equal(GOOD_MAX_BOXES_3D, 16);
    assert_int_equal(GOOD_MAX_BOXES_2D, 8);
    assert_int_equal(GOOD_MAX_TRACKS, 128); /* not overridden: the default */
    assert_int_equal(sizeof(st.w), sizeof(float) * 16 * 8);
    good_match_config_default(&cfg);
    assert_int_equal(good_match_init(&st, &cfg), GOOD_OK);
    /* the stage enforces the user's capacity */
    memset(c, 0, sizeof c);
    assert_int_equal(good_match_step(&st, c, 17, b, 1, out, 17, &n), GOOD_ERR_CAPACITY);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_user_config_overrides_capacities),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
