/* SPDX-License-Identifier: MIT */
#ifndef GOOD_GEOMETRY_H
#define GOOD_GEOMETRY_H
/**
 * @file good_geometry.h
 * @brief The geometry kernel (lib/core): closed-form IoU of oriented
 *        rectangles and convex polygons (BEV), 3D IoU and GIoU, cuboid
 *        corners, cuboid projection with near-plane clipping, image-box IoU,
 *        point-in-box.
 *
 * Every function is pure, reentrant, allocation-free and bounded. Inputs are
 * checked: a NaN / Inf field, or a size that is not > 0, gives
 * GOOD_ERR_RANGE and leaves the outputs at a defined value (0). Results are
 * never NaN and IoU is always within [0, 1] (GIoU within [-1, 1]).
 *
 * Each float function has a double twin (suffix `_d`) with the same algorithm,
 * for verification and for callers that need it; the hot path uses float.
 */
#include "good/good_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** pi as float and double (C99 has no M_PI). */
#define GOOD_PI_F 3.14159265358979323846f
#define GOOD_PI_D 3.14159265358979323846

/** A 2D point. */
typedef struct good_vec2 {
    float x, y;
} good_vec2_t;
/** A 2D point in double. */
typedef struct good_vec2_d {
    double x, y;
} good_vec2_d_t;

/** 3D box in double (verification twin of good_box3d_t). */
typedef struct good_box3d_d {
    double center[3]; /**< geometric centre (m) */
    double size_m[3]; /**< length, width, height (m), > 0 */
    double yaw;       /**< rad */
} good_box3d_d_t;

/** @brief Wrap an angle to [-pi, pi). NaN stays NaN. */
float good_wrap_pi(float a);
/** @brief Double twin of good_wrap_pi(). */
double good_wrap_pi_d(double a);

/** @brief true when every geometric field is finite and every size > 0. */
bool good_box3d_valid(const good_box3d_t *b);

/**
 * @brief Area of the intersection of two convex polygons (Sutherland-Hodgman
 *        clipping, exact up to rounding).
 * @param[in] p,np  first polygon, 3..GOOD_POLY_MAX_VERTS vertices, either winding
 * @param[in] q,nq  second polygon, likewise
 * @param[out] area intersection area (m^2), >= 0
 * @return GOOD_OK; GOOD_ERR_INVAL for NULL or a vertex count out of range;
 *         GOOD_ERR_RANGE for a non-finite vertex.
 * Convexity is the caller's contract (not checked: a concave input gives the
 * area of its intersection with the other polygon's convex clip region).
 */
good_status_t good_convex_intersection_area(const good_vec2_t *p, size_t np,
                                            const good_vec2_t *q, size_t nq,
                                            float *area);
/** @brief Double twin of good_convex_intersection_area(). */
good_status_t good_convex_intersection_area_d(const good_vec2_d_t *p, size_t np,
                                              const good_vec2_d_t *q, size_t nq,
                                              double *area);

/** @brief Signed area of a simple polygon (m^2, > 0 when counter-clockwise). */
float good_polygon_area(const good_vec2_t *p, size_t n);

/**
 * @brief BEV IoU of two boxes: their footprints (centre x, y, length, width,
 *        yaw) as oriented rectangles; z and height are ignored.
 * @param[out] iou in [0, 1]; 0 on error
 * @return GOOD_OK, GOOD_ERR_INVAL (NULL), GOOD_ERR_RANGE (NaN/Inf, size <= 0)
 */
good_status_t good_iou_bev(const good_box3d_t *a, const good_box3d_t *b, float *iou);
/** @brief Double twin of good_iou_bev(). */
good_status_t good_iou_bev_d(const good_box3d_d_t *a, const good_box3d_d_t *b, double *iou);

/**
 * @brief 3D IoU: BEV intersection area times the overlap of the z ranges,
 *        over the union of the two volumes (boxes rotate about z only).
 */
good_status_t good_iou_3d(const good_box3d_t *a, const good_box3d_t *b, float *iou);
/** @brief Double twin of good_iou_3d(). */
good_status_t good_iou_3d_d(const good_box3d_d_t *a, const good_box3d_d_t *b, double *iou);

/**
 * @brief Generalised IoU in 3D: IoU - (C - U) / C, with C the volume of the
 *        convex hull of both footprints times the enclosing z range
 *        (as AB3DMOT's giou_3d). In [-1, 1].
 */
good_status_t good_giou_3d(const good_box3d_t *a, const good_box3d_t *b, float *giou);
/** @brief BEV GIoU (hull of both footprints). In [-1, 1]. */
good_status_t good_giou_bev(const good_box3d_t *a, const good_box3d_t *b, float *giou);

/**
 * @brief The 8 corners of a box. Indices 0..3 are the bottom face, 4..7 the
 *        top face, each in the order (+l/2,+w/2), (-l/2,+w/2), (-l/2,-w/2),
 *        (+l/2,-w/2) in the box frame (counter-clockwise seen from above);
 *        corner k+4 is above corner k.
 * @param[out] corners x, y, z of each corner (m), in the box's frame
 */
good_status_t good_box3d_corners(const good_box3d_t *b, float corners[8][3]);

/** @brief The 4 footprint corners, counter-clockwise (corners 0..3 above, in x, y). */
good_status_t good_box3d_footprint(const good_box3d_t *b, good_vec2_t fp[4]);

/** @brief true when p (same frame as the box) is inside or on the box. */
bool good_box3d_contains(const good_box3d_t *b, const float p[3]);

/** Flags of a cuboid projection. */
#define GOOD_PROJ_IN_FRONT 0x1u    /**< some part of the cuboid is in front of the near plane */
#define GOOD_PROJ_NEAR_CLIPPED 0x2u /**< some corner was behind the near plane */
#define GOOD_PROJ_IN_IMAGE 0x4u    /**< the projected rectangle overlaps the image */
#define GOOD_PROJ_IMG_CLIPPED 0x8u /**< the rectangle was clipped to the image */

/**
 * @brief Image rectangle of a cuboid seen by a camera.
 *
 * The cuboid is transformed by the 3x4 matrix M (pixels from the box frame:
 * for KITTI `P2 * R0_rect * Tr_velo_to_cam`), whose third row gives the
 * projective depth w. The part of the cuboid with w >= w_near is kept: the 12
 * edges are clipped at w = w_near, so a cuboid partly behind the camera still
 * gives the rectangle of its visible part; one wholly behind has no
 * GOOD_PROJ_IN_FRONT flag and a zero rectangle. If width_px and height_px
 * are > 0 the rectangle is then clipped to [0, width] x [0, height].
 *
 * @param[in] M_img_box 3x4 row-major projection
 * @param[in] w_near    near plane (same unit as w: metres for a pinhole K), > 0
 * @param[out] rect     u_min, v_min, u_max, v_max (score and class copied from b)
 * @param[out] flags    GOOD_PROJ_* bits
 * @return GOOD_OK, GOOD_ERR_INVAL, GOOD_ERR_RANGE (bad box, non-finite M, w_near <= 0)
 */
good_status_t good_project_box3d(const float M_img_box[12], float w_near,
                                 const good_box3d_t *b, float width_px, float height_px,
                                 good_box2d_t *rect, uint32_t *flags);

/**
 * @brief Project a point: `(u, v) = (M p)_xy / (M p)_w`.
 * @return GOOD_OK, or GOOD_ERR_RANGE when w < w_near (behind) or non-finite.
 */
good_status_t good_project_point(const float M_img_box[12], float w_near,
                                 const float p[3], float uv_px[2]);

/** @brief true when a 2D box is finite and u_max > u_min, v_max > v_min. */
bool good_box2d_valid(const good_box2d_t *b);

/** @brief Axis-aligned IoU of two image boxes, in [0, 1]. */
good_status_t good_iou_2d(const good_box2d_t *a, const good_box2d_t *b, float *iou);

/**
 * @brief Height of the plane z = plane[0] + plane[1] x + plane[2] y at (x, y): the flat ground of the
 *        stages (good_ground_config_t::plane), evaluated in this one place.
 * @param[in] plane  c0 (m), c1, c2 (m/m); same frame as x, y
 * @return z (m); not finite when an input is not
 */
float good_plane_z(const float plane[3], float x, float y);

/**
 * @brief Inverse of a 3x3 matrix (row-major, double: calibration matrices can be badly scaled), by the
 *        adjugate over the determinant.
 * @param[in] A       the matrix
 * @param[out] A_inv  its inverse; untouched unless GOOD_OK
 * @return GOOD_OK; GOOD_ERR_NUMERIC when |det A| <= 1e-12 or det A is NaN (singular or not finite);
 *         GOOD_ERR_INVAL for NULL
 */
good_status_t good_mat3_inv_d(const double A[9], double A_inv[9]);

/**
 * @brief The camera centre and the ray through a pixel of a 3x4 projection M = [A | m] (pixels from the
 *        frame the points are in, row-major): C = -A^-1 m, d = A^-1 (u, v, 1), d turned to the front of the
 *        camera (the projective depth grows along it). In double: A can be badly scaled.
 * @param[in] M     the projection (good_camera_matrix)
 * @param[in] u, v  the pixel (px)
 * @param[out] C    the camera centre, in M's source frame
 * @param[out] d    the ray's direction (not normalised)
 * @return GOOD_OK; GOOD_ERR_NUMERIC for a singular A; GOOD_ERR_INVAL for NULL
 */
good_status_t good_pixel_ray(const float M[12], float u, float v, double C[3], double d[3]);

#ifdef __cplusplus
}
#endif
#endif /* GOOD_GEOMETRY_H */
