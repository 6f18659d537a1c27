/* SPDX-License-Identifier: MIT */
#ifndef GOOD_FUZZ_INPUT_H
#define GOOD_FUZZ_INPUT_H
/*
 * Byte formats shared by the libFuzzer harnesses and the seed writer
 * (fuzz_seeds.c). All multi-byte fields are little-endian raw copies, so a
 * fuzzed byte can be any float, NaN and Inf included.
 *
 * fuzz_lcm      [selector u8][payload ...]: selector % 7 picks the channel
 *               (det3d, det2d, points, calib, objects decode, diag decode,
 *               an unknown channel); the payload is the LCM message.
 * fuzz_assembly a sequence of records [op u8][dt_rx i16 ms][...]: the op's
 *               low 2 bits pick push_det3d / push_det2d / push_points / pop,
 *               see fuzz_assembly.c for each record's body.
 * fuzz_step     [flags u16][n_cams u8] n_cams x camera (26 floats + u32
 *               class mask), then up to 3 frames of
 *               [dt i32 us][n3 u8][n2 u8 x 2][present u8][npts u16]
 *               n3 x box3d, n2[0] + n2[1] x box2d, npts x 4 floats.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "good/good_types.h"

typedef struct fz_cursor {
    const uint8_t *p;
    size_t left;
} fz_cursor_t;

/* Copies n bytes if there are that many; zero-fills and returns 0 otherwise. */
static inline int fz_take(fz_cursor_t *c, void *dst, size_t n)
{
    if (c->left < n) {
        memset(dst, 0, n);
        c->left = 0;
        return 0;
    }
    memcpy(dst, c->p, n);
    c->p += n;
    c->left -= n;
    return 1;
}

#define FZ_BOX3D_BYTES 34u /* 8 floats + i16 */
#define FZ_BOX2D_BYTES 22u /* 5 floats + i16 */
#define FZ_CAMERA_BYTES (26u * 4u + 4u)
#define FZ_STEP_CAMS 2u
#define FZ_STEP_FRAMES 3u
#define FZ_STEP_MAX_POINTS 4096u

static inline void fz_box3d(fz_cursor_t *c, good_box3d_t *b)
{
    float f[8];
    int16_t k;
    (void)fz_take(c, f, sizeof f);
    (void)fz_take(c, &k, sizeof k);
    memcpy(b->center, f, 3 * sizeof(float));
    memcpy(b->size_m, f + 3, 3 * sizeof(float));
    b->yaw = f[6];
    b->score = f[7];
    b->class_id = k;
}

static inline void fz_box2d(fz_cursor_t *c, good_box2d_t *b)
{
    float f[5];
    int16_t k;
    (void)fz_take(c, f, sizeof f);
    (void)fz_take(c, &k, sizeof k);
    b->u_min = f[0];
    b->v_min = f[1];
    b->u_max = f[2];
    b->v_max = f[3];
    b->score = f[4];
    b->class_id = k;
}

static inline void fz_camera(fz_cursor_t *c, good_camera_t *cam)
{
    float f[26];
    uint32_t m;
    (void)fz_take(c, f, sizeof f);
    (void)fz_take(c, &m, sizeof m);
    memcpy(cam->P, f, 12 * sizeof(float));
    memcpy(cam->T_cam_lidar.R, f + 12, 9 * sizeof(float));
    memcpy(cam->T_cam_lidar.t, f + 21, 3 * sizeof(float));
    cam->width_px = f[24];
    cam->height_px = f[25];
    cam->class_mask = m;
}

#endif
