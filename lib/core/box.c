/* SPDX-License-Identifier: MIT */
/* Angles, box validity, cuboid corners, point-in-box, projection, image-box IoU, plane height, 3x3 inverse. */
#include <math.h>

#include "good/good_geometry.h"
#include "good_core_internal.h"

float good_wrap_pi(float a)
{
    const float two_pi = 2.0f * GOOD_PI_F;
    float r;
    if (!isfinite(a)) {
        return a - a; /* NaN for NaN and +-Inf */
    }
    if (a >= -GOOD_PI_F && a < GOOD_PI_F) {
        return a;
    }
    /* fmodf is exact, so this stays in range for any finite magnitude (a
     * floor-based reduction loses all precision beyond about 1e7 rad) */
    r = fmodf(a + GOOD_PI_F, two_pi);
    if (r < 0.0f) {
        r += two_pi;
    }
    r -= GOOD_PI_F;
    /* rounding can land exactly on +pi or just outside */
    if (r >= GOOD_PI_F) {
        r -= two_pi;
    }
    if (r < -GOOD_PI_F) {
        r += two_pi;
    }
    return r;
}

double good_wrap_pi_d(double a)
{
    const double two_pi = 2.0 * GOOD_PI_D;
    double r;
    if (!isfinite(a)) {
        return a - a;
    }
    if (a >= -GOOD_PI_D && a < GOOD_PI_D) {
        return a;
    }
    r = fmod(a + GOOD_PI_D, two_pi);
    if (r < 0.0) {
        r += two_pi;
    }
    r -= GOOD_PI_D;
    if (r >= GOOD_PI_D) {
        r -= two_pi;
    }
    if (r < -GOOD_PI_D) {
        r += two_pi;
    }
    return r;
}

bool good_box3d_valid(const good_box3d_t *b)
{
    int k;
    if (b == NULL) {
        return false;
    }
    for (k = 0; k < 3; k++) {
        if (!isfinite(b->center[k]) || !isfinite(b->size_m[k]) || !(b->size_m[k] > 0.0f)) {
            return false;
        }
    }
    return isfinite(b->yaw) != 0;
}

/* Signs of the corners in the box frame, see good_box3d_corners(). */
static const float k_sx[4] = {1.0f, -1.0f, -1.0f, 1.0f};
static const float k_sy[4] = {1.0f, 1.0f, -1.0f, -1.0f};

good_status_t good_box3d_footprint(const good_box3d_t *b, good_vec2_t fp[4])
{
    float c, s, hl, hw;
    int k;
    GOOD_ASSERT_OR_RETURN(b != NULL && fp != NULL, GOOD_ERR_INVAL);
    if (!good_box3d_valid(b)) {
        return GOOD_ERR_RANGE;
    }
    c = cosf(b->yaw);
    s = sinf(b->yaw);
    hl = 0.5f * b->size_m[0];
    hw = 0.5f * b->size_m[1];
    for (k = 0; k < 4; k++) {
        const float lx = k_sx[k] * hl, ly = k_sy[k] * hw;
        fp[k].x = b->center[0] + c * lx - s * ly;
        fp[k].y = b->center[1] + s * lx + c * ly;
    }
    return GOOD_OK;
}

good_status_t good_box3d_corners(const good_box3d_t *b, float corners[8][3])
{
    good_vec2_t fp[4];
    good_status_t st;
    int k;
    GOOD_ASSERT_OR_RETURN(corners != NULL, GOOD_ERR_INVAL);
    if ((st = good_box3d_footprint(b, fp)) < 0) {
        return st;
    }
    for (k = 0; k < 4; k++) {
        corners[k][0] = corners[k + 4][0] = fp[k].x;
        corners[k][1] = corners[k + 4][1] = fp[k].y;
        corners[k][2] = b->center[2] - 0.5f * b->size_m[2];
        corners[k + 4][2] = b->center[2] + 0.5f * b->size_m[2];
    }
    return GOOD_OK;
}

bool good_box3d_contains(const good_box3d_t *b, const float p[3])
{
    float dx, dy, c, s, lx, ly;
    if (b == NULL || p == NULL || !good_box3d_valid(b)) {
        return false;
    }
    if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) {
        return false;
    }
    if (fabsf(p[2] - b->center[2]) > 0.5f * b->size_m[2]) {
        return false;
    }
    dx = p[0] - b->center[0];
    dy = p[1] - b->center[1];
    c = cosf(b->yaw);
    s = sinf(b->yaw);
    lx = c * dx + s * dy;
    ly = -s * dx + c * dy;
    return fabsf(lx) <= 0.5f * b->size_m[0] && fabsf(ly) <= 0.5f * b->size_m[1];
}

static bool finite12(const float M[12])
{
    int i;
    for (i = 0; i < 12; i++) {
        if (!isfinite(M[i])) {
            return false;
        }
    }
    return true;
}

/* Homogeneous image point (u w, v w, w) of p. */
static void homog(const float M[12], const float p[3], float h[3])
{
    int r;
    for (r = 0; r < 3; r++) {
        h[r] = M[4 * r] * p[0] + M[4 * r + 1] * p[1] + M[4 * r + 2] * p[2] + M[4 * r + 3];
    }
}

good_status_t good_project_point(const float M_img_box[12], float w_near,
                                 const float p[3], float uv_px[2])
{
    float h[3];
    GOOD_ASSERT_OR_RETURN(M_img_box != NULL && p != NULL && uv_px != NULL, GOOD_ERR_INVAL);
    uv_px[0] = uv_px[1] = 0.0f;
    if (!finite12(M_img_box) || !(w_near > 0.0f) || !isfinite(w_near) ||
        !isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) {
        return GOOD_ERR_RANGE;
    }
    homog(M_img_box, p, h);
    if (!(h[2] >= w_near)) {
        return GOOD_ERR_RANGE;
    }
    uv_px[0] = h[0] / h[2];
    uv_px[1] = h[1] / h[2];
    if (!isfinite(uv_px[0]) || !isfinite(uv_px[1])) {
        uv_px[0] = uv_px[1] = 0.0f;
        return GOOD_ERR_RANGE;
    }
    return GOOD_OK;
}

/* The 12 edges of a cuboid as corner index pairs. */
static const uint8_t k_edges[12][2] = {
    {0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4},
    {0, 4}, {1, 5}, {2, 6}, {3, 7},
};

static void grow(float *lo_u, float *lo_v, float *hi_u, float *hi_v, const float h[3])
{
    const float u = h[0] / h[2], v = h[1] / h[2];
    *lo_u = fminf(*lo_u, u);
    *hi_u = fmaxf(*hi_u, u);
    *lo_v = fminf(*lo_v, v);
    *hi_v = fmaxf(*hi_v, v);
}

good_status_t good_project_box3d(const float M_img_box[12], float w_near,
                                 const good_box3d_t *b, float width_px, float height_px,
                                 good_box2d_t *rect, uint32_t *flags)
{
    float corners[8][3], h[8][3];
    float lo_u = INFINITY, lo_v = INFINITY, hi_u = -INFINITY, hi_v = -INFINITY;
    uint32_t f = 0;
    int k, n_front = 0;
    GOOD_ASSERT_OR_RETURN(M_img_box != NULL && b != NULL && rect != NULL && flags != NULL,
                          GOOD_ERR_INVAL);
    rect->u_min = rect->v_min = rect->u_max = rect->v_max = 0.0f;
    rect->score = b->score;
    rect->class_id = b->class_id;
    *flags = 0;
    if (!finite12(M_img_box) || !(w_near > 0.0f) || !isfinite(w_near) || !good_box3d_valid(b) ||
        !isfinite(width_px) || !isfinite(height_px)) {
        return GOOD_ERR_RANGE;
    }
    if (good_box3d_corners(b, corners) < 0) { /* not reached after good_box3d_valid (clang-analyzer) */
        return GOOD_ERR_RANGE;
    }
    for (k = 0; k < 8; k++) {
        homog(M_img_box, corners[k], h[k]);
        if (h[k][2] >= w_near) {
            grow(&lo_u, &lo_v, &hi_u, &hi_v, h[k]);
            n_front++;
        }
    }
    if (n_front == 0) {
        return GOOD_OK; /* wholly behind the near plane: not visible */
    }
    f |= GOOD_PROJ_IN_FRONT;
    if (n_front < 8) {
        /* clip each edge that crosses the near plane; the homogeneous
         * coordinates are affine in the 3D point, so interpolate them */
        f |= GOOD_PROJ_NEAR_CLIPPED;
        for (k = 0; k < 12; k++) {
            const float *p = h[k_edges[k][0]], *q = h[k_edges[k][1]];
            if ((p[2] >= w_near) != (q[2] >= w_near)) {
                const float t = (w_near - p[2]) / (q[2] - p[2]);
                float x[3];
                x[0] = p[0] + t * (q[0] - p[0]);
                x[1] = p[1] + t * (q[1] - p[1]);
                x[2] = w_near;
                grow(&lo_u, &lo_v, &hi_u, &hi_v, x);
            }
        }
    }
    if (!isfinite(lo_u) || !isfinite(lo_v) || !isfinite(hi_u) || !isfinite(hi_v)) {
        *flags = 0;
        return GOOD_ERR_NUMERIC;
    }
    if (width_px > 0.0f && height_px > 0.0f) {
        if (lo_u < 0.0f || lo_v < 0.0f || hi_u > width_px || hi_v > height_px) {
            f |= GOOD_PROJ_IMG_CLIPPED;
        }
        lo_u = fmaxf(lo_u, 0.0f);
        lo_v = fmaxf(lo_v, 0.0f);
        hi_u = fminf(hi_u, width_px);
        hi_v = fminf(hi_v, height_px);
        if (hi_u > lo_u && hi_v > lo_v) {
            f |= GOOD_PROJ_IN_IMAGE;
        } else {
            lo_u = hi_u = lo_v = hi_v = 0.0f;
        }
    }
    rect->u_min = lo_u;
    rect->v_min = lo_v;
    rect->u_max = hi_u;
    rect->v_max = hi_v;
    *flags = f;
    return GOOD_OK;
}

bool good_box2d_valid(const good_box2d_t *b)
{
    return b != NULL && isfinite(b->u_min) && isfinite(b->v_min) && isfinite(b->u_max) &&
           isfinite(b->v_max) && b->u_max > b->u_min && b->v_max > b->v_min;
}

good_status_t good_iou_2d(const good_box2d_t *a, const good_box2d_t *b, float *iou)
{
    float iw, ih, inter, u;
    GOOD_ASSERT_OR_RETURN(iou != NULL, GOOD_ERR_INVAL);
    *iou = 0.0f;
    GOOD_ASSERT_OR_RETURN(a != NULL && b != NULL, GOOD_ERR_INVAL);
    if (!good_box2d_valid(a) || !good_box2d_valid(b)) {
        return GOOD_ERR_RANGE;
    }
    iw = fminf(a->u_max, b->u_max) - fmaxf(a->u_min, b->u_min);
    ih = fminf(a->v_max, b->v_max) - fmaxf(a->v_min, b->v_min);
    if (!(iw > 0.0f) || !(ih > 0.0f)) {
        return GOOD_OK;
    }
    inter = iw * ih;
    u = (a->u_max - a->u_min) * (a->v_max - a->v_min) + (b->u_max - b->u_min) * (b->v_max - b->v_min) - inter;
    if (u > 0.0f) {
        const float r = inter / u;
        *iou = r < 1.0f ? r : 1.0f;
    }
    return GOOD_OK;
}

float good_plane_z(const float plane[3], float x, float y)
{
    return plane[0] + (plane[1] * x) + (plane[2] * y);
}

good_status_t good_mat3_inv_d(const double A[9], double A_inv[9])
{
    good_status_t st = GOOD_ERR_NUMERIC;
    double a, b, c, d, e, f, g, h, k, det;
    GOOD_ASSERT_OR_RETURN(A != NULL && A_inv != NULL, GOOD_ERR_INVAL);
    a = A[0];
    b = A[1];
    c = A[2];
    d = A[3];
    e = A[4];
    f = A[5];
    g = A[6];
    h = A[7];
    k = A[8];
    det = ((a * ((e * k) - (f * h))) - (b * ((d * k) - (f * g)))) + (c * ((d * h) - (e * g)));
    if (fabs(det) > 1e-12) { /* NaN fails too */
        A_inv[0] = ((e * k) - (f * h)) / det;
        A_inv[1] = ((c * h) - (b * k)) / det;
        A_inv[2] = ((b * f) - (c * e)) / det;
        A_inv[3] = ((f * g) - (d * k)) / det;
        A_inv[4] = ((a * k) - (c * g)) / det;
        A_inv[5] = ((c * d) - (a * f)) / det;
        A_inv[6] = ((d * h) - (e * g)) / det;
        A_inv[7] = ((b * g) - (a * h)) / det;
        A_inv[8] = ((a * e) - (b * d)) / det;
        st = GOOD_OK;
    }
    return st;
}
