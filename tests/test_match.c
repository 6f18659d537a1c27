/* SPDX-License-Identifier: MIT */
/* Matching: the paper's mutual model on hand-made cases, one-sided, gates, edges. */
#include <string.h>

#include "good_test.h"

#include "good/good_match.h"

static good_match_cand_t cand(float u, float v, int16_t cls)
{
    good_match_cand_t c;
    c.uv_px[0] = u;
    c.uv_px[1] = v;
    c.rect.u_min = u - 20.0f;
    c.rect.v_min = v - 20.0f;
    c.rect.u_max = u + 20.0f;
    c.rect.v_max = v + 20.0f;
    c.rect.score = 1.0f;
    c.rect.class_id = cls;
    c.class_id = cls;
    c.idx = 0;
    return c;
}

static good_box2d_t box(float u, float v, int16_t cls)
{
    good_box2d_t b = {u - 20.0f, v - 20.0f, u + 20.0f, v + 20.0f, 0.9f, cls};
    return b;
}

static good_match_config_t g_cfg;
static good_match_state_t g_st;

static int setup(void **state)
{
    (void)state;
    good_match_config_default(&g_cfg);
    g_cfg.gate_iou = 0.0f; /* the paper's model; the gate tests turn it on */
    return good_match_init(&g_st, &g_cfg) == GOOD_OK ? 0 : -1;
}

static void test_match_lone_pair_matches_at_any_distance(void **state)
{
    good_match_cand_t c = cand(100, 100, 0);
    good_box2d_t b = box(900, 300, 0);
    good_match_pair_t out[4];
    size_t n;
    (void)state;
    g_cfg.gate_iou = 0.0f; /* the paper's model, no physical gate */
    assert_int_equal(good_match_step(&g_st, &c, 1, &b, 1, out, 4, &n), GOOD_OK);
    assert_int_equal(n, 1);
    good_assert_near_d(out[0].conf, 1.0, 1e-6);
    /* each physical gate refuses it */
    g_cfg.gate_rel = 1.0f;
    assert_int_equal(good_match_step(&g_st, &c, 1, &b, 1, out, 4, &n), GOOD_OK);
    assert_int_equal(n, 0);
    g_cfg.gate_rel = 0.0f;
    g_cfg.gate_iou = 0.1f;
    assert_int_equal(good_match_step(&g_st, &c, 1, &b, 1, out, 4, &n), GOOD_OK);
    assert_int_equal(n, 0);
    g_cfg.gate_iou = 0.0f;
}

/* Two 3D and two 2D boxes, each 2D box near one 3D box: the mutual model
 * pairs them crosswise-correctly; the hand computation of conf follows. */
static void test_match_two_by_two_exact(void **state)
{
    good_match_cand_t c[2] = {cand(100, 100, 0), cand(300, 100, 0)};
    good_box2d_t b[2] = {box(104, 103, 0), box(300, 109, 0)};
    good_match_pair_t out[4];
    size_t n;
    /* d00 = 5, d01 = sqrt(200^2 + 9^2), d10 = sqrt(196^2 + 3^2), d11 = 9 */
    const double d00 = 5.0, d01 = sqrt(40081.0), d10 = sqrt(38425.0), d11 = 9.0;
    const double w00 = pow(d00, -0.5), w01 = pow(d01, -0.5), w10 = pow(d10, -0.5), w11 = pow(d11, -0.5);
    const double c00 = w00 / sqrt((w00 + w01) * (w00 + w10));
    const double c11 = w11 / sqrt((w10 + w11) * (w01 + w11));
    (void)state;
    c[1].idx = 1;
    assert_int_equal(good_match_step(&g_st, c, 2, b, 2, out, 4, &n), GOOD_OK);
    assert_int_equal(n, 2);
    assert_int_equal(out[0].cand, 0);
    assert_int_equal(out[0].box2d, 0);
    assert_int_equal(out[1].cand, 1);
    assert_int_equal(out[1].box2d, 1);
    good_assert_near_d(out[0].conf, c00, 1e-5);
    good_assert_near_d(out[1].conf, c11, 1e-5);
}

/* A gated pair takes no probability mass: the true pair still matches next to
 * a far 2D box of the same class that the gate removes. */
static void test_match_gate_removes_mass_before_normalising(void **state)
{
    good_match_cand_t c = cand(100, 100, 0);
    good_box2d_t b[3] = {box(104, 100, 0), box(400, 100, 0), box(700, 100, 0)};
    good_match_pair_t out[4];
    size_t n;
    (void)state;
    g_cfg.gate_iou = 0.1f;
    assert_int_equal(good_match_step(&g_st, &c, 1, b, 3, out, 4, &n), GOOD_OK);
    g_cfg.gate_iou = 0.0f;
    assert_int_equal(n, 1);
    assert_int_equal(out[0].box2d, 0);
    good_assert_near_d(out[0].conf, 1.0, 1e-6); /* the only candidate left */
}

static void test_match_class_gate_blocks_other_class(void **state)
{
    good_match_cand_t c = cand(100, 100, 0);
    good_box2d_t b = box(100, 100, 1);
    good_match_pair_t out[4];
    size_t n;
    (void)state;
    assert_int_equal(good_match_step(&g_st, &c, 1, &b, 1, out, 4, &n), GOOD_OK);
    assert_int_equal(n, 0);
}

/* Eq. 6 over every 2D box (the paper, norm_per_class = false) against the
 * per-class sums. One 2D car box b0; the car's 3D box c0 projects 16 px from
 * it, a pedestrian's 3D box c1 1 px from it (a pedestrian in front of the
 * car). Per class, c0-b0 is a lone pair: conf 1. The paper, a = 0.5:
 *   w00 = 16^-0.5 = 1/4, w10 = 1; row sums 1/4 and 1, column sum 5/4
 *   P_0(0) = 1, P_0(c0) = 1/5: sqrt(P P) = sqrt(1/5) = 0.4472 (c0-b0)
 *   P_1(0) = 1, P_0(c1) = 4/5: sqrt(P P) = sqrt(4/5) = 0.8944 (c1-b0, other class)
 *   conf(c0) = 1 - sqrt(1/5) = 0.5528 > conf(c0,b0): c0 stays unmatched;
 *   conf(c1) = 1 - sqrt(4/5) = 0.1056, conf(b0) = 1 - sqrt(1/5) - sqrt(4/5) = -0.3416
 * (the per-class conf(b0) would be 0, the old mixed variant's 1 - sqrt(1/5)).
 * conf(i), conf(j) are read from the state after the step (white box). */
static void test_match_paper_eq6_sums_over_every_class(void **state)
{
    good_match_cand_t c[2] = {cand(116, 100, 0), cand(101, 100, 1)};
    good_box2d_t b = box(100, 100, 0);
    good_match_pair_t out[4];
    size_t n;
    (void)state;
    c[1].idx = 1;
    assert_int_equal(good_match_step(&g_st, c, 2, &b, 1, out, 4, &n), GOOD_OK);
    assert_int_equal(n, 1);
    assert_int_equal(out[0].cand, 0);
    assert_int_equal(out[0].box2d, 0);
    good_assert_near_d(out[0].conf, 1.0, 1e-6);
    good_assert_near_d(g_st.row[0], 0.0, 1e-6); /* conf(c0) */
    good_assert_near_d(g_st.row[1], 1.0, 1e-6); /* conf(c1): no box of its class */
    good_assert_near_d(g_st.col[0], 0.0, 1e-6); /* conf(b0) */
    g_cfg.norm_per_class = false;
    assert_int_equal(good_match_step(&g_st, c, 2, &b, 1, out, 4, &n), GOOD_OK);
    g_cfg.norm_per_class = true;
    assert_int_equal(n, 0);
    good_assert_near_d(g_st.w[0], sqrt(0.2), 1e-6); /* conf(c0,b0) */
    good_assert_near_d(g_st.w[1], 0.0, 1e-6);       /* conf(c1,b0): class-gated */
    good_assert_near_d(g_st.row[0], 1.0 - sqrt(0.2), 1e-6);
    good_assert_near_d(g_st.row[1], 1.0 - sqrt(0.8), 1e-6);
    good_assert_near_d(g_st.col[0], 1.0 - sqrt(0.2) - sqrt(0.8), 1e-6);
}

static void test_match_coincident_centres_are_finite(void **state)
{
    good_match_cand_t c[2] = {cand(100, 100, 0), cand(100, 100, 0)};
    good_box2d_t b[2] = {box(100, 100, 0), box(500, 100, 0)};
    good_match_pair_t out[4];
    size_t n, k;
    (void)state;
    assert_int_equal(good_match_step(&g_st, c, 2, b, 2, out, 4, &n), GOOD_OK);
    for (k = 0; k < n; k++) {
        assert_true(isfinite(out[k].conf) && out[k].conf > 0.0f && out[k].conf <= 1.0f);
    }
    /* only one of the two identical 3D boxes can take the coincident 2D box */
    assert_true(n >= 1 && n <= 2);
    assert_true(n < 2 || out[0].box2d != out[1].box2d);
}

static void test_match_one_sided_shares_a_2d_box(void **state)
{
    good_match_cand_t c[2] = {cand(100, 100, 0), cand(120, 100, 0)};
    good_box2d_t b = box(110, 100, 0);
    good_match_pair_t out[4];
    size_t n;
    (void)state;
    /* mutual: one of them */
    assert_int_equal(good_match_step(&g_st, c, 2, &b, 1, out, 4, &n), GOOD_OK);
    assert_int_equal(n, 1);
    g_cfg.mode = GOOD_MATCH_ONE_SIDED;
    assert_int_equal(good_match_step(&g_st, c, 2, &b, 1, out, 4, &n), GOOD_OK);
    assert_int_equal(n, 2);
    assert_int_equal(out[0].box2d, 0);
    assert_int_equal(out[1].box2d, 0);
    g_cfg.mode = GOOD_MATCH_MUTUAL;
}

static void test_match_empty_sides_and_capacity(void **state)
{
    good_match_cand_t c = cand(100, 100, 0);
    good_box2d_t b = box(100, 100, 0);
    good_match_pair_t out[4];
    size_t n = 7;
    (void)state;
    assert_int_equal(good_match_step(&g_st, &c, 1, &b, 0, out, 4, &n), GOOD_OK);
    assert_int_equal(n, 0);
    assert_int_equal(good_match_step(&g_st, NULL, 0, &b, 1, out, 4, &n), GOOD_OK);
    assert_int_equal(n, 0);
    assert_int_equal(good_match_step(&g_st, &c, GOOD_MAX_BOXES_3D + 1, &b, 1, out, 4, &n), GOOD_ERR_CAPACITY);
    assert_int_equal(good_match_step(&g_st, &c, 1, &b, GOOD_MAX_BOXES_2D + 1, out, 4, &n), GOOD_ERR_CAPACITY);
}

static void test_match_bad_config_rejected(void **state)
{
    good_match_config_t cfg;
    good_match_state_t st;
    (void)state;
    good_match_config_default(&cfg);
    cfg.alpha = 0.0f;
    assert_int_equal(good_match_init(&st, &cfg), GOOD_ERR_INVAL);
    cfg.alpha = NAN;
    assert_int_equal(good_match_init(&st, &cfg), GOOD_ERR_INVAL);
    good_match_config_default(&cfg);
    cfg.mode = (good_match_mode_t)7;
    assert_int_equal(good_match_init(&st, &cfg), GOOD_ERR_INVAL);
}

/* Many boxes: each 2D box near its 3D box plus clutter; mutual matching finds
 * every true pair and never one 2D box twice, in both normalisations. */
static void test_match_many_pairs_one_to_one(void **state)
{
    static good_match_cand_t c[40];
    static good_box2d_t b[40];
    static good_match_pair_t out[40];
    good_rng_t r = {99u};
    size_t i, n, right = 0;
    int seen[40] = {0};
    (void)state;
    for (i = 0; i < 40; i++) {
        const float u = (float)(i * 30 + 20), v = (float)good_rng_uniform(&r, 100, 300);
        c[i] = cand(u, v, (int16_t)(i % 2));
        c[i].idx = (uint16_t)i;
        b[i] = box(u + (float)good_rng_uniform(&r, -4, 4), v + (float)good_rng_uniform(&r, -4, 4), (int16_t)(i % 2));
    }
    assert_int_equal(good_match_step(&g_st, c, 40, b, 40, out, 40, &n), GOOD_OK);
    for (i = 0; i < n; i++) {
        assert_int_equal(seen[out[i].box2d], 0);
        seen[out[i].box2d] = 1;
        right += out[i].cand == out[i].box2d;
    }
    print_message("40 pairs, 2 classes, per-class normalisation: %zu matched, %zu right\n", n, right);
    assert_int_equal(right, 40);
    /* the paper exactly (eq. 3-7 normalised over both classes) finds them all
     * too; only the earlier mixed variant (sums over both classes, conf(i)
     * over the same class) lost 38 of them */
    g_cfg.norm_per_class = false;
    assert_int_equal(good_match_step(&g_st, c, 40, b, 40, out, 40, &n), GOOD_OK);
    g_cfg.norm_per_class = true;
    memset(seen, 0, sizeof seen);
    right = 0;
    for (i = 0; i < n; i++) {
        assert_int_equal(seen[out[i].box2d], 0);
        seen[out[i].box2d] = 1;
        right += out[i].cand == out[i].box2d;
    }
    print_message("the same, the paper's normalisation over every box: %zu matched, %zu right\n", n, right);
    assert_int_equal(n, 40);
    assert_int_equal(right, 40);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_match_lone_pair_matches_at_any_distance),
        cmocka_unit_test(test_match_two_by_two_exact),
        cmocka_unit_test(test_match_gate_removes_mass_before_normalising),
        cmocka_unit_test(test_match_class_gate_blocks_other_class),
        cmocka_unit_test(test_match_paper_eq6_sums_over_every_class),
        cmocka_unit_test(test_match_coincident_centres_are_finite),
        cmocka_unit_test(test_match_one_sided_shares_a_2d_box),
        cmocka_unit_test(test_match_empty_sides_and_capacity),
        cmocka_unit_test(test_match_bad_config_rejected),
        cmocka_unit_test(test_match_many_pairs_one_to_one),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
