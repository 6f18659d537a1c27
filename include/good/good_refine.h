/* SPDX-License-Identifier: MIT */
#ifndef GOOD_REFINE_H
#define GOOD_REFINE_H
/**
 * @file good_refine.h
 * @brief Refinement of a matched 3D box with NLopt's BOBYQA (lib/refine).
 *
 * Minimises over x = (x, y, z, l, w, h, yaw), or a subset of it:
 *   w_iou3d (1 - IoU3D(x, b3D)) + w_iou2d (1 - IoU2D(proj(x), b2D))
 *   + w_ratio max(0, |l/w - mu_class| - ratio_tol) + w_ground |z - h/2 - z_ground|
 * (the paper: w_iou3d = w_iou2d = 1, w_ratio = 1.2, ratio_tol = 0, w_ground = 2.0).
 * proj(x) is the image rectangle of the cuboid, clipped to the image.
 * Each variable moves within a bound around the detection; BOBYQA works on
 * the variables scaled to [-1, 1] by those bounds. NLopt's heap calls are
 * served from an arena inside the state: no heap call per box.
 */
#include "good/good_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Variables (bits of good_refine_config_t::var_mask). */
#define GOOD_REFINE_VAR_X 0x01u
#define GOOD_REFINE_VAR_Y 0x02u
#define GOOD_REFINE_VAR_Z 0x04u
#define GOOD_REFINE_VAR_L 0x08u
#define GOOD_REFINE_VAR_W 0x10u
#define GOOD_REFINE_VAR_H 0x20u
#define GOOD_REFINE_VAR_YAW 0x40u
#define GOOD_REFINE_VAR_ALL 0x7fu

/** Bytes of the arena that serves NLopt (measured need for 7 variables: see docs/MEMORY.md). */
#ifndef GOOD_REFINE_ARENA_BYTES
#define GOOD_REFINE_ARENA_BYTES 12288u
#endif

/** Refinement parameters. */
typedef struct good_refine_config {
    float w_iou3d;  /**< weight of 1 - IoU3D with the detection, >= 0; default 1 */
    float w_iou2d;  /**< weight of 1 - IoU2D with the 2D box, >= 0; default 1 */
    float w_ratio;  /**< weight of |l/w - mu_class|, >= 0; default 1.2 */
    float w_ground; /**< weight of |z - h/2 - z_ground| (1/m), >= 0; default 2.0 */
    float mu_lw[GOOD_MAX_CLASSES]; /**< length/width prior per class, > 0 (0: no prior for the class) */
    float bound_xy_m;     /**< |dx|, |dy| <= this (m), > 0; default 1.0 */
    float bound_z_m;      /**< |dz| <= this (m), > 0; default 0.5 */
    float bound_size_rel; /**< |dl/l|, |dw/w|, |dh/h| <= this, in (0, 0.9]; default 0.25 */
    float bound_yaw_rad;  /**< |dyaw| <= this (rad), in (0, pi]; default 0.3 */
    float step_rel;       /**< BOBYQA's initial step as a fraction of each bound, (0, 1]; default 0.25 */
    float xtol_rel;       /**< stop at a trust radius of this x the initial step, [0, 1); default 1e-3 */
    uint16_t maxeval;     /**< objective evaluations per box, 2n+2..5000; default 50 */
    uint8_t var_mask;     /**< GOOD_REFINE_* bits of the refined variables, at least 2; default all */
    float w_near;         /**< near plane for the projection (m), > 0; default 0.1 */
    float ratio_tol;      /**< dead zone of the shape prior: the term is w_ratio max(0, |l/w - mu| - ratio_tol),
                               >= 0; default 0 (the paper's |l/w - mu|) */
} good_refine_config_t;

/** One refinement problem: the detection, its 2D box and where to see it. */
typedef struct good_refine_problem {
    good_box3d_t det;      /**< the 3D detection (LiDAR frame) */
    good_box2d_t box2d;    /**< the matched 2D box */
    const float *M_img_lidar; /**< 3x4 projection of the camera, pixels from the LiDAR frame */
    float width_px, height_px; /**< image size */
    float z_ground;        /**< ground height under the box (m, LiDAR frame); NaN: unknown, no ground term */
} good_refine_problem_t;

/** What a refinement did. */
typedef struct good_refine_result {
    good_box3d_t box;  /**< the refined box (score and class copied from the detection) */
    float cost_before; /**< objective at the detection */
    float cost_after;  /**< objective at the result (<= cost_before) */
    uint16_t n_evals;  /**< objective evaluations */
    int16_t nlopt_code; /**< NLopt's return code */
} good_refine_result_t;

/** Refine state: the NLopt optimiser, its arena and the problem being solved. */
typedef struct good_refine_state {
    /* ---- internal: do not access; layout may change ---- */
    double arena_buf[GOOD_REFINE_ARENA_BYTES / sizeof(double)];
    uint64_t arena_hdr[16];
    void *opt;
    const good_refine_config_t *cfg;
    const good_refine_problem_t *prob;
    uint32_t n_evals;
    uint8_t n_vars;
    uint8_t var_of[7];
    size_t arena_peak; /**< highest arena use of one call since init (bytes) */
} good_refine_state_t;

/** Layout fingerprint of this header's states and configs (GOOD_ABI_FP_CORE, good_types.h) (the arena is in the state). */
#define GOOD_ABI_FP_REFINE GOOD_ABI_MIX(GOOD_ABI_FP_CORE, GOOD_REFINE_ARENA_BYTES)

/** @brief Fill every field with its default (the paper's weights; KITTI priors). */
good_status_t good_refine_config_default_checked(good_refine_config_t *cfg, size_t config_bytes, uint32_t abi_fp);
#define good_refine_config_default(cfg) \
    good_refine_config_default_checked((cfg), sizeof(good_refine_config_t), GOOD_ABI_FP_REFINE)

/** @brief Check the config, create the optimiser (inside the arena). */
good_status_t good_refine_init_checked(good_refine_state_t *st, const good_refine_config_t *cfg,
                                       size_t state_bytes, uint32_t abi_fp);
#define good_refine_init(st, cfg) \
    good_refine_init_checked((st), (cfg), sizeof(good_refine_state_t), GOOD_ABI_FP_REFINE)

/** @brief Release the optimiser (nothing to free: the arena is in the state). */
void good_refine_deinit(good_refine_state_t *st);

/**
 * @brief Refine one box.
 * @return GOOD_OK (cost did not increase), GOOD_NOTE_MAXEVAL (stopped at maxeval),
 *         GOOD_ERR_RANGE (invalid detection, 2D box or matrix), GOOD_ERR_OPTIM
 *         (NLopt failed: res->box is then the detection).
 */
good_status_t good_refine_step(good_refine_state_t *st, const good_refine_problem_t *prob,
                               good_refine_result_t *res);

/** @brief The objective at a box (for tests and tools). */
float good_refine_cost(const good_refine_config_t *cfg, const good_refine_problem_t *prob,
                       const good_box3d_t *x);

#ifdef __cplusplus
}
#endif
#endif /* GOOD_REFINE_H */
