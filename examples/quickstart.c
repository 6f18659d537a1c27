/* Quick start: one camera, one frame, two LiDAR boxes and one image box. */
#include <stdio.h>

#include "good/good.h"

static good_fuser_t fuser; /* the whole state (75 KB): static storage, no heap */

int main(void)
{
    static good_fuser_config_t cfg;
    good_calib_t calib = {0};
    good_camera_t *cam = &calib.cam[0];
    /* pinhole 700 px looking along LiDAR +x: optical z = x, x_cam = -y, y_cam = -z */
    const float P[12] = {700, 0, 620, 0, 0, 700, 190, 0, 0, 0, 1, 0};
    const float R[9] = {0, -1, 0, 0, 0, -1, 1, 0, 0};
    good_box3d_t boxes3d[2] = {{{15.0f, 1.0f, -0.9f}, {4.1f, 1.7f, 1.5f}, 0.1f, 8.0f, GOOD_CLASS_CAR},
                               {{30.0f, -6.0f, -0.9f}, {4.0f, 1.7f, 1.5f}, 0.0f, -1.0f, GOOD_CLASS_CAR}};
    good_box2d_t boxes2d[1] = {{510.0f, 190.0f, 625.0f, 265.0f, 0.95f, GOOD_CLASS_CAR}};
    good_frame_t frame = {0};
    good_object_t out[8];
    good_fuser_stats_t st;
    size_t n, i;
    for (i = 0; i < 12; i++) cam->P[i] = P[i], cam->T_cam_lidar.R[i % 9] = R[i % 9];
    cam->width_px = 1240.0f, cam->height_px = 380.0f, cam->class_mask = 1u << GOOD_CLASS_CAR;
    calib.n_cameras = 1;
    good_fuser_config_default(&cfg);
    if (good_fuser_init(&fuser, &cfg, &calib) < 0) return 1;
    frame.boxes3d = boxes3d, frame.n_boxes3d = 2;
    frame.cam[0].boxes = boxes2d, frame.cam[0].n_boxes = 1, frame.cam[0].present = true;
    if (good_fuser_step(&fuser, &frame, out, 8, &n, &st) < 0) return 1;
    for (i = 0; i < n; i++)
        printf("object %zu: %s from 3D box %d, x %.2f y %.2f l %.2f, score %.3f\n", i,
               out[i].provenance == GOOD_PROV_REFINED ? "refined" : "kept", out[i].idx_3d,
               (double)out[i].box.center[0], (double)out[i].box.center[1], (double)out[i].box.size_m[0],
               (double)out[i].box.score);
    printf("matched %u, deleted %u\n", st.n_matched, st.n_deleted);
    return 0;
}
