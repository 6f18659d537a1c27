/* Quick start: the geometry kernel on two boxes seen by one camera. */
#include <stdio.h>

#include "good/good.h"

int main(void)
{
    /* two cars in the LiDAR frame: centre (m), size l w h (m), yaw (rad) */
    const good_box3d_t a = {{10.0f, 1.0f, -0.8f}, {4.2f, 1.8f, 1.5f}, 0.10f, 0.9f, GOOD_CLASS_CAR};
    const good_box3d_t b = {{10.6f, 1.2f, -0.7f}, {4.0f, 1.7f, 1.6f}, 0.25f, 0.7f, GOOD_CLASS_CAR};
    /* a pinhole camera looking along LiDAR +x: pixels from the LiDAR frame */
    const float M[12] = {620.0f, -700.0f, 0.0f, 0.0f, 190.0f, 0.0f, -700.0f, 0.0f,
                         1.0f, 0.0f, 0.0f, 0.0f};
    good_box2d_t r;
    uint32_t flags;
    float bev, iou3d, giou;
    good_status_t st;

    if ((st = good_iou_bev(&a, &b, &bev)) < 0 || (st = good_iou_3d(&a, &b, &iou3d)) < 0 ||
        (st = good_giou_3d(&a, &b, &giou)) < 0) {
        fprintf(stderr, "iou: %s\n", good_status_str(st));
        return 1;
    }
    printf("BEV IoU %.4f, 3D IoU %.4f, 3D GIoU %.4f\n", (double)bev, (double)iou3d, (double)giou);

    st = good_project_box3d(M, 0.1f, &a, 1240.0f, 380.0f, &r, &flags);
    if (st < 0 || !(flags & GOOD_PROJ_IN_IMAGE)) {
        fprintf(stderr, "box a is not visible (%s)\n", good_status_str(st));
        return 1;
    }
    printf("box a in the image: u %.1f..%.1f, v %.1f..%.1f px\n", (double)r.u_min,
           (double)r.u_max, (double)r.v_min, (double)r.v_max);
    return 0;
}
