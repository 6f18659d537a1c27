/* SPDX-License-Identifier: MIT */
/* KITTI adapters: camera <-> LiDAR box conversion, calibration parsing, detection files. */
#include "good_test.h"

#include <stdio.h>
#include <string.h>

#include "good/good_geometry.h"
#include "kitti_io.h"

/* A calibration file written by the test: identity rectification and the
 * Velodyne-to-camera axes swap (x_cam = -y_velo, y_cam = -z_velo, z_cam = x_velo)
 * with an offset, plus KITTI's real P2. */
static const char *k_calib =
    "P0: 7.215377e+02 0 6.095593e+02 0 0 7.215377e+02 1.728540e+02 0 0 0 1 0\n"
    "P2: 7.215377e+02 0 6.095593e+02 4.485728e+01 0 7.215377e+02 1.728540e+02 2.163791e-01 0 0 1 2.745884e-03\n"
    "R0_rect: 1 0 0 0 1 0 0 0 1\n"
    "Tr_velo_to_cam: 0 -1 0 0.1 0 0 -1 -0.2 1 0 0 -0.3\n";

static kitti_calib_t g_c;

static int setup(void **state)
{
    FILE *f = fopen("test_kitti_io_calib.txt", "w");
    (void)state;
    if (f == NULL) {
        return -1;
    }
    fputs(k_calib, f);
    fclose(f);
    return kitti_read_calib("test_kitti_io_calib.txt", &g_c);
}

static void test_kitti_io_known_conversion(void **state)
{
    /* a car 10 m ahead in the camera frame, bottom at y = 1.5, heading along camera +x (ry = 0) */
    kitti_cam_box_t k = {2.0, 1.5, 10.0, 1.5, 1.6, 4.0, 0.0};
    good_box3d_t b;
    (void)state;
    kitti_cam_to_lidar(&g_c, &k, &b);
    /* centre in the camera frame (2, 0.75, 10) -> Velodyne: x = z + 0.3, y = -(x - 0.1), z = -(y + 0.2) */
    good_assert_near_d(b.center[0], 10.3, 1e-5);
    good_assert_near_d(b.center[1], -1.9, 1e-5);
    good_assert_near_d(b.center[2], -0.95, 1e-5);
    good_assert_near_d(b.size_m[0], 4.0, 1e-6);
    good_assert_near_d(b.size_m[1], 1.6, 1e-6);
    good_assert_near_d(b.size_m[2], 1.5, 1e-6);
    /* camera +x is Velodyne -y: yaw = -pi/2 = -(ry + pi/2), OpenPCDet's rule */
    good_assert_near_d(b.yaw, -GOOD_PI_D / 2, 1e-6);
}

static void test_kitti_io_round_trip(void **state)
{
    good_rng_t r = {31u};
    int i;
    (void)state;
    for (i = 0; i < 1000; i++) {
        kitti_cam_box_t k = {good_rng_uniform(&r, -20, 20), good_rng_uniform(&r, 0.5, 2.5),
                             good_rng_uniform(&r, 2, 70), good_rng_uniform(&r, 1.2, 2.0),
                             good_rng_uniform(&r, 0.5, 2.0), good_rng_uniform(&r, 0.5, 5.0),
                             good_rng_uniform(&r, -3.1, 3.1)};
        kitti_cam_box_t back;
        good_box3d_t b;
        kitti_cam_to_lidar(&g_c, &k, &b);
        kitti_lidar_to_cam(&g_c, &b, &back);
        good_assert_near_d(back.x, k.x, 1e-4);
        good_assert_near_d(back.y, k.y, 1e-4);
        good_assert_near_d(back.z, k.z, 1e-4);
        good_assert_near_d(back.l, k.l, 1e-5);
        good_assert_near_d(back.h, k.h, 1e-5);
        good_assert_near_d(good_wrap_pi_d(back.ry - k.ry), 0.0, 1e-5);
        /* yaw = -(ry + pi/2) holds for this calibration */
        good_assert_near_d(good_wrap_pi_d((double)b.yaw + k.ry + GOOD_PI_D / 2), 0.0, 1e-5);
    }
}

static void test_kitti_io_detection_files(void **state)
{
    FILE *f = fopen("test_kitti_io_det.txt", "w");
    kitti_det_list_t l = {0};
    size_t bad = 0;
    (void)state;
    assert_non_null(f);
    fputs("0,2,786.7,180.1,1241.0,374.0,12.2286,1.52,1.68,4.45,2.93,1.61,6.43,-1.5828,-2.0107\n"
          "garbage line\n"
          "1,1,10,20,30,40,0.5,1.7,0.6,0.8,1,1.6,12,0.3,0.1\n", f);
    fclose(f);
    assert_int_equal(kitti_read_dets("test_kitti_io_det.txt", "pointrcnn", 0, &l, &bad), 0);
    assert_int_equal(l.n, 2);
    assert_int_equal(bad, 1);
    assert_int_equal(l.d[0].class_id, GOOD_CLASS_CAR);
    assert_int_equal(l.d[1].class_id, GOOD_CLASS_PEDESTRIAN);
    good_assert_near_d(l.d[0].score, 12.2286, 1e-4);
    good_assert_near_d(l.d[0].cam.l, 4.45, 1e-9);
    good_assert_near_d(l.d[0].cam.ry, -1.5828, 1e-9);
    kitti_det_list_free(&l);
    /* Point-GNN's rot_y is off by pi: corrected on reading */
    assert_int_equal(kitti_read_dets("test_kitti_io_det.txt", "pointgnn", 0, &l, &bad), 0);
    good_assert_near_d(good_wrap_pi_d(l.d[0].cam.ry - (-1.5828 + GOOD_PI_D)), 0.0, 1e-9);
    kitti_det_list_free(&l);
    /* a missing file appends nothing */
    assert_int_equal(kitti_read_dets("no_such_file.txt", "rrc", 0, &l, &bad), 1);
    assert_int_equal(l.n, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kitti_io_known_conversion),
        cmocka_unit_test(test_kitti_io_round_trip),
        cmocka_unit_test(test_kitti_io_detection_files),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
