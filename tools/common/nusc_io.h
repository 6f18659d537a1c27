/* SPDX-License-Identifier: MIT */
#ifndef GOOD_NUSC_IO_H
#define GOOD_NUSC_IO_H
/*
 * nuScenes adapters for good-nusc (tools side: I/O and heap allowed): a pack in the
 * ../shared/data/nuscenes_minival layout (samples.json, detections/NAME.json), the frame chain
 * global <-> ego <-> LIDAR_TOP, the camera chain, the projected 2D box of a 3D box, the class map and
 * the submission writer. Conventions are the pack's (its README): matrices row-major 4x4 with
 * p_parent = M p_child; quaternions [qw, qx, qy, qz]; size = wlh; translation = geometric centre.
 *
 * The fuser runs in the LIDAR_TOP frame as nuScenes defines it (x right, y forward, z up of the
 * sensor): the stages need a right-handed, z-up frame and the camera chain, not a forward x axis.
 * good_box3d_t sizes are (l, w, h) = (wlh[1], wlh[0], wlh[2]); yaw is the heading of the box's
 * length axis about the LiDAR z axis.
 */
#include <stddef.h>
#include <stdint.h>

#include "good/good_types.h"

#define NUSC_N_CAMERAS 6
#define NUSC_N_CLASSES 10
#define NUSC_TOKEN_LEN 64

/* The six cameras in the pack's order (README: the keys of `cameras`); index = good camera index. */
extern const char *const nusc_camera_names[NUSC_N_CAMERAS];
/* The ten detection classes; index = the library class id under the nusc user config
 * (car 0 = GOOD_CLASS_CAR, pedestrian 1 = GOOD_CLASS_PEDESTRIAN, bicycle 2 = GOOD_CLASS_CYCLIST, ...). */
extern const char *const nusc_class_names[NUSC_N_CLASSES];
/* Class id of a nuScenes detection name, -1 when not one of the ten. */
int nusc_class_id(const char *name);

typedef struct nusc_camera {
    double K[9];           /* intrinsic, row-major */
    double cam2ego[16];    /* camera -> ego at the camera's time */
    double ego2global[16]; /* ego pose at the camera's own timestamp */
    double width_px, height_px;
    int64_t t_us;
} nusc_camera_t;

typedef struct nusc_sample {
    char token[NUSC_TOKEN_LEN];
    char scene[64];
    char prev[NUSC_TOKEN_LEN]; /* "" when null */
    int64_t t_us;              /* LIDAR_TOP keyframe time */
    double ego2global[16];     /* ego pose at the LIDAR_TOP time */
    double lidar2ego[16];
    nusc_camera_t cam[NUSC_N_CAMERAS];
} nusc_sample_t;

/* One box of a submission file (global frame). */
typedef struct nusc_box {
    double t[3];   /* centre (m) */
    double wlh[3]; /* width, length, height (m) */
    double q[4];   /* qw qx qy qz */
    double v[2];   /* vx vy (m/s) */
    double score;
    int cls;       /* nusc_class_id */
} nusc_box_t;

/* The boxes of one detector, grouped by sample in the order of the samples. */
typedef struct nusc_dets {
    nusc_box_t *b;
    size_t *off; /* sample i: b[off[i] .. off[i+1]) */
    size_t n_samples, n;
} nusc_dets_t;

/* samples.json of a pack: *out (heap, free()) and *n. 0, or -1 with a message on stderr. */
int nusc_load_samples(const char *path, nusc_sample_t **out, size_t *n);
/* A submission file: every sample token of the pack must be present in `results`, and no other.
 * 0, or -1 with a message on stderr naming the file, the sample and the field. */
int nusc_load_dets(const char *path, const nusc_sample_t *s, size_t n_samples, nusc_dets_t *d);
void nusc_dets_free(nusc_dets_t *d);

/* ---- frames (double precision) ---- */
void nusc_mat4_mul(const double A[16], const double B[16], double AB[16]);
/* Inverse of a rigid transform [R t; 0 1]. */
void nusc_mat4_inv_rigid(const double M[16], double Minv[16]);
void nusc_mat4_apply(const double M[16], const double p[3], double out[3]);
/* T_lidar_global = inv(lidar2ego) inv(ego2global); T_global_lidar its inverse. */
void nusc_T_lidar_global(const nusc_sample_t *s, double T[16]);
void nusc_T_global_lidar(const nusc_sample_t *s, double T[16]);
/* Heading of a quaternion's x axis in the xy plane of its frame (the devkit's quaternion_yaw). */
double nusc_quat_yaw(const double q[4]);
/* A submission box into a frame T_frame_global: centre moved, size reordered to (l, w, h), yaw about the
 * frame's z chosen so that nusc_box_from_frame gives back the box's global heading (the devkit's
 * quaternion_yaw) exactly, whatever the tilt of the frame (LIDAR_TOP is tilted ~2.6 deg, the ego pitches);
 * score and class kept. */
void nusc_box_to_frame(const nusc_box_t *b, const double T_frame_global[16], good_box3d_t *out);
/* Back: a box of the frame T_global_frame into the global frame, yaw-only rotation about global z. */
void nusc_box_from_frame(const good_box3d_t *b, const double T_global_frame[16], double t[3], double wlh[3],
                         double q[4]);
/* A velocity on the frame's axes into global (vx, vy). */
void nusc_vel_to_global(const float v[3], const double T_global_frame[16], double out[2]);

/* ---- cameras ---- */
/* The library's camera for camera c of sample s: P = [K | 0],
 * T_cam_lidar = inv(cam2ego) inv(cam.ego2global) ego2global lidar2ego (the devkit chain, the camera at
 * its own timestamp), image size; class_mask is left to the caller. */
void nusc_camera(const nusc_sample_t *s, int c, good_camera_t *out);
/* The 8 corners of a box, global frame, in the devkit's Box.corners() order. */
void nusc_box_corners(const nusc_box_t *b, double corners[8][3]);

typedef enum nusc_proj {
    NUSC_PROJ_OK = 0,
    NUSC_PROJ_BEHIND = 1, /* no part of the cuboid beyond the near plane */
    NUSC_PROJ_OUTSIDE = 2 /* in front, but its extent misses the image */
} nusc_proj_t;
/* The 2D box of b in camera c: the 8 corners into the camera (the devkit chain), the cuboid clipped at
 * the near plane z = near_m (its edges cut there), projected, the extent of the projected points clipped
 * to [0, W] x [0, H]. uv = {u_min, v_min, u_max, v_max}. */
nusc_proj_t nusc_project_box(const nusc_sample_t *s, int c, const nusc_box_t *b, double near_m, double uv[4]);

/* The ground (ego z = 0) in the LiDAR frame as z = p0 + p1 x + p2 y. */
void nusc_ground_plane(const nusc_sample_t *s, float plane[3]);

#endif /* GOOD_NUSC_IO_H */
