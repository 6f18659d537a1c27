/* SPDX-License-Identifier: MIT */
/* Core contracts: status strings, version, GOOD_ASSERT_OR_RETURN on NULL.
 * Linked against the UNIT_TESTING build of the core, where GOOD_ASSERT is
 * cmocka's mock_assert. */
#include "good_test.h"

#include <string.h>

#include "good/good.h"

static void test_core_status_str_names_every_code(void **state)
{
    static const good_status_t codes[] = {
        GOOD_OK, GOOD_NOTE_TRUNCATED, GOOD_NOTE_MAXEVAL, GOOD_ERR_INVAL, GOOD_ERR_RANGE,
        GOOD_ERR_CAPACITY, GOOD_ERR_WORKSPACE, GOOD_ERR_NUMERIC, GOOD_ERR_OPTIM,
        GOOD_ERR_STATE, GOOD_ERR_IO};
    size_t i, j;
    (void)state;
    for (i = 0; i < sizeof codes / sizeof codes[0]; i++) {
        const char *s = good_status_str(codes[i]);
        assert_non_null(s);
        assert_true(strncmp(s, "GOOD_", 5) == 0);
        assert_true(strcmp(s, "GOOD_UNKNOWN_STATUS") != 0);
        for (j = 0; j < i; j++) {
            assert_true(strcmp(s, good_status_str(codes[j])) != 0);
        }
    }
    assert_string_equal(good_status_str((good_status_t)42), "GOOD_UNKNOWN_STATUS");
}

static void test_core_version_macros_agree(void **state)
{
    (void)state;
    assert_int_equal(GOOD_VERSION_MAJOR, 0);
    assert_int_equal(GOOD_VERSION_MINOR, 1);
    assert_int_equal(GOOD_VERSION, (GOOD_VERSION_MAJOR << 16) | GOOD_VERSION_MINOR);
}

static void test_core_null_arguments_assert(void **state)
{
    good_box3d_t b = {{0, 0, 0}, {1, 1, 1}, 0, 1, 0};
    good_box2d_t r;
    float v, c[8][3], M[12] = {0};
    uint32_t fl;
    good_vec2_t poly[4];
    (void)state;
    expect_assert_failure(good_iou_bev(NULL, &b, &v));
    expect_assert_failure(good_iou_bev(&b, &b, NULL));
    expect_assert_failure(good_iou_3d(&b, NULL, &v));
    expect_assert_failure(good_giou_3d(&b, NULL, &v));
    expect_assert_failure(good_box3d_corners(NULL, c));
    expect_assert_failure(good_project_box3d(NULL, 0.1f, &b, 0, 0, &r, &fl));
    expect_assert_failure(good_project_box3d(M, 0.1f, &b, 0, 0, NULL, &fl));
    expect_assert_failure(good_iou_2d(NULL, &r, &v));
    /* vertex counts outside [3, GOOD_POLY_MAX_VERTS] are contract violations */
    expect_assert_failure(good_convex_intersection_area(poly, 2, poly, 4, &v));
    expect_assert_failure(good_convex_intersection_area(poly, 4, poly, GOOD_POLY_MAX_VERTS + 1, &v));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_core_status_str_names_every_code),
        cmocka_unit_test(test_core_version_macros_agree),
        cmocka_unit_test(test_core_null_arguments_assert),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
