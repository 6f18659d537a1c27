/* SPDX-License-Identifier: MIT */
/* nuScenes adapters (tools/common/nusc_io.c, json_min.c): global <-> LiDAR round trip, the corner
 * projection against a hand-computed case, behind / outside / near-plane cases, the class map, the ground
 * plane, and the JSON reader's errors. */
#include "good_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "good/good.h"
#include "good/good_fuser.h"
#include "json_min.h"
#include "nusc_io.h"

static void mat_rz_t(double M[16], double yaw, double pitch, double tx, double ty, double tz)
{
    /* M = Rz(yaw) Ry(pitch), translation t */
    const double cz = cos(yaw), sz = sin(yaw), cy = cos(pitch), sy = sin(pitch);
    const double R[9] = {cz * cy, -sz, cz * sy, sz * cy, cz, sz * sy, -sy, 0.0, cy};
    int i, j;
    memset(M, 0, 16 * sizeof M[0]);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) M[4 * i + j] = R[3 * i + j];
    }
    M[3] = tx;
    M[7] = ty;
    M[11] = tz;
    M[15] = 1.0;
}

/* a sample with the dev pack's first LIDAR_TOP extrinsic (about -90 deg about z, 2.6 deg tilt) */
static void real_sample(nusc_sample_t *s)
{
    static const double l2e[16] = {-0.0005427950039371687, 0.998930699141145, 0.04622946773398128, 0.985793,
                                   -0.9999954923496243, -0.0004056931666276409, -0.002975011510460049, 0.0,
                                   -0.0029530753489403067, -0.04623087416908821, 0.9989264165190274, 1.84019,
                                   0, 0, 0, 1};
    memset(s, 0, sizeof *s);
    memcpy(s->lidar2ego, l2e, sizeof l2e);
    mat_rz_t(s->ego2global, 0.5, 0.017, 600.12, 1647.49, 0.0);
}

static void yaw_quat(double yaw, double q[4])
{
    q[0] = cos(0.5 * yaw);
    q[1] = 0.0;
    q[2] = 0.0;
    q[3] = sin(0.5 * yaw);
}

static void test_nusc_io_round_trip_global_lidar_global(void **state)
{
    nusc_sample_t s;
    double Tlg[16], Tgl[16], I[16];
    int k, i;
    (void)state;
    real_sample(&s);
    nusc_T_lidar_global(&s, Tlg);
    nusc_T_global_lidar(&s, Tgl);
    nusc_mat4_mul(Tgl, Tlg, I);
    for (i = 0; i < 16; i++) good_assert_near_d(I[i], (i % 5 == 0) ? 1.0 : 0.0, 1e-12);
    for (k = 0; k < 24; k++) {
        const double yaw = -3.1 + 0.26 * k;
        nusc_box_t b = {{610.0 + k, 1640.0 - 2.0 * k, 0.8}, {1.9, 4.6, 1.7}, {0}, {0}, 0.7, 0};
        good_box3d_t l;
        double t[3], wlh[3], q[4], d;
        yaw_quat(yaw, b.q);
        nusc_box_to_frame(&b, Tlg, &l);
        assert_true(l.yaw >= -(float)GOOD_PI_D && l.yaw < (float)GOOD_PI_D);
        assert_true(l.size_m[0] == 4.6f && l.size_m[1] == 1.9f && l.size_m[2] == 1.7f); /* wlh -> l w h */
        nusc_box_from_frame(&l, Tgl, t, wlh, q);
        for (i = 0; i < 3; i++) good_assert_near_d(t[i], b.t[i], 2e-4); /* float in the LiDAR frame */
        for (i = 0; i < 3; i++) good_assert_near_d(wlh[i], b.wlh[i], 1e-6);
        d = nusc_quat_yaw(q) - yaw;
        d = atan2(sin(d), cos(d));
        /* the global heading survives the 2.6 deg tilted LiDAR (float yaw in the LiDAR frame) */
        assert_true(fabs(d) < 1e-6);
        good_assert_near_d(q[1], 0.0, 0.0);
        good_assert_near_d(q[2], 0.0, 0.0);
    }
    { /* an untilted chain: the yaw back to float precision */
        nusc_box_t b = {{5.0, -3.0, 1.0}, {2.0, 4.0, 1.5}, {0}, {0}, 0.5, 0};
        good_box3d_t l;
        double t[3], wlh[3], q[4];
        mat_rz_t(s.lidar2ego, -GOOD_PI_D / 2, 0.0, 0.9, 0.0, 1.8);
        mat_rz_t(s.ego2global, 1.0, 0.0, 100.0, 200.0, 0.0);
        nusc_T_lidar_global(&s, Tlg);
        nusc_T_global_lidar(&s, Tgl);
        yaw_quat(0.3, b.q);
        nusc_box_to_frame(&b, Tlg, &l);
        /* global yaw 0.3, ego yaw -1.0 of it, the LiDAR turned by -pi/2 in the ego: 0.3 - 1.0 + pi/2 */
        good_assert_near_d((double)l.yaw, 0.3 - 1.0 + GOOD_PI_D / 2, 1e-6);
        nusc_box_from_frame(&l, Tgl, t, wlh, q);
        good_assert_near_d(nusc_quat_yaw(q), 0.3, 1e-6);
    }
}

static void test_nusc_io_velocity_rotates_to_global(void **state)
{
    double T[16], v[2];
    const float vl[3] = {1.0f, 0.0f, 0.0f};
    (void)state;
    mat_rz_t(T, GOOD_PI_D / 2, 0.0, 600.0, 1600.0, 0.0);
    nusc_vel_to_global(vl, T, v);
    good_assert_near_d(v[0], 0.0, 1e-12); /* the translation does not move a velocity */
    good_assert_near_d(v[1], 1.0, 1e-12);
}

/* camera looking along ego +x at the ego origin, K f = 1000, c = (800, 450), 1600 x 900 */
static void hand_camera(nusc_sample_t *s)
{
    static const double c2e[16] = {0, 0, 1, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 1};
    static const double K[9] = {1000, 0, 800, 0, 1000, 450, 0, 0, 1};
    memset(s, 0, sizeof *s);
    mat_rz_t(s->ego2global, 0.0, 0.0, 0.0, 0.0, 0.0);
    mat_rz_t(s->lidar2ego, 0.0, 0.0, 0.0, 0.0, 1.8);
    memcpy(s->cam[0].cam2ego, c2e, sizeof c2e);
    memcpy(s->cam[0].K, K, sizeof K);
    memcpy(s->cam[0].ego2global, s->ego2global, sizeof s->ego2global);
    s->cam[0].width_px = 1600;
    s->cam[0].height_px = 900;
}

static void test_nusc_io_corners_devkit_order(void **state)
{
    nusc_box_t b = {{10.0, 0.0, 0.0}, {2.0, 4.0, 2.0}, {1, 0, 0, 0}, {0}, 1.0, 0};
    double c[8][3];
    (void)state;
    nusc_box_corners(&b, c);
    /* Box.corners(): x = l/2 (1 1 1 1 -1 -1 -1 -1), y = w/2 (1 -1 -1 1 1 -1 -1 1), z = h/2 (1 1 -1 -1 1 1 -1 -1) */
    good_assert_near_d(c[0][0], 12.0, 1e-12);
    good_assert_near_d(c[0][1], 1.0, 1e-12);
    good_assert_near_d(c[0][2], 1.0, 1e-12);
    good_assert_near_d(c[2][1], -1.0, 1e-12);
    good_assert_near_d(c[2][2], -1.0, 1e-12);
    good_assert_near_d(c[6][0], 8.0, 1e-12);
    yaw_quat(GOOD_PI_D / 2, b.q); /* heading +y: the length axis along global y */
    nusc_box_corners(&b, c);
    good_assert_near_d(c[0][0], 10.0 - 1.0, 1e-12);
    good_assert_near_d(c[0][1], 2.0, 1e-12);
}

static void test_nusc_io_projection_hand_computed(void **state)
{
    nusc_sample_t s;
    double uv[4];
    good_camera_t cam;
    /* 4 m long, 2 wide, 2 high, centre 10 m ahead: the near face (x = 8) spans u 800 -+ 1000 * 1 / 8 */
    nusc_box_t b = {{10.0, 0.0, 0.0}, {2.0, 4.0, 2.0}, {1, 0, 0, 0}, {0}, 0.9, 1};
    (void)state;
    hand_camera(&s);
    assert_int_equal(nusc_project_box(&s, 0, &b, 0.1, uv), NUSC_PROJ_OK);
    good_assert_near_d(uv[0], 675.0, 1e-9);
    good_assert_near_d(uv[1], 325.0, 1e-9);
    good_assert_near_d(uv[2], 925.0, 1e-9);
    good_assert_near_d(uv[3], 575.0, 1e-9);
    /* the library's camera of the same chain puts the centre on the principal point */
    nusc_camera(&s, 0, &cam);
    {
        float M[12], p[3] = {10.0f, 0.0f, -1.8f}, u[2]; /* ego (10, 0, 0) in the LiDAR frame 1.8 m up */
        good_camera_matrix(&cam, M);
        assert_int_equal(good_project_point(M, 0.1f, p, u), GOOD_OK);
        assert_float_equal(u[0], 800.0f, 1e-3f);
        assert_float_equal(u[1], 450.0f, 1e-3f);
    }
    /* behind the camera: nothing, said so */
    b.t[0] = -10.0;
    assert_int_equal(nusc_project_box(&s, 0, &b, 0.1, uv), NUSC_PROJ_BEHIND);
    /* in front but far to the side: outside the image */
    b.t[0] = 10.0;
    b.t[1] = 30.0;
    assert_int_equal(nusc_project_box(&s, 0, &b, 0.1, uv), NUSC_PROJ_OUTSIDE);
    /* across the camera plane: cut at the near plane, the whole image */
    b.t[0] = 0.5;
    b.t[1] = 0.0;
    assert_int_equal(nusc_project_box(&s, 0, &b, 0.1, uv), NUSC_PROJ_OK);
    good_assert_near_d(uv[0], 0.0, 0.0);
    good_assert_near_d(uv[1], 0.0, 0.0);
    good_assert_near_d(uv[2], 1600.0, 0.0);
    good_assert_near_d(uv[3], 900.0, 0.0);
    /* (the devkit's export keeps only the corners in front: here x = 2.5, u 400..1200, v 50..850; the cut
     * cuboid reaches the camera plane, whose points project off every image edge) */
}

static void test_nusc_io_class_map(void **state)
{
    int i;
    (void)state;
    for (i = 0; i < NUSC_N_CLASSES; i++) assert_int_equal(nusc_class_id(nusc_class_names[i]), i);
    assert_int_equal(nusc_class_id("car"), GOOD_CLASS_CAR);
    assert_int_equal(nusc_class_id("pedestrian"), GOOD_CLASS_PEDESTRIAN);
    assert_int_equal(nusc_class_id("bicycle"), GOOD_CLASS_CYCLIST);
    assert_int_equal(nusc_class_id("Car"), -1);
    assert_int_equal(nusc_class_id("movable_object.pushable_pullable"), -1);
}

static void test_nusc_io_ground_plane(void **state)
{
    nusc_sample_t s;
    float pl[3];
    (void)state;
    memset(&s, 0, sizeof s);
    mat_rz_t(s.lidar2ego, -GOOD_PI_D / 2, 0.0, 0.9, 0.0, 1.84);
    nusc_ground_plane(&s, pl);
    assert_float_equal(pl[0], -1.84f, 1e-6f);
    assert_float_equal(pl[1], 0.0f, 1e-6f);
    assert_float_equal(pl[2], 0.0f, 1e-6f);
    mat_rz_t(s.lidar2ego, 0.0, 0.05, 0.0, 0.0, 2.0); /* pitched: the ground rises along x */
    nusc_ground_plane(&s, pl);
    assert_float_equal(pl[0], (float)(-2.0 / cos(0.05)), 1e-5f);
    assert_float_equal(pl[1], (float)tan(0.05), 1e-5f);
}

static void test_nusc_io_json_valid_and_errors(void **state)
{
    json_doc_t d;
    char err[128];
    const char *ok = "{\"a\": [1, -2.5e1, true, null], \"s\": \"x\\u00e9\\n\", \"o\": {}}";
    double v[2];
    (void)state;
    assert_int_equal(json_parse(&d, ok, strlen(ok), err, sizeof err), 0);
    assert_int_equal(json_get(&d, json_root(&d), "a")->n, 4);
    assert_int_equal(json_numbers(&d, json_get(&d, json_root(&d), "a"), v, 2), -1); /* 4 items, not 2 */
    assert_string_equal(json_get(&d, json_root(&d), "s")->str, "x\xc3\xa9\n");
    assert_null(json_get(&d, json_root(&d), "missing"));
    json_free(&d);
    {
        static const char *const bad[] = {"{\"a\": [1, 2,]}", "{\"a\": NaN}", "{\"a\": \"x}", "[1] 2",
                                          "{\"a\" 1}", "[01]", "", "{\"a\": Infinity}", "[1.]"};
        size_t i;
        for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            assert_int_equal(json_parse(&d, bad[i], strlen(bad[i]), err, sizeof err), -1);
            assert_non_null(strstr(err, "line 1 col"));
        }
    }
    assert_int_equal(json_parse(&d, "{\n\n  \"a\": x}", 13, err, sizeof err), -1);
    assert_non_null(strstr(err, "line 3 col 8"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nusc_io_round_trip_global_lidar_global),
        cmocka_unit_test(test_nusc_io_velocity_rotates_to_global),
        cmocka_unit_test(test_nusc_io_corners_devkit_order),
        cmocka_unit_test(test_nusc_io_projection_hand_computed),
        cmocka_unit_test(test_nusc_io_class_map),
        cmocka_unit_test(test_nusc_io_ground_plane),
        cmocka_unit_test(test_nusc_io_json_valid_and_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
