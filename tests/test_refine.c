/* SPDX-License-Identifier: MIT */
/* Refine: the objective, convergence on a synthetic case, no heap, bad input. */
#include "good_test.h"

#include <string.h>

#include "good/good_geometry.h"
#include "good/good_refine.h"
#include "heap_guard.h"

/* camera looking along LiDAR +x, 700 px focal length, 1240 x 380 image */
static const float k_M[12] = {620, -700, 0, 0, 190, 0, -700, 0, 1, 0, 0, 0};

static good_refine_config_t g_cfg;
static good_refine_state_t g_st;

static int setup(void **state)
{
    (void)state;
    good_refine_config_default(&g_cfg);
    return good_refine_init(&g_st, &g_cfg) == GOOD_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    good_refine_deinit(&g_st);
    return 0;
}

static void make_problem(const good_box3d_t *truth, const good_box3d_t *det, good_refine_problem_t *p)
{
    uint32_t fl;
    memset(p, 0, sizeof *p);
    p->det = *det;
    assert_int_equal(good_project_box3d(k_M, 0.1f, truth, 1240, 380, &p->box2d, &fl), GOOD_OK);
    assert_true(fl & GOOD_PROJ_IN_IMAGE);
    p->M_img_lidar = k_M;
    p->width_px = 1240;
    p->height_px = 380;
    p->z_ground = truth->center[2] - 0.5f * truth->size_m[2];
}

static void test_refine_cost_is_zero_at_a_consistent_box(void **state)
{
    const good_box3d_t t = {{15, 1, -0.95f}, {4.08f, 1.7f, 1.5f}, 0.2f, 1, GOOD_CLASS_CAR};
    good_refine_problem_t p;
    (void)state;
    make_problem(&t, &t, &p);
    /* 1 - IoU3D = 0, 1 - IoU2D = 0, ratio 4.08/1.7 = 2.4 = mu, on the ground */
    good_assert_near_d(good_refine_cost(&g_cfg, &p, &t), 0.0, 1e-5);
}

/* The shape prior's dead zone: w_ratio max(0, |l/w - mu| - ratio_tol); 0 is the paper's term. */
static void test_refine_ratio_dead_zone(void **state)
{
    const good_box3d_t t = {{15, 1, -0.95f}, {5.1f, 1.7f, 1.5f}, 0.2f, 1, GOOD_CLASS_CAR}; /* l/w 3.0 */
    good_refine_config_t c = g_cfg;
    good_refine_problem_t p;
    (void)state;
    make_problem(&t, &t, &p);
    /* only the prior is non-zero: 1.2 * |3.0 - 2.4| */
    good_assert_near_d(good_refine_cost(&c, &p, &t), 1.2 * 0.6, 1e-4);
    c.ratio_tol = 0.2f;
    good_assert_near_d(good_refine_cost(&c, &p, &t), 1.2 * 0.4, 1e-4);
    c.ratio_tol = 0.7f; /* within the dead zone: no pull */
    good_assert_near_d(good_refine_cost(&c, &p, &t), 0.0, 1e-6);
    c.ratio_tol = -0.1f;
    {
        good_refine_state_t st;
        assert_int_equal(good_refine_init(&st, &c), GOOD_ERR_INVAL);
        c.ratio_tol = INFINITY;
        assert_int_equal(good_refine_init(&st, &c), GOOD_ERR_INVAL);
    }
}

static void test_refine_moves_towards_the_2d_evidence(void **state)
{
    const good_box3d_t t = {{15, 1, -0.95f}, {4.08f, 1.7f, 1.5f}, 0.2f, 1, GOOD_CLASS_CAR};
    good_box3d_t d = t;
    good_refine_problem_t p;
    good_refine_result_t r;
    float iou_before, iou_after, i2_before, i2_after;
    good_box2d_t rb;
    uint32_t fl;
    good_status_t st;
    (void)state;
    d.center[1] += 0.4f; /* lateral error, visible in the image */
    d.center[2] += 0.2f; /* floating above the ground */
    make_problem(&t, &d, &p);
    st = good_refine_step(&g_st, &p, &r);
    assert_true(st == GOOD_OK || st == GOOD_NOTE_MAXEVAL);
    assert_true(r.cost_after < r.cost_before);
    assert_true(r.n_evals > 0 && r.n_evals <= g_cfg.maxeval);
    (void)good_iou_3d(&d, &t, &iou_before);
    (void)good_iou_3d(&r.box, &t, &iou_after);
    (void)good_project_box3d(k_M, 0.1f, &d, 1240, 380, &rb, &fl);
    (void)good_iou_2d(&rb, &p.box2d, &i2_before);
    (void)good_project_box3d(k_M, 0.1f, &r.box, 1240, 380, &rb, &fl);
    (void)good_iou_2d(&rb, &p.box2d, &i2_after);
    print_message("cost %.4f -> %.4f in %u evals; IoU3D with truth %.3f -> %.3f; IoU2D %.3f -> %.3f\n",
                  (double)r.cost_before, (double)r.cost_after, r.n_evals, (double)iou_before,
                  (double)iou_after, (double)i2_before, (double)i2_after);
    assert_true(i2_after > i2_before);
    assert_true(fabsf(r.box.center[2] - 0.5f * r.box.size_m[2] - p.z_ground) <
                fabsf(d.center[2] - 0.5f * d.size_m[2] - p.z_ground));
    assert_true(r.box.score == d.score && r.box.class_id == d.class_id);
}

static void test_refine_zero_heap_over_many_boxes(void **state)
{
    good_rng_t rng = {4242u};
    good_heap_counts_t c;
    int i, improved = 0;
    (void)state;
    good_heap_guard_begin();
    for (i = 0; i < 300; i++) {
        good_box3d_t t = {{(float)good_rng_uniform(&rng, 6, 40), (float)good_rng_uniform(&rng, -4, 4), -0.95f},
                          {4.0f, 1.7f, 1.5f}, (float)good_rng_uniform(&rng, -3, 3), 1, GOOD_CLASS_CAR};
        good_box3d_t d = t;
        good_refine_problem_t p;
        good_refine_result_t r;
        d.center[0] += (float)good_rng_uniform(&rng, -0.5, 0.5);
        d.center[1] += (float)good_rng_uniform(&rng, -0.5, 0.5);
        d.yaw += (float)good_rng_uniform(&rng, -0.2, 0.2);
        make_problem(&t, &d, &p);
        if (good_refine_step(&g_st, &p, &r) >= 0 && r.cost_after < r.cost_before) {
            improved++;
        }
    }
    c = good_heap_guard_end();
    print_message("300 refinements: %zu heap calls, %d improved, arena peak %zu bytes of %zu\n",
                  good_heap_calls(&c), improved, g_st.arena_peak, sizeof g_st.arena_buf);
    assert_int_equal(good_heap_calls(&c), 0);
    assert_true(improved > 250);
}

static void test_refine_bad_input_and_config(void **state)
{
    good_box3d_t t = {{15, 1, -0.95f}, {4, 1.7f, 1.5f}, 0.2f, 1, GOOD_CLASS_CAR};
    good_refine_problem_t p;
    good_refine_result_t r;
    good_refine_config_t cfg;
    good_refine_state_t st;
    float M[12];
    (void)state;
    make_problem(&t, &t, &p);
    p.det.size_m[1] = -1.0f;
    assert_int_equal(good_refine_step(&g_st, &p, &r), GOOD_ERR_RANGE);
    assert_true(r.box.size_m[1] == -1.0f); /* the detection is handed back untouched */
    make_problem(&t, &t, &p);
    p.box2d.u_max = p.box2d.u_min - 1.0f; /* inverted */
    assert_int_equal(good_refine_step(&g_st, &p, &r), GOOD_ERR_RANGE);
    make_problem(&t, &t, &p);
    memcpy(M, k_M, sizeof M);
    M[3] = NAN;
    p.M_img_lidar = M;
    assert_int_equal(good_refine_step(&g_st, &p, &r), GOOD_ERR_RANGE);
    make_problem(&t, &t, &p);
    p.z_ground = INFINITY;
    assert_int_equal(good_refine_step(&g_st, &p, &r), GOOD_ERR_RANGE);
    good_refine_config_default(&cfg);
    cfg.var_mask = GOOD_REFINE_VAR_X; /* BOBYQA needs at least 2 variables */
    assert_int_equal(good_refine_init(&st, &cfg), GOOD_ERR_INVAL);
    good_refine_config_default(&cfg);
    cfg.maxeval = 3;
    assert_int_equal(good_refine_init(&st, &cfg), GOOD_ERR_INVAL);
    good_refine_config_default(&cfg);
    cfg.bound_size_rel = 0.0f;
    assert_int_equal(good_refine_init(&st, &cfg), GOOD_ERR_INVAL);
}

static void test_refine_subset_of_variables(void **state)
{
    const good_box3d_t t = {{15, 1, -0.95f}, {4.08f, 1.7f, 1.5f}, 0.2f, 1, GOOD_CLASS_CAR};
    good_box3d_t d = t;
    good_refine_config_t cfg;
    good_refine_state_t st;
    good_refine_problem_t p;
    good_refine_result_t r;
    (void)state;
    good_refine_config_default(&cfg);
    cfg.var_mask = GOOD_REFINE_VAR_X | GOOD_REFINE_VAR_Y | GOOD_REFINE_VAR_YAW;
    assert_int_equal(good_refine_init(&st, &cfg), GOOD_OK);
    d.center[1] += 0.4f;
    d.size_m[2] = 1.7f;
    make_problem(&t, &d, &p);
    assert_true(good_refine_step(&st, &p, &r) >= 0);
    /* sizes and z are not variables: unchanged */
    assert_true(r.box.size_m[0] == d.size_m[0] && r.box.size_m[2] == d.size_m[2] && r.box.center[2] == d.center[2]);
    assert_true(r.cost_after <= r.cost_before);
    good_refine_deinit(&st);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refine_cost_is_zero_at_a_consistent_box),
        cmocka_unit_test(test_refine_ratio_dead_zone),
        cmocka_unit_test(test_refine_moves_towards_the_2d_evidence),
        cmocka_unit_test(test_refine_zero_heap_over_many_boxes),
        cmocka_unit_test(test_refine_bad_input_and_config),
        cmocka_unit_test(test_refine_subset_of_variables),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
