/* SPDX-License-Identifier: MIT */
#ifndef GOOD_FUSER_H
#define GOOD_FUSER_H
/**
 * @file good_fuser.h
 * @brief One frame through the stages: validate, match (per camera),
 *        refine / keep-or-delete, fused objects and per-frame counters.
 *
 * The caller owns the one good_fuser_t (static storage is fine); step does
 * no heap call. Every input box ends in an output object or in a counter
 * of good_fuser_stats_t that says why it was dropped:
 *   n_in_3d = drop_3d_invalid + drop_3d_class + drop_3d_capacity
 *             + n_refined + n_matched_unrefined + n_refine_skipped + n_kept + n_deleted
 *             + drop_3d_output
 *   n_in_2d = drop_2d_invalid + drop_2d_class + drop_2d_capacity + drop_2d_camera
 *             + drop_2d_outside + n_matched_2d + n_unmatched_2d
 *   n_unmatched_2d = n_added + add_off + add_ineligible + add_explained + add_horizon
 *             + add_no_points + add_duplicate + add_capacity
 *
 * With a workspace (good_fuser_set_workspace) and LiDAR points in the frame,
 * the fuser builds the ground grid of the scan (refine's z_ground, the add
 * stage's non-ground test) and adds cuboids for unmatched 2D boxes.
 */
#include "good/good_add.h"
#include "good/good_ground.h"
#include "good/good_match.h"
#include "good/good_refine.h"
#include "good/good_track.h"
#include "good/good_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Mapping of a detector's raw score to [0, 1]. */
typedef enum good_score_kind {
    GOOD_SCORE_LINEAR = 0,  /**< clamp((s - offset) / scale, 0, 1) */
    GOOD_SCORE_LOGISTIC = 1 /**< 1 / (1 + exp(-(s - offset) / scale)) */
} good_score_kind_t;

typedef struct good_score_map {
    uint8_t kind; /**< good_score_kind_t */
    float offset; /**< raw-score offset */
    float scale;  /**< raw-score scale, > 0 */
} good_score_map_t;

/** How a refined object's score combines its normalised 3D score s3 and 2D score s2. */
typedef enum good_score_fuse {
    GOOD_FUSE_LIDAR = 0,    /**< s3 */
    GOOD_FUSE_NOISY_OR = 1, /**< 1 - (1 - s3)(1 - s2) */
    GOOD_FUSE_MEAN = 2,     /**< (s3 + s2) / 2 */
    GOOD_FUSE_BOOST = 3     /**< s3 + boost (1 - s3) s2: the LiDAR ranking, raised by the camera */
} good_score_fuse_t;

/** Fuser parameters (every field has a default: good_fuser_config_default). */

/** A 3D box whose centre is in several cameras and that is matched in more than one of them. */
typedef enum good_multicam {
    GOOD_MULTICAM_BEST = 0, /**< the most confident camera's pair is the box's; another camera's 2D box of it stays
                                 unmatched (the add stage's `explained` test keeps it from becoming a second object) */
    GOOD_MULTICAM_BOTH = 1  /**< every camera's pair counts: each matched 2D box is used (none goes to add), the 2D
                                 score is the highest of them; refine still uses the most confident camera */
} good_multicam_t;

typedef struct good_fuser_config {
    good_match_config_t match;   /**< matching */
    good_refine_config_t refine; /**< refinement */
    bool enable_match;           /**< match 3D to 2D boxes; false: every valid 3D box passes as kept with its
                                      own score (the baseline); default true */
    bool enable_refine;          /**< refine matched boxes; default true */
    bool enable_kod;             /**< delete weak unmatched 3D boxes; default true */
    bool enable_add;             /**< add cuboids for unmatched 2D boxes (needs the workspace); default true */
    bool enable_ground;          /**< build the ground grid from the frame's points (needs the workspace);
                                      default true; off or without points: ground.plane */
    good_ground_config_t ground; /**< ground grid */
    float ground_view_margin_m;  /**< the grid takes points only within the cameras' view (the bounding
                                      rectangle of their frustums on the ground) grown by this (m) and by the
                                      grid's own reach (fill_passes + clear_radius_cells + 1 cells), so that
                                      what the stages read there is what the whole grid gives; < 0: the whole
                                      grid; default 4 (half a long vehicle: a box whose centre is outside the
                                      image); a camera whose view is not bounded takes the whole grid */
    bool refine_on_plane;        /**< frames without a grid: refine's ground term against ground.plane
                                      (true) or no ground term (false, default: measured better) */
    float refine_gate_iou2d_min; /**< refine a matched box only where the IoU of its projected rectangle with
                                      its 2D box is at least this (below: the 2D box is of another extent, e.g.
                                      occluded or a neighbour), in [0, 1]; default 0 (the paper: every box) */
    float refine_gate_iou2d_max; /**< ... and below this (at or above: the 2D box agrees with the detection
                                      already, only the priors would move it), in (0, 1]; 1: off (default) */
    float refine_gate_border_px; /**< ... and only where the 2D box is further than this from the image border
                                      (truncated: its extent is not the object's), px; < 0: off (default) */
    good_add_config_t add;       /**< add stage */
    uint32_t max_points;         /**< points used per frame; more are subsampled evenly (counted); > 0 */
    float kod_threshold[GOOD_MAX_CLASSES]; /**< delete an unmatched box below this normalised score */
    float kod_min_height_px;     /**< ... only where its projected height is at least this (px): smaller
                                      boxes are ones the 2D detector could miss; >= 0 */
    float kod_max_occlusion;     /**< ... and only where at most this share of its projection is covered by
                                      nearer matched boxes, in [0, 1]; 1: occlusion not considered */
    good_score_map_t score3d;    /**< raw 3D score -> [0, 1] */
    good_score_map_t score2d;    /**< raw 2D score -> [0, 1] */
    uint8_t score_fuse;          /**< good_score_fuse_t for refined objects */
    uint8_t multicam;            /**< good_multicam_t: a 3D box matched in several cameras (default BEST) */
    float score_boost;           /**< for GOOD_FUSE_BOOST, in [0, 1] */
    float ground_plane[3];       /**< z_ground(x, y) = c0 + c1 x + c2 y (LiDAR frame, m): a second copy of
                                      ground.plane, which is the one used (the grid's fallback, add's ray, refine
                                      with refine_on_plane); must equal it (good_fuser_init refuses otherwise);
                                      set both, or keep the defaults. Kept for compatibility: to be removed */
    float w_near_m;              /**< near plane (m), > 0 */
    float image_margin_px;       /**< a 3D box is a candidate in a camera when its centre projects within the image grown by this (px) */
    uint16_t max_boxes_3d;       /**< run-time limit <= GOOD_MAX_BOXES_3D */
    uint16_t max_boxes_2d;       /**< per camera, <= GOOD_MAX_BOXES_2D */
    uint16_t max_refine;         /**< refined boxes per frame (the highest 3D scores first; the rest pass
                                      unrefined and are counted), <= GOOD_MAX_BOXES_3D: bounds the frame time */
    int64_t (*clock_us)(void *ctx); /**< optional monotonic clock for the stage timings (NULL: none) */
    void *clock_ctx;             /**< passed to clock_us */
} good_fuser_config_t;

/** The 2D boxes of one camera in one frame. */
typedef struct good_frame_cam {
    const good_box2d_t *boxes; /**< raw 2D boxes (untrusted) */
    size_t n_boxes;
    bool present;              /**< false: the camera did not deliver this frame */
} good_frame_cam_t;

/** One frame of input (all untrusted). */
typedef struct good_frame {
    int64_t t_us;                 /**< sweep time (us) */
    const good_box3d_t *boxes3d;  /**< 3D boxes, LiDAR frame, raw scores */
    size_t n_boxes3d;
    good_frame_cam_t cam[GOOD_MAX_CAMERAS]; /**< per camera of the calibration */
    const float *points;          /**< optional LiDAR points x y z intensity (stride 4), LiDAR frame */
    size_t n_points;
} good_frame_t;

/** Per-frame counters (see the accounting identity in the file comment). */
typedef struct good_fuser_stats {
    uint32_t n_in_3d, n_in_2d;
    uint32_t drop_3d_invalid;  /**< NaN / Inf, size <= 0 */
    uint32_t drop_3d_class;    /**< class id outside [0, GOOD_MAX_CLASSES) */
    uint32_t drop_3d_capacity; /**< over max_boxes_3d (the lowest scores) */
    uint32_t drop_3d_output;   /**< valid but no room in the output array */
    uint32_t drop_2d_invalid, drop_2d_class, drop_2d_capacity;
    uint32_t drop_2d_camera;   /**< boxes for a camera that is not in the calibration (frame.cam beyond n_cameras) */
    uint32_t drop_2d_outside;  /**< wholly outside the image */
    uint32_t n_matched;        /**< 3D-2D pairs */
    uint32_t n_matched_2d;     /**< 2D boxes used by some pair */
    uint32_t n_unmatched_2d;   /**< valid 2D boxes with no pair (input for the add stage) */
    uint32_t n_refined;        /**< matched and refined (or passed through with refine off) */
    uint32_t n_matched_unrefined; /**< matched, refine failed: the detection is output */
    uint32_t n_refine_skipped; /**< matched, over max_refine: the detection is output */
    uint32_t n_refine_gated;   /**< of n_refined: passed as detected by the refine gates (refine_gate_*) */
    uint32_t n_kept, n_deleted;
    uint32_t n_added;          /**< cuboids added for unmatched 2D boxes */
    uint32_t add_off;          /**< unmatched, add off or no workspace */
    uint32_t add_ineligible;   /**< unmatched, below min_score_2d / min_height_px or no size prior */
    uint32_t add_explained;    /**< unmatched, but a fused box's projection covers it (explained_iou) */
    uint32_t add_horizon;      /**< its bottom ray does not meet the ground */
    uint32_t add_no_points;    /**< too few non-ground points in its frustum */
    uint32_t add_duplicate;    /**< its cuboid overlaps a fused or added box (libccd) */
    uint32_t add_capacity;     /**< over GOOD_ADD_MAX_CANDIDATES per camera, or no room in the output */
    uint32_t n_points_in;      /**< points in the frame */
    uint32_t points_subsampled; /**< skipped by the max_points subsampling */
    uint32_t points_rejected;  /**< NaN / Inf points */
    uint32_t points_decimated; /**< frustum points over the add stage's max_points (thinned evenly) */
    uint32_t n_cameras_missing;
    uint32_t n_out;
    uint32_t refine_evals;     /**< objective evaluations in this frame */
    int64_t t_ground_us, t_match_us, t_refine_us, t_add_us, t_total_us; /**< with a clock; else 0 */
} good_fuser_stats_t;

/** The fuser: calibration, stage states and per-frame scratch (transparent for static placement). */
typedef struct good_fuser {
    /* ---- internal: do not access; layout may change ---- */
    const good_fuser_config_t *cfg;
    good_calib_t calib;
    float M[GOOD_MAX_CAMERAS][12]; /**< pixels from the LiDAR frame, per camera */
    good_match_state_t match;
    good_refine_state_t refine;
    good_box3d_t b3[GOOD_MAX_BOXES_3D];   /**< validated 3D boxes, normalised scores */
    int16_t b3_idx[GOOD_MAX_BOXES_3D];    /**< their input indices */
    good_box2d_t b2[GOOD_MAX_CAMERAS][GOOD_MAX_BOXES_2D]; /**< validated 2D boxes, normalised scores */
    int16_t b2_idx[GOOD_MAX_CAMERAS][GOOD_MAX_BOXES_2D];  /**< their input indices */
    good_ground_state_t ground;            /**< ground grid (cells in the workspace) */
    good_add_state_t add;                  /**< add stage (point buffers in the workspace) */
    good_box2d_t add_box[GOOD_ADD_MAX_CANDIDATES];
    int16_t add_pos[GOOD_ADD_MAX_CANDIDATES];
    bool have_ws;                          /**< good_fuser_set_workspace succeeded */
    good_match_cand_t cand[GOOD_MAX_BOXES_3D];
    good_match_pair_t pairs[GOOD_MAX_BOXES_3D];
    good_box2d_t best_box2d[GOOD_MAX_BOXES_3D]; /**< per 3D box: its best 2D box over the cameras */
    float best_iou2d[GOOD_MAX_BOXES_3D]; /**< IoU of that 2D box with the box's projected rectangle (the refine gate) */
    float best_conf[GOOD_MAX_BOXES_3D];
    float max_s2[GOOD_MAX_BOXES_3D];       /**< per 3D box: the highest 2D score of its matches over the cameras */
    int8_t best_cam[GOOD_MAX_BOXES_3D];
    int16_t best_idx2d[GOOD_MAX_BOXES_3D];   /**< its input index */
    int16_t best_pos2d[GOOD_MAX_BOXES_3D];   /**< its position in that camera's validated list */
    uint8_t used2d[GOOD_MAX_CAMERAS][GOOD_MAX_BOXES_2D];
    uint16_t n2d_valid[GOOD_MAX_CAMERAS];
} good_fuser_t;

/** Layout fingerprint of this header's states and configs (GOOD_ABI_FP_CORE, good_types.h) (the fuser holds the add, refine and track states). */
#define GOOD_ABI_FP_FUSER GOOD_ABI_MIX(GOOD_ABI_MIX(GOOD_ABI_MIX(GOOD_ABI_FP_CORE, GOOD_ADD_MAX_CANDIDATES), GOOD_REFINE_ARENA_BYTES), \
    GOOD_TRACK_MAX_DETS)

/** @brief Defaults: the paper's matching and refine weights, KITTI-like score maps. */
good_status_t good_fuser_config_default_checked(good_fuser_config_t *cfg, size_t config_bytes, uint32_t abi_fp);
#define good_fuser_config_default(cfg) \
    good_fuser_config_default_checked((cfg), sizeof(good_fuser_config_t), GOOD_ABI_FP_FUSER)

/**
 * @brief Check config and calibration; set up the stages. The config is kept by pointer.
 * @return GOOD_OK; GOOD_ERR_RANGE for a camera with a non-finite value, a singular P, a size <= 0, or an
 *         extrinsic R that is not a rotation (R R^T = I within 1e-3, det R > 0); GOOD_ERR_INVAL,
 *         GOOD_ERR_CAPACITY for the config (GOOD_ERR_INVAL too when ground_plane differs from ground.plane);
 *         GOOD_ERR_ABI, nothing written, when the caller was compiled with other capacities (GOOD_ABI_FP_CORE)
 */
good_status_t good_fuser_init_checked(good_fuser_t *f, const good_fuser_config_t *cfg, const good_calib_t *calib,
                                      size_t state_bytes, uint32_t abi_fp);
#define good_fuser_init(f, cfg, calib) \
    good_fuser_init_checked((f), (cfg), (calib), sizeof(good_fuser_t), GOOD_ABI_FP_FUSER)

/** @brief Workspace bytes for the ground grid and the add stage's point buffers (0: bad config). */
size_t good_fuser_workspace_bytes(const good_fuser_config_t *cfg);

/**
 * @brief Give the fuser its workspace (after init; float-aligned, at least
 *        good_fuser_workspace_bytes). Without one, the ground is the plane and
 *        nothing is added.
 */
good_status_t good_fuser_set_workspace(good_fuser_t *f, void *ws, size_t bytes);

/** @brief Release the stages (no heap is involved; this just invalidates the state). */
void good_fuser_deinit(good_fuser_t *f);

/**
 * @brief Fuse one frame.
 * @param[out] out,out_cap,n_out  fused objects (refined first, then kept, then added), LiDAR frame
 * @param[out] stats              counters of this frame (may be NULL)
 * @return GOOD_OK; GOOD_NOTE_TRUNCATED when something was over capacity (counted);
 *         GOOD_ERR_INVAL for NULL / not initialised.
 */
good_status_t good_fuser_step(good_fuser_t *f, const good_frame_t *in, good_object_t *out, size_t out_cap,
                              size_t *n_out, good_fuser_stats_t *stats);

/** What good_fuser_track_step made of one frame. */
typedef struct good_fuser_track_result {
    const good_object_t *objs; /**< the frame's final objects: `tracked` when the tracker ran, else `fused` */
    size_t n_objs;             /**< their number */
    size_t n_fused;            /**< the fuser's objects (in `fused`), the tracker's input */
    good_status_t fuse_status; /**< good_fuser_step's status (< 0: nothing fused, the tracker not stepped) */
    good_status_t track_status; /**< good_track_step's status; GOOD_OK when it did not run */
    bool tracked;              /**< the tracker ran and succeeded: objs are its output */
    int64_t t_track_us;        /**< the tracker's time by the fuser's clock_us (0 without a clock) */
} good_fuser_track_result_t;

/**
 * @brief One frame through the fuser, then (tracker not NULL) the tracker, whose boxes replace their
 *        detections: the glue every application runs (good-kitti, good-replay, good-node, the soak, the
 *        fuzzer), in one place. No heap, no I/O.
 *
 * A fuser error leaves nothing for the frame (n_objs 0) and does not step the tracker. A tracker error
 * leaves the fused objects as the frame's output (the detections are not lost) and is returned.
 * @param[in,out] f        initialised fuser
 * @param[in,out] tracker  initialised tracker, or NULL for none
 * @param[in] in           the frame (its t_us is the tracker's time)
 * @param[in] T_fixed_lidar the sensor's pose in a fixed frame for the tracker, or NULL (sensor frame)
 * @param[out] fused,fused_cap       the fuser's objects
 * @param[out] tracked,tracked_cap   the tracker's objects (unused when tracker is NULL)
 * @param[out] res         what became of the frame
 * @param[out] fstats,tstats optional counters of each (NULL: none; tstats zeroed when the tracker did not run)
 * @return the first error (fuser, then tracker), else the fuser's note, else the tracker's; GOOD_ERR_INVAL
 *         for a NULL f, in or res.
 */
good_status_t good_fuser_track_step(good_fuser_t *f, good_track_state_t *tracker, const good_frame_t *in,
                                    const good_pose3_t *T_fixed_lidar, good_object_t *fused, size_t fused_cap,
                                    good_object_t *tracked, size_t tracked_cap, good_fuser_track_result_t *res,
                                    good_fuser_stats_t *fstats, good_track_stats_t *tstats);

/** @brief The 3x4 matrix taking LiDAR points to pixels: P * [R | t]. */
void good_camera_matrix(const good_camera_t *cam, float M_img_lidar[12]);

/**
 * @brief The accounting identities of the file comment (and n_out = refined + matched-unrefined +
 *        refine-skipped + kept + added) hold for s: what replay --check, the fuzzers and a deployment's
 *        self-check test. Pure, no side effect.
 */
bool good_fuser_stats_consistent(const good_fuser_stats_t *s);

/** @brief Normalise a raw score. */
float good_score_normalise(const good_score_map_t *m, float raw);

#ifdef __cplusplus
}
#endif
#endif /* GOOD_FUSER_H */
