/* SPDX-License-Identifier: MIT */
#ifndef GOOD_KITTI_IO_H
#define GOOD_KITTI_IO_H
/*
 * KITTI adapters for the tools (not part of the library): calibration,
 * detection files of the ../shared/data/kitti_tracking and kitti_object layouts,
 * and the camera <-> LiDAR box conversions. Uses the heap (tools may).
 */
#include <stddef.h>
#include <stdio.h>

#include "good/good_types.h"

/* KITTI calibration: P2 (3x4), R0_rect (3x3), Tr_velo_to_cam (3x4). */
typedef struct kitti_calib {
    double P2[12];
    double R0[9];
    double Tr[12];
    double T_cam_lidar[12]; /* R0 * Tr as 3x4: rectified camera 0 from Velodyne */
    double T_lidar_cam[12]; /* its inverse */
} kitti_calib_t;

/* A KITTI camera-frame box: bottom centre x y z (rectified camera 0), h w l, rotation_y. */
typedef struct kitti_cam_box {
    double x, y, z, h, w, l, ry;
} kitti_cam_box_t;

/* One detection read from a file. */
typedef struct kitti_det {
    int frame;
    int16_t class_id; /* good_class_t */
    float score;      /* raw */
    kitti_cam_box_t cam;  /* 3D detections */
    float box2d[4];   /* 2D: x1 y1 x2 y2 (px) */
} kitti_det_t;

typedef struct kitti_det_list {
    kitti_det_t *d;
    size_t n, cap;
} kitti_det_list_t;

/* Returns 0 or -1 (message on stderr). Accepts the object-style keys (P2:,
 * R0_rect:, Tr_velo_to_cam:) and the tracking-style ones (R_rect, Tr_velo_cam). */
int kitti_read_calib(const char *path, kitti_calib_t *c);

/* Appends the detections of one file. fmt: "pointrcnn" (comma-separated,
 * 15 columns), "pointgnn" (space-separated, rot_y off by pi: corrected),
 * "rrc" (frame, x1, y1, x2, y2, score; class_id given). A missing file
 * appends nothing and returns 1; a malformed line is skipped and counted in
 * *n_bad. Returns 0, 1, or -1 on a read error. */
int kitti_read_dets(const char *path, const char *fmt, int16_t class_id, kitti_det_list_t *out, size_t *n_bad);
void kitti_det_list_free(kitti_det_list_t *l);

/* Appends the boxes of one KITTI *object* result file (one frame a file: type truncated occluded alpha
 * x1 y1 x2 y2 h w l x y z rotation_y score, 16 columns, LF or CR LF) as detections of `frame`, the raw
 * score and rotation_y as written (Point-GNN's files agree with the GT only modulo pi; no correction:
 * 3D and 2D IoU do not see it). A type other than Car, Pedestrian, Cyclist gets class_id -1 (the fuser
 * drops it as drop_3d_class). Missing file: appends nothing, returns 1; a malformed line (not 16 columns,
 * a number that is not finite) is skipped and counted in *n_bad. Returns 0, 1, or -1 (no memory). */
int kitti_read_object_result(const char *path, int frame, kitti_det_list_t *out, size_t *n_bad);

/* Appends the 2D boxes of a Frustum-PointNets RGB detection file (image_path class_id score x1 y1 x2 y2;
 * class 1 Pedestrian, 2 Car, 3 Cyclist; the frame is the number in the image's file name, 000005.png -> 5).
 * Returns and counts as kitti_read_object_result (another class id is a malformed line). */
int kitti_read_fpointnet(const char *path, kitti_det_list_t *out, size_t *n_bad);

/* The frames of a KITTI object layout for --frames SPEC: "val" or "train" (ROOT/ImageSets/SPEC.txt, one id
 * a line, where it exists; else the split of ../shared/data/kitti_object, its README), "all" (every
 * ROOT/training/calib/NNNNNN.txt, ascending) or "ID[,ID...]" (1-6 digits each, in the given order).
 * Writes a malloc'd array (free it) and returns the number of frames, or -1 (an empty or bad list, a frame
 * twice: message on stderr). */
long kitti_object_frames(const char *root, const char *spec, int **ids);

/* Camera-frame KITTI box <-> good box in the LiDAR frame (geometric centre, yaw about +z). */
void kitti_cam_to_lidar(const kitti_calib_t *c, const kitti_cam_box_t *k, good_box3d_t *b);
void kitti_lidar_to_cam(const kitti_calib_t *c, const good_box3d_t *b, kitti_cam_box_t *k);

/* The good camera of P2 with T_cam_lidar = R0 * Tr. */
void kitti_camera(const kitti_calib_t *c, float width_px, float height_px, uint32_t class_mask, good_camera_t *cam);

/* KITTI class names <-> good_class_t (-1 for others). */
int kitti_class_id(const char *name);
const char *kitti_class_name(int class_id);

/* A Velodyne scan (float32 N x 4: x y z reflectance), read into a buffer of
 * *cap floats that grows as needed (realloc; free it once). Returns the
 * number of points, 0 for an empty scan, -1 when the file is missing or
 * unreadable (no message: a sequence may have scans for some frames only). */
long kitti_read_scan(const char *path, float **buf, size_t *cap);

/* Where one frame's scan is: ROOT/training/velodyne/[SEQ/]NNNNNN.bin (the full 64-beam scan) first, else
 * ROOT/training/velodyne_reduced/[SEQ/]NNNNNN.bin (the points inside the left image, as SECOND /
 * OpenPCDet store them). seq NULL: the object layout (no sequence folder). Writes the path and returns
 * the folder's name ("velodyne" or "velodyne_reduced"), or NULL when neither file exists. */
const char *kitti_scan_path(const char *root, const char *seq, int frame, char *path, size_t n);

/* The header line of an --objects file (good-kitti, lcm2kitti). */
void kitti_write_objects_header(FILE *objects);

/* One fused object as a KITTI tracking result line (camera coordinates as label_02, track id or -1,
 * the 2D box = the cuboid projected with M_img_lidar and clipped to w x h, zero when outside, score with
 * 9 significant digits) and, when objects != NULL, its provenance line. */
void kitti_write_object(FILE *out, FILE *objects, long long frame, const kitti_calib_t *kc,
                        const float M_img_lidar[12], float w, float h, const good_object_t *o);

/* The same object as a KITTI *object* result line (type truncated occluded alpha x1 y1 x2 y2 h w l x y z
 * rotation_y score: no frame or track column, truncated and occluded -1 as in the official submissions)
 * and, when objects != NULL, its provenance line with `frame` in the frame column. */
void kitti_write_object_result(FILE *out, FILE *objects, long long frame, const kitti_calib_t *kc,
                               const float M_img_lidar[12], float w, float h, const good_object_t *o);

/* Reads the width and height of a PNG (0 on success). */
int kitti_png_size(const char *path, int *w, int *h);

/* Frames of a sequence from seqmaps/dev.seqmap (last_exclusive), or -1. */
int kitti_seq_frames(const char *root, const char *seq);
/* The same from a seqmap file (lines "SEQ empty FIRST LAST_EXCLUSIVE"): LAST_EXCLUSIVE, or -1 when the file
 * is missing or does not name SEQ. */
int kitti_seqmap_frames(const char *seqmap, const char *seq);

/* A whole sequence as the fusion sees it: per frame, the 3D boxes in the
 * LiDAR frame (raw scores) and the 2D boxes of camera 2. */
typedef struct kitti_seq {
    kitti_calib_t calib;
    good_calib_t good_calib; /* one camera: P2, T_cam_lidar, image size, Car + Pedestrian 2D classes */
    int n_frames, img_w, img_h;
    good_box3d_t *b3; /* all frames, frame f at b3[off3[f] .. off3[f + 1]) */
    good_box2d_t *b2;
    size_t *off3, *off2;
    size_t n_bad_lines;
    const char *frames_from; /* where n_frames came from: "seqmap", "labels", "detections", "image_02",
                                "velodyne" (static strings) */
    size_t n3_read, n2_read; /* detections read from the files (some may lie beyond n_frames) */
} kitti_seq_t;

/* Loads root/{training/calib,detections/DIR3D,detections/DET2D} for seq: the 3D files
 * root/detections/DIR3D/CLASS/SEQ.txt for each class id c in classes3d (bit c: Car 0, Pedestrian 1,
 * Cyclist 2), lines in format fmt3d ("pointgnn": rotation_y off by pi, else KITTI tracking results as
 * PointRCNN writes them). The frame count of seq is taken, in this order, from:
 *   1. the seqmap file `seqmap` (it must exist and name seq, else -1); with seqmap NULL,
 *      ROOT/seqmaps/dev.seqmap where it exists and names seq (a standard KITTI tracking tree has none);
 *   2. the labels ROOT/training/label_02/SEQ.txt: the largest frame + 1;
 *   3. the detections (3D and 2D files of the sequence): the largest frame + 1;
 *   4. the images ROOT/training/image_02/SEQ/NNNNNN.png: the largest number + 1;
 *   5. the scans ROOT/training/velodyne/SEQ/NNNNNN.bin: the largest number + 1;
 * out->frames_from says which; none of them: -1 (message on stderr). Returns 0 or -1. */
int kitti_seq_load_det(const char *root, const char *seq, const char *dir3d, uint32_t classes3d, const char *fmt3d,
                       const char *det2d, const char *seqmap, kitti_seq_t *out);
/* kitti_seq_load_det with det3d's folder and its settings, seqmap NULL: pointgnn (Car, "pointgnn") or
 * pointrcnn and the others (Car, Pedestrian, Cyclist; KITTI format). */
int kitti_seq_load(const char *root, const char *seq, const char *det3d, const char *det2d, kitti_seq_t *out);
void kitti_seq_free(kitti_seq_t *s);

/* The IMU -> Velodyne transform of a calibration file (3x4 row-major): key Tr_imu_to_velo (object style)
 * or Tr_imu_velo (tracking style). Returns 0, or -1 (missing; no message: the caller decides). */
int kitti_read_imu_to_velo(const char *calib_path, double T[12]);

/* KITTI oxts (the GPS/IMU file of a tracking sequence, one line per frame: lat lon alt roll pitch yaw and 24
 * more values) as LiDAR poses in a fixed frame, for the tracker's ego motion. The devkit's convertOxtsToPose:
 * Mercator with the first line's latitude as scale (earth radius 6378137 m), R = Rz(yaw) Ry(pitch) Rx(roll);
 * then the LiDAR by Tr_imu_velo (p_velo = Tr p_imu), and the first frame's LiDAR as the origin, so T[i] maps
 * LiDAR(i) to LiDAR(0) (3x4 row-major, double: the translations are differences of millions of metres).
 * Reads at most cap lines; returns how many (>= 0), or -1 when the file cannot be opened; a line with fewer
 * than 6 numbers or a non-finite one ends the list (*n_bad counts it, and every line after it). */
long kitti_read_oxts_poses(const char *oxts_path, const double Tr_imu_velo[12], double (*T)[12], long cap,
                           long *n_bad);

#endif /* GOOD_KITTI_IO_H */
