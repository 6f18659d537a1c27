/* SPDX-License-Identifier: MIT */
/* The ray through a pixel of a camera's projection (the add stage's ground ray, the fuser's view on the ground). */
#include <stddef.h>

#include "good/good_geometry.h"
#include "good_core_internal.h"

good_status_t good_pixel_ray(const float M[12], float u, float v, double C[3], double d[3])
{
    double A[9];
    double inv[9];
    double m[3];
    good_status_t st = GOOD_ERR_INVAL;
    int r;
    if ((M != NULL) && (C != NULL) && (d != NULL)) {
        for (r = 0; r < 3; r++) {
            A[3 * r] = (double)M[4 * r];
            A[(3 * r) + 1] = (double)M[(4 * r) + 1];
            A[(3 * r) + 2] = (double)M[(4 * r) + 2];
            m[r] = (double)M[(4 * r) + 3];
        }
        st = (good_mat3_inv_d(A, inv) == GOOD_OK) ? GOOD_OK : GOOD_ERR_NUMERIC;
    }
    if (st == GOOD_OK) {
        for (r = 0; r < 3; r++) {
            const double i0 = inv[3 * r];
            const double i1 = inv[(3 * r) + 1];
            const double i2 = inv[(3 * r) + 2];
            C[r] = -((i0 * m[0]) + (i1 * m[1]) + (i2 * m[2]));
            d[r] = (i0 * (double)u) + (i1 * (double)v) + i2;
        }
        /* the ray must go to the front of the camera: w = M row 3 . (C + t d) grows with t */
        if (((A[6] * d[0]) + (A[7] * d[1]) + (A[8] * d[2])) < 0.0) {
            d[0] = -d[0];
            d[1] = -d[1];
            d[2] = -d[2];
        }
    }
    return st;
}
