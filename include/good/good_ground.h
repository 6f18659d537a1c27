/* SPDX-License-Identifier: MIT */
#ifndef GOOD_GROUND_H
#define GOOD_GROUND_H
/**
 * @file good_ground.h
 * @brief Grid-based ground height from one LiDAR scan (lib/ground).
 *
 * One pass over the points keeps the two lowest heights of each cell; the
 * second lowest (the lowest when a cell has one point) is the cell's robust
 * low height, so a single return below the road does not pull it down.
 * Cells that stand higher above their neighbourhood than the slope limit
 * allows (car roofs, walls with no ground return) are cleared, and empty
 * cells take the height of their nearest ground cell within a bounded
 * distance (two sweeps); cells farther away fall back to the configured plane. Queries interpolate
 * bilinearly between cell centres. The cells live in a caller workspace.
 */
#include "good/good_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Workspace bytes for an nx x ny grid. */
#define GOOD_GROUND_WORKSPACE_BYTES(nx, ny) ((size_t)(nx) * (size_t)(ny) * 12u)

/** Ground grid parameters (LiDAR frame, m). */
typedef struct good_ground_config {
    float x_min, x_max;  /**< area along x (m); default -50, 50 */
    float y_min, y_max;  /**< area along y (m); default -50, 50 */
    float cell_m;        /**< cell size (m), > 0; default 0.5 */
    float z_min, z_max;  /**< only points with z in [z_min, z_max] are ground candidates (m); default -4, 1 */
    float max_slope;     /**< rise per metre a cell may have over the lowest cell near it, > 0; default 0.05 */
    float step_tol_m;    /**< extra height a cell may stand above its neighbourhood (kerbs), >= 0; default 0.05 */
    float plane[3];      /**< fallback z = c0 + c1 x + c2 y; default -1.73, 0, 0 (KITTI Velodyne height) */
    uint16_t fill_passes; /**< an empty cell takes its nearest ground cell's height up to this many cells
                               away (city-block), <= 64; beyond, the plane; default 8 */
    uint16_t clear_radius_cells; /**< neighbourhood of the slope check, 1..16 cells; default 4 */
} good_ground_config_t;

/** The grid (transparent for static placement; the cells are in the workspace). */
typedef struct good_ground_state {
    /* ---- internal: do not access; layout may change ---- */
    const good_ground_config_t *cfg;
    float *z;          /**< per cell: ground height (NaN: none) */
    float *lo1, *lo2;  /**< per cell: the two lowest heights of the scan */
    uint16_t nx, ny;
    uint16_t ax0;      /**< the cells that take points: columns [ax0, ax1), rows [ay0, ay1) */
    uint16_t ax1;
    uint16_t ay0;
    uint16_t ay1;
    uint32_t n_points_used, n_points_rejected;
} good_ground_state_t;

/** Layout fingerprint of this header's states and configs (GOOD_ABI_FP_CORE, good_types.h) (the grid has no capacity of its own). */
#define GOOD_ABI_FP_GROUND GOOD_ABI_FP_CORE

/** @brief Defaults (KITTI HDL-64 mounting). */
good_status_t good_ground_config_default_checked(good_ground_config_t *cfg, size_t config_bytes, uint32_t abi_fp);
#define good_ground_config_default(cfg) \
    good_ground_config_default_checked((cfg), sizeof(good_ground_config_t), GOOD_ABI_FP_GROUND)
/** @brief Bytes of workspace the config needs. */
size_t good_ground_workspace_bytes(const good_ground_config_t *cfg);
/**
 * @brief Let only the cells that overlap [x0, x1] x [y0, y1] (m, the config's frame) take points: a point
 *        elsewhere is not used (not counted as used nor rejected), and the cells there hold the plane, or
 *        the fill from a cell of the area within fill_passes. The cells of the area that are further than
 *        fill_passes + clear_radius_cells from its edge hold what they hold with the whole grid (bitwise:
 *        the slope check and the fill reach no further). What the fuser uses for the cameras' view
 *        (good_fuser_config_t::ground_view_margin_m). Kept until the next call; init takes the whole grid.
 * @return GOOD_OK; GOOD_ERR_INVAL for NULL, a bound not finite, x1 < x0 or y1 < y0, or a rectangle that
 *         overlaps no cell (the area is then unchanged)
 */
good_status_t good_ground_set_area(good_ground_state_t *st, float x0, float x1, float y0, float y1);
/** @brief Check the config and take the workspace (GOOD_ERR_WORKSPACE if too small). */
good_status_t good_ground_init_checked(good_ground_state_t *st, const good_ground_config_t *cfg, void *workspace,
                                       size_t workspace_bytes, size_t state_bytes, uint32_t abi_fp);
#define good_ground_init(st, cfg, workspace, workspace_bytes)                                                 \
    good_ground_init_checked((st), (cfg), (workspace), (workspace_bytes), sizeof(good_ground_state_t), \
                             GOOD_ABI_FP_GROUND)
/**
 * @brief Build the grid from one scan: points x y z (+ more) with `stride`
 *        floats per point. Non-finite points are skipped and counted.
 */
good_status_t good_ground_step(good_ground_state_t *st, const float *points, size_t n_points, size_t stride);
/** @brief Ground height at (x, y), interpolated; the plane outside the grid. */
float good_ground_z(const good_ground_state_t *st, float x, float y);
/** @brief Height of a point above the local ground (m). */
float good_ground_height(const good_ground_state_t *st, const float p[3]);
/** @brief Mean ground height of the cells whose centres are within r of (x, y). */
float good_ground_mean_z(const good_ground_state_t *st, float x, float y, float r);

#ifdef __cplusplus
}
#endif
#endif /* GOOD_GROUND_H */
