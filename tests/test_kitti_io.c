/* SPDX-License-Identifier: MIT */
/* KITTI adapters: camera <-> LiDAR box conversion, calibration parsing, detection files. */
#include "good_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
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

/* The object layout's files: a KITTI object result file (CR LF, a bad line, a non-builtin type) and an
 * F-PointNet 2D list (frame from the image name, class ids 1-3 only). */
static void test_kitti_io_object_files(void **state)
{
    FILE *f = fopen("test_kitti_io_obj.txt", "w");
    kitti_det_list_t l = {0};
    size_t bad = 0;
    (void)state;
    assert_non_null(f);
    fputs("Car -1 -1 0 26.5 185.7 223.1 243.0 1.42 1.64 4.22 -12.75 1.54 19.58 -0.37 106.5\r\n"
          "Car -1 -1 0 26.5 185.7 223.1 243.0 1.42 1.64 4.22 -12.75 1.54 19.58 -0.37\r\n" /* no score */
          "\r\n"
          "Van 0 0 0 1 2 3 4 1.9 1.8 5.0 1 1.5 30 0.1 0.5\n", f);
    fclose(f);
    assert_int_equal(kitti_read_object_result("test_kitti_io_obj.txt", 21, &l, &bad), 0);
    assert_int_equal(l.n, 2);
    assert_int_equal(bad, 1);
    assert_int_equal(l.d[0].frame, 21);
    assert_int_equal(l.d[0].class_id, GOOD_CLASS_CAR);
    good_assert_near_d(l.d[0].score, 106.5, 1e-4);
    good_assert_near_d(l.d[0].cam.ry, -0.37, 1e-12); /* as written: no correction */
    good_assert_near_d(l.d[0].cam.z, 19.58, 1e-12);
    good_assert_near_d(l.d[0].box2d[3], 243.0, 1e-4);
    assert_int_equal(l.d[1].class_id, -1); /* left to the fuser's drop_3d_class */
    kitti_det_list_free(&l);
    assert_int_equal(kitti_read_object_result("no_such_file.txt", 0, &l, &bad), 1);
    assert_int_equal(l.n, 0);

    f = fopen("test_kitti_io_fpn.txt", "w");
    assert_non_null(f);
    fputs("dataset/KITTI/object/training/image_2/000005.png 1 0.97717 329 179 359 239\n"
          "dataset/KITTI/object/training/image_2/001545.png 2 0.5 10 20 30 40\r\n"
          "dataset/KITTI/object/training/image_2/000006.png 3 0.25 1 2 3 4\n"
          "dataset/KITTI/object/training/image_2/000006.png 4 0.25 1 2 3 4\n"   /* class 4 */
          "dataset/KITTI/object/training/image_2/000006.png 2.5 0.25 1 2 3 4\n" /* not an integer */
          "dataset/KITTI/object/training/image_2/x.png 2 0.25 1 2 3 4\n"        /* no frame number */
          "dataset/KITTI/object/training/image_2/000006.png 2 0.25 1 2 3\n", f); /* 6 columns */
    fclose(f);
    bad = 0;
    assert_int_equal(kitti_read_fpointnet("test_kitti_io_fpn.txt", &l, &bad), 0);
    assert_int_equal(l.n, 3);
    assert_int_equal(bad, 4);
    assert_int_equal(l.d[0].frame, 5);
    assert_int_equal(l.d[0].class_id, GOOD_CLASS_PEDESTRIAN);
    good_assert_near_d(l.d[0].score, 0.97717, 1e-6);
    good_assert_near_d(l.d[0].box2d[2], 359.0, 1e-6);
    assert_int_equal(l.d[1].frame, 1545);
    assert_int_equal(l.d[1].class_id, GOOD_CLASS_CAR);
    assert_int_equal(l.d[2].class_id, GOOD_CLASS_CYCLIST);
    kitti_det_list_free(&l);
}

/* --frames: the built-in split, an id list, and the refused lists */
static void test_kitti_io_object_frames(void **state)
{
    int *ids = NULL;
    (void)state;
    assert_int_equal(kitti_object_frames("no_such_root", "val", &ids), 8);
    assert_int_equal(ids[0], 5);
    assert_int_equal(ids[7], 1545);
    free(ids);
    assert_int_equal(kitti_object_frames("no_such_root", "train", &ids), 12);
    free(ids);
    assert_int_equal(kitti_object_frames("no_such_root", "21,000005,7", &ids), 3);
    assert_int_equal(ids[0], 21);
    assert_int_equal(ids[1], 5);
    assert_int_equal(ids[2], 7);
    free(ids);
    assert_int_equal(kitti_object_frames("no_such_root", "5,5", &ids), -1);
    assert_null(ids);
    assert_int_equal(kitti_object_frames("no_such_root", "5,", &ids), -1);
    assert_int_equal(kitti_object_frames("no_such_root", "1234567", &ids), -1);
    assert_int_equal(kitti_object_frames("no_such_root", "vals", &ids), -1);
    assert_int_equal(kitti_object_frames("no_such_root", "all", &ids), -1); /* no calib folder */
}

/* oxts -> LiDAR poses against hand-computed ones: Tr_imu_velo = [Rz(90 deg) | d], d = (0.5, 0, -1); the IMU
 * moves u = (1 m east, 2 m north, 0.5 m up) between frames 0 and 1, then turns 90 degrees (yaw) in place.
 * T_i = Tr Q_i Tr^-1 with Q_i the IMU's motion in its first frame (u' = Rz(-yaw0) u): T_1 = [I | Rz90 u'],
 * T_2 = [Rz90 | -Rz90 d + Rz90 u' + d], Rz90 (x, y, z) = (-y, x, z), -Rz90 d + d = (0.5, -0.5, 0). A short line
 * ends the list; the line after it is not read. */
static void test_kitti_io_oxts_poses(void **state)
{
    const double pi = 3.14159265358979323846, er = 6378137.0, lat0 = 49.0, lon0 = 8.4;
    const double scale = cos(lat0 * pi / 180.0);
    const double dlon = 1.0 / (scale * pi * er / 180.0);
    const double dlat = 2.0 * 180.0 / (pi * er); /* first order; its error is below 1e-9 m here */
    /* the IMU starts at yaw 0.3: its move in its own first frame is u' = Rz(-0.3) u */
    const double c3 = cos(0.3), s3 = sin(0.3), ux = c3 * 1.0 + s3 * 2.0, uy = -s3 * 1.0 + c3 * 2.0;
    const double want_t[3][3] = {{0, 0, 0}, {-uy, ux, 0.5}, {-uy + 0.5, ux - 0.5, 0.5}};
    const double want_R[3][9] = {{1, 0, 0, 0, 1, 0, 0, 0, 1}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, -1, 0, 1, 0, 0, 0, 0, 1}};
    double Tr[12], T[8][12];
    long n, n_bad, i;
    int k;
    FILE *f = fopen("test_kitti_io_oxts.txt", "w");
    (void)state;
    assert_non_null(f);
    fprintf(f, "%.12f %.12f 110.0 0 0 0.3 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n", lat0, lon0);
    fprintf(f, "%.12f %.12f 110.5 0 0 0.3 1 2 3\n", lat0 + dlat, lon0 + dlon); /* extra columns ignored */
    fprintf(f, "%.12f %.12f 110.5 0 0 %.12f\n", lat0 + dlat, lon0 + dlon, 0.3 + pi / 2.0);
    fputs("49.0 8.4 110\n", f); /* short: ends the list */
    fprintf(f, "%.12f %.12f 110.0 0 0 0.3\n", lat0, lon0);
    fclose(f);
    f = fopen("test_kitti_io_calib_imu.txt", "w");
    assert_non_null(f);
    fputs(k_calib, f);
    fputs("Tr_imu_velo 0 -1 0 0.5 1 0 0 0 0 0 1 -1\n", f); /* tracking style key */
    fclose(f);
    assert_int_equal(kitti_read_imu_to_velo("test_kitti_io_calib_imu.txt", Tr), 0);
    assert_int_equal(kitti_read_imu_to_velo("test_kitti_io_calib.txt", Tr), -1); /* none */
    assert_int_equal(kitti_read_imu_to_velo("test_kitti_io_calib_imu.txt", Tr), 0);
    n = kitti_read_oxts_poses("test_kitti_io_oxts.txt", Tr, T, 8, &n_bad);
    assert_int_equal(n, 3);
    assert_int_equal(n_bad, 2);
    for (i = 0; i < n; i++) {
        for (k = 0; k < 3; k++) {
            good_assert_near_d(T[i][4 * k + 3], want_t[i][k], 1e-6);
        }
        for (k = 0; k < 9; k++) {
            good_assert_near_d(T[i][4 * (k / 3) + k % 3], want_R[i][k], 1e-9);
        }
    }
    assert_int_equal(kitti_read_oxts_poses("test_kitti_io_oxts.txt", Tr, T, 2, &n_bad), 2); /* cap */
    assert_int_equal(kitti_read_oxts_poses("no_such_oxts.txt", Tr, T, 8, &n_bad), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kitti_io_known_conversion),
        cmocka_unit_test(test_kitti_io_round_trip),
        cmocka_unit_test(test_kitti_io_detection_files),
        cmocka_unit_test(test_kitti_io_object_files),
        cmocka_unit_test(test_kitti_io_object_frames),
        cmocka_unit_test(test_kitti_io_oxts_poses),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
