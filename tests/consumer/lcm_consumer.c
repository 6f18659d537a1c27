/* SPDX-License-Identifier: MIT */
/* A user of the installed LCM binding (good::lcm, include/good/good_lcm.h) and of LCM itself:
 * encodes a det3d_t message and hands it to an in-process LCM (memq://). */
#include <lcm/lcm.h>
#include <stdio.h>

#include "good/good_lcm.h"

static unsigned char buf[GOOD_LCM_TX_BYTES];

int main(void)
{
    const good_box3d_t boxes[1] = {{{15.0f, 1.0f, -0.9f}, {4.1f, 1.7f, 1.5f}, 0.1f, 8.0f, GOOD_CLASS_CAR}};
    size_t len = 0;
    lcm_t *lcm;
    int rc;
    if (good_lcm_encode_det3d(1000, 1, boxes, 1, buf, sizeof buf, &len) != GOOD_OK || len == 0) {
        printf("FAILED: good_lcm_encode_det3d\n");
        return 1;
    }
    lcm = lcm_create("memq://");
    if (lcm == NULL) {
        printf("FAILED: lcm_create(memq://)\n");
        return 1;
    }
    rc = lcm_publish(lcm, "GOOD_DET3D", buf, (unsigned int)len);
    lcm_destroy(lcm);
    if (rc != 0) {
        printf("FAILED: lcm_publish\n");
        return 1;
    }
    printf("lcm consumer: det3d_t of %zu bytes published: ok\n", len);
    return 0;
}
