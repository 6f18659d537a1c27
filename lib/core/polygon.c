/* SPDX-License-Identifier: MIT */
/* Closed-form BEV / 3D IoU and GIoU; float and double from one template. */
#include <math.h>

#include "good/good_geometry.h"
#include "good_core_internal.h"

/* The four axis clips of the rectangle path are worth inlining (about 20 %
 * per pair on x86-64); other compilers get a plain static function. */
#if defined(__GNUC__)
#define GOOD_HOT_INLINE static inline __attribute__((always_inline))
#else
#define GOOD_HOT_INLINE static
#endif

/* sin and cos from libm (measured faster than a hand-written float sincos
 * with Cody-Waite reduction on x86-64 glibc: 15 vs 22 ns for the pair) */
static void sincos_f(float a, float *s, float *c)
{
    *s = sinf(a);
    *c = cosf(a);
}

/* ---- float instance ---- */
#define REAL float
#define V good_vec2_t
#define SFX(name) name##_f
#define L(x) ((float)(x))
#define SQRT sqrtf
#define FABS fabsf
#define SINCOS sincos_f
#define ISFINITE isfinite
#include "polygon_impl.inc"
#undef REAL
#undef V
#undef SFX
#undef L
#undef SQRT
#undef FABS
#undef SINCOS

/* ---- double instance ---- */
static void sincos_d(double a, double *s, double *c)
{
    *s = sin(a);
    *c = cos(a);
}

#define REAL double
#define V good_vec2_d_t
#define SFX(name) name##_d
#define L(x) (x)
#define SQRT sqrt
#define FABS fabs
#define SINCOS sincos_d
#include "polygon_impl.inc"
#undef REAL
#undef V
#undef SFX
#undef L
#undef SQRT
#undef FABS
#undef SINCOS
#undef ISFINITE

static bool box3d_d_valid(const good_box3d_d_t *b)
{
    int k;
    for (k = 0; k < 3; k++) {
        if (!isfinite(b->center[k]) || !isfinite(b->size_m[k]) || !(b->size_m[k] > 0.0)) {
            return false;
        }
    }
    return isfinite(b->yaw) != 0;
}

float good_polygon_area(const good_vec2_t *p, size_t n)
{
    if (p == NULL || n < 3u) {
        return 0.0f;
    }
    return area_signed_f(p, n);
}

good_status_t good_convex_intersection_area(const good_vec2_t *p, size_t np,
                                            const good_vec2_t *q, size_t nq, float *area)
{
    return convex_inter_f(p, np, q, nq, area);
}

good_status_t good_convex_intersection_area_d(const good_vec2_d_t *p, size_t np,
                                              const good_vec2_d_t *q, size_t nq, double *area)
{
    return convex_inter_d(p, np, q, nq, area);
}

/* Shared entry checks: output zeroed first, then NULL and range checks. */
#define GOOD_PAIR_CHECK(a, b, out, valid)                              \
    do {                                                               \
        GOOD_ASSERT_OR_RETURN((out) != NULL, GOOD_ERR_INVAL);          \
        *(out) = 0;                                                    \
        GOOD_ASSERT_OR_RETURN((a) != NULL && (b) != NULL, GOOD_ERR_INVAL); \
        if (!valid(a) || !valid(b)) {                                  \
            return GOOD_ERR_RANGE;                                     \
        }                                                              \
    } while (0)

good_status_t good_iou_bev(const good_box3d_t *a, const good_box3d_t *b, float *iou)
{
    float inter;
    GOOD_PAIR_CHECK(a, b, iou, good_box3d_valid);
    inter = rect_inter_f(a->center[0], a->center[1], a->size_m[0], a->size_m[1], a->yaw,
                         b->center[0], b->center[1], b->size_m[0], b->size_m[1], b->yaw);
    *iou = iou_from_f(inter, a->size_m[0] * a->size_m[1], b->size_m[0] * b->size_m[1]);
    return GOOD_OK;
}

good_status_t good_iou_bev_d(const good_box3d_d_t *a, const good_box3d_d_t *b, double *iou)
{
    double inter;
    GOOD_PAIR_CHECK(a, b, iou, box3d_d_valid);
    inter = rect_inter_d(a->center[0], a->center[1], a->size_m[0], a->size_m[1], a->yaw,
                         b->center[0], b->center[1], b->size_m[0], b->size_m[1], b->yaw);
    *iou = iou_from_d(inter, a->size_m[0] * a->size_m[1], b->size_m[0] * b->size_m[1]);
    return GOOD_OK;
}

good_status_t good_iou_3d(const good_box3d_t *a, const good_box3d_t *b, float *iou)
{
    float dz, inter;
    GOOD_PAIR_CHECK(a, b, iou, good_box3d_valid);
    dz = overlap_1d_f(a->center[2], a->size_m[2], b->center[2], b->size_m[2]);
    if (!(dz > 0.0f)) {
        return GOOD_OK;
    }
    inter = dz * rect_inter_f(a->center[0], a->center[1], a->size_m[0], a->size_m[1], a->yaw,
                              b->center[0], b->center[1], b->size_m[0], b->size_m[1], b->yaw);
    *iou = iou_from_f(inter, a->size_m[0] * a->size_m[1] * a->size_m[2],
                      b->size_m[0] * b->size_m[1] * b->size_m[2]);
    return GOOD_OK;
}

good_status_t good_iou_3d_d(const good_box3d_d_t *a, const good_box3d_d_t *b, double *iou)
{
    double dz, inter;
    GOOD_PAIR_CHECK(a, b, iou, box3d_d_valid);
    dz = overlap_1d_d(a->center[2], a->size_m[2], b->center[2], b->size_m[2]);
    if (!(dz > 0.0)) {
        return GOOD_OK;
    }
    inter = dz * rect_inter_d(a->center[0], a->center[1], a->size_m[0], a->size_m[1], a->yaw,
                              b->center[0], b->center[1], b->size_m[0], b->size_m[1], b->yaw);
    *iou = iou_from_d(inter, a->size_m[0] * a->size_m[1] * a->size_m[2],
                      b->size_m[0] * b->size_m[1] * b->size_m[2]);
    return GOOD_OK;
}

/* ---- GIoU: convex hull of both footprints (monotone chain on 8 points) ---- */

static void sort_points(good_vec2_t *p, size_t n)
{
    size_t i;
    for (i = 1; i < n; i++) { /* insertion sort: n = 8 */
        const good_vec2_t k = p[i];
        size_t j = i;
        while (j > 0u && (p[j - 1u].x > k.x || (!(p[j - 1u].x < k.x) && p[j - 1u].y > k.y))) {
            p[j] = p[j - 1u];
            j--;
        }
        p[j] = k;
    }
}

/* Area of the convex hull of p[0..n), n <= 8 (p is reordered). */
static float hull_area(good_vec2_t *p, size_t n)
{
    good_vec2_t h[16];
    size_t i, k = 0, lo;
    if (n < 3u) {
        return 0.0f; /* (callers pass 8 points; the guard keeps the hull's indices defined, clang-analyzer) */
    }
    sort_points(p, n);
    for (i = 0; i < n; i++) {
        while (k >= 2u && cross_f(h[k - 2u], h[k - 1u], p[i]) <= 0.0f) {
            k--;
        }
        h[k++] = p[i];
    }
    lo = k + 1u;
    for (i = n - 1u; i > 0u; i--) {
        while (k >= lo && cross_f(h[k - 2u], h[k - 1u], p[i - 1u]) <= 0.0f) {
            k--;
        }
        h[k++] = p[i - 1u];
    }
    if (k < 4u) { /* degenerate (collinear) hull */
        return 0.0f;
    }
    return area_signed_f(h, k - 1u);
}

/* Hull of the two footprints, relative to a's centre for precision. */
static float footprint_hull(const good_box3d_t *a, const good_box3d_t *b)
{
    good_vec2_t pts[8];
    size_t i;
    (void)good_box3d_footprint(a, &pts[0]);
    (void)good_box3d_footprint(b, &pts[4]);
    for (i = 0; i < 8u; i++) {
        pts[i].x -= a->center[0];
        pts[i].y -= a->center[1];
    }
    return hull_area(pts, 8u);
}

static float giou_from(float inter, float va, float vb, float vc)
{
    const float u = va + vb - inter;
    float iou, g;
    if (!(u > 0.0f)) {
        return 0.0f;
    }
    iou = clamp01_f(inter / u);
    if (!(vc > u)) { /* rounding: the hull cannot be smaller than the union */
        return iou;
    }
    g = iou - (vc - u) / vc;
    return g < -1.0f ? -1.0f : g;
}

good_status_t good_giou_bev(const good_box3d_t *a, const good_box3d_t *b, float *giou)
{
    float inter;
    GOOD_PAIR_CHECK(a, b, giou, good_box3d_valid);
    inter = rect_inter_f(a->center[0], a->center[1], a->size_m[0], a->size_m[1], a->yaw,
                         b->center[0], b->center[1], b->size_m[0], b->size_m[1], b->yaw);
    *giou = giou_from(inter, a->size_m[0] * a->size_m[1], b->size_m[0] * b->size_m[1],
                      footprint_hull(a, b));
    return GOOD_OK;
}

good_status_t good_giou_3d(const good_box3d_t *a, const good_box3d_t *b, float *giou)
{
    float dz, inter, zlo, zhi;
    GOOD_PAIR_CHECK(a, b, giou, good_box3d_valid);
    dz = overlap_1d_f(a->center[2], a->size_m[2], b->center[2], b->size_m[2]);
    inter = dz > 0.0f
                ? dz * rect_inter_f(a->center[0], a->center[1], a->size_m[0], a->size_m[1], a->yaw,
                                    b->center[0], b->center[1], b->size_m[0], b->size_m[1], b->yaw)
                : 0.0f;
    zlo = fminf(a->center[2] - 0.5f * a->size_m[2], b->center[2] - 0.5f * b->size_m[2]);
    zhi = fmaxf(a->center[2] + 0.5f * a->size_m[2], b->center[2] + 0.5f * b->size_m[2]);
    *giou = giou_from(inter, a->size_m[0] * a->size_m[1] * a->size_m[2],
                      b->size_m[0] * b->size_m[1] * b->size_m[2],
                      footprint_hull(a, b) * (zhi - zlo));
    return GOOD_OK;
}
