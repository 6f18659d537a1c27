/* SPDX-License-Identifier: MIT */
/*
 * The configuration table and its text format (good_conf.h). One table: the parser finds a key in it,
 * checks the value against its range and stores it at the field's offset; the printer walks it in order;
 * the docs (docs/CONFIG.md) are printed from it. The structs are only seen through offsetof, so this
 * file needs the headers of io_lcm and io_can but not their code.
 */
#include "good/good_conf.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "good/good_can.h"
#include "good/good_fuser.h"
#include "good/good_lcm.h"
#include "good/good_track.h"
#include "good_core_internal.h"

#define PI_F 3.14159265358979
#define BIG 1e12 /* "no upper bound" of a float or a 64-bit time */

static const char *const k_match_mode[] = {"mutual", "one-sided"};
static const char *const k_score_kind[] = {"linear", "logistic"};
static const char *const k_score_fuse[] = {"lidar", "noisy-or", "mean", "boost"};
static const char *const k_multicam[] = {"best", "both"};
static const char *const k_add_mode[] = {"paper", "both", "none"};
static const char *const k_metric[] = {"iou", "giou", "dist"};
static const char *const k_assign[] = {"greedy", "hungarian"};
static const char *const k_box[] = {"detection", "filtered"};
static const char *const k_rescore[] = {"mix", "raise", "noisy-or", "raise-max"};
static const char *const k_layout[] = {"classic", "fd"};
static const char *const k_kitti_classes[] = {"Car", "Pedestrian", "Cyclist"};

#define NN(a) (uint16_t)(sizeof(a) / sizeof((a)[0]))
/* class ids a uint32_t class set (GOOD_CONF_MASK) can hold */
#define MASK_BITS ((GOOD_MAX_CLASSES) < 32 ? (unsigned)(GOOD_MAX_CLASSES) : 32u)
#define FSZ(S, f) (uint8_t)sizeof(((S *)0)->f)

/* a scalar (or vector of n) field f of struct S */
#define KEY(name, G, S, f, type, n, fl, lo, hi, unit, doc) \
    {name, G, type, GOOD_CONF_ONE, n, (uint8_t)(FSZ(S, f) / (n)), fl, 0, offsetof(S, f), 0, lo, hi, NULL, unit, doc}
#define KENUM(name, G, S, f, names, doc) \
    {name, G, GOOD_CONF_ENUM, GOOD_CONF_ONE, 1, FSZ(S, f), 0, NN(names), offsetof(S, f), 0, 0, (double)(NN(names) - 1), names, "", doc}
/* element [c] of an array field f[GOOD_MAX_CLASSES] (of n values each) */
#define KCLS(name, G, S, f, type, n, fl, lo, hi, unit, doc) \
    {name, G, type, GOOD_CONF_PER_CLASS, n, (uint8_t)(FSZ(S, f) / GOOD_MAX_CLASSES / (n)), fl, 0, offsetof(S, f), \
     FSZ(S, f) / GOOD_MAX_CLASSES, lo, hi, NULL, unit, doc}
/* field f of good_track_class_config_t, per class */
#define TCLS(name, f, type, fl, lo, hi, unit, doc) \
    {"track.cls.*." name, GOOD_CONF_TRACK, type, GOOD_CONF_PER_CLASS, 1, FSZ(good_track_class_config_t, f), fl, 0, \
     offsetof(good_track_config_t, cls) + offsetof(good_track_class_config_t, f), sizeof(good_track_class_config_t), \
     lo, hi, NULL, unit, doc}
#define TCLSENUM(name, f, names, doc) \
    {"track.cls.*." name, GOOD_CONF_TRACK, GOOD_CONF_ENUM, GOOD_CONF_PER_CLASS, 1, FSZ(good_track_class_config_t, f), \
     0, NN(names), offsetof(good_track_config_t, cls) + offsetof(good_track_class_config_t, f), \
     sizeof(good_track_class_config_t), 0, (double)(NN(names) - 1), names, "", doc}

#define F GOOD_CONF_FLOAT
#define I GOOD_CONF_INT
#define B GOOD_CONF_BOOL
#define LO GOOD_CONF_LO_OPEN
#define HI GOOD_CONF_HI_OPEN
#define FU GOOD_CONF_FUSER
#define TR GOOD_CONF_TRACK
#define CO GOOD_CONF_COLLECTOR
#define CA GOOD_CONF_CAN
typedef good_fuser_config_t fc_t;
typedef good_track_config_t tc_t;
typedef good_lcm_collector_config_t cc_t;
typedef good_can_config_t kc_t;

static const good_conf_key_t k_keys[] = {
    /* ---- fuser: stages on / off ---- */
    KEY("fuser.enable_match", FU, fc_t, enable_match, B, 1, 0, 0, 1, "", "match 3D to 2D boxes (false: every valid 3D box passes, the baseline)"),
    KEY("fuser.enable_refine", FU, fc_t, enable_refine, B, 1, 0, 0, 1, "", "refine matched boxes"),
    KEY("fuser.enable_kod", FU, fc_t, enable_kod, B, 1, 0, 0, 1, "", "keep-or-delete: delete weak unmatched 3D boxes"),
    KEY("fuser.enable_add", FU, fc_t, enable_add, B, 1, 0, 0, 1, "", "add cuboids for unmatched 2D boxes"),
    KEY("fuser.enable_ground", FU, fc_t, enable_ground, B, 1, 0, 0, 1, "", "build the ground grid from the points (false: the plane)"),
    /* ---- match ---- */
    KENUM("fuser.match.mode", FU, fc_t, match.mode, k_match_mode, "matching rule (the paper's mutual-sided model, or nearest neighbour from 3D)"),
    KEY("fuser.match.alpha", FU, fc_t, match.alpha, F, 1, LO, 0, 100, "", "distance exponent a of eq. 3-4"),
    KEY("fuser.match.min_dist_px", FU, fc_t, match.min_dist_px, F, 1, LO, 0, 1e6, "px", "distances below this count as this"),
    KEY("fuser.match.gate_rel", FU, fc_t, match.gate_rel, F, 1, 0, -1, 1e6, "", "gate: distance <= gate_rel x 2D box diagonal; <= 0 off"),
    KEY("fuser.match.gate_iou", FU, fc_t, match.gate_iou, F, 1, 0, -1, 1, "", "gate: IoU(projected rect, 2D box) >= gate_iou; <= 0 off"),
    KEY("fuser.match.norm_per_class", FU, fc_t, match.norm_per_class, B, 1, 0, 0, 1, "", "normalise within each class (false: over every box, the paper)"),
    /* ---- refine ---- */
    KEY("fuser.refine.w_iou3d", FU, fc_t, refine.w_iou3d, F, 1, 0, 0, 1e6, "", "weight of 1 - IoU3D with the detection"),
    KEY("fuser.refine.w_iou2d", FU, fc_t, refine.w_iou2d, F, 1, 0, 0, 1e6, "", "weight of 1 - IoU2D with the 2D box"),
    KEY("fuser.refine.w_ratio", FU, fc_t, refine.w_ratio, F, 1, 0, 0, 1e6, "", "weight of the shape prior |l/w - mu|"),
    KEY("fuser.refine.w_ground", FU, fc_t, refine.w_ground, F, 1, 0, 0, 1e6, "1/m", "weight of |z - h/2 - z_ground|"),
    KCLS("fuser.refine.mu_lw.*", FU, fc_t, refine.mu_lw, F, 1, 0, 0, 1e3, "", "length/width prior per class (0: none)"),
    KEY("fuser.refine.bound_xy_m", FU, fc_t, refine.bound_xy_m, F, 1, LO, 0, 1e3, "m", "|dx|, |dy| bound"),
    KEY("fuser.refine.bound_z_m", FU, fc_t, refine.bound_z_m, F, 1, LO, 0, 1e3, "m", "|dz| bound"),
    KEY("fuser.refine.bound_size_rel", FU, fc_t, refine.bound_size_rel, F, 1, LO, 0, 0.9, "", "|dl/l|, |dw/w|, |dh/h| bound"),
    KEY("fuser.refine.bound_yaw_rad", FU, fc_t, refine.bound_yaw_rad, F, 1, LO, 0, PI_F, "rad", "|dyaw| bound"),
    KEY("fuser.refine.step_rel", FU, fc_t, refine.step_rel, F, 1, LO, 0, 1, "", "BOBYQA's initial step, fraction of each bound"),
    KEY("fuser.refine.xtol_rel", FU, fc_t, refine.xtol_rel, F, 1, 0, 0, 1, "", "stop when the scaled step is below this"),
    KEY("fuser.refine.maxeval", FU, fc_t, refine.maxeval, I, 1, 0, 6, 5000, "", "objective evaluations per box (at least 2n+2)"),
    KEY("fuser.refine.var_mask", FU, fc_t, refine.var_mask, I, 1, 0, 1, 127, "", "refined variables: bits x 1, y 2, z 4, l 8, w 16, h 32, yaw 64 (at least 2)"),
    KEY("fuser.refine.w_near", FU, fc_t, refine.w_near, F, 1, LO, 0, 1e3, "m", "near plane of the projection"),
    KEY("fuser.refine.ratio_tol", FU, fc_t, refine.ratio_tol, F, 1, 0, 0, 1e3, "", "dead zone of the shape prior"),
    KEY("fuser.refine_on_plane", FU, fc_t, refine_on_plane, B, 1, 0, 0, 1, "", "frames without a grid: ground term against the plane"),
    KEY("fuser.refine_gate_iou2d_min", FU, fc_t, refine_gate_iou2d_min, F, 1, 0, 0, 1, "", "refine only where IoU(projection, 2D box) >= this"),
    KEY("fuser.refine_gate_iou2d_max", FU, fc_t, refine_gate_iou2d_max, F, 1, LO, 0, 1, "", "... and < this (1: off)"),
    KEY("fuser.refine_gate_border_px", FU, fc_t, refine_gate_border_px, F, 1, 0, -1e6, 1e6, "px", "... and the 2D box further than this from the border (< 0: off)"),
    KEY("fuser.max_refine", FU, fc_t, max_refine, I, 1, 0, 0, GOOD_MAX_BOXES_3D, "", "refined boxes per frame (highest 3D scores first)"),
    /* ---- ground ---- */
    KEY("fuser.ground.x_min", FU, fc_t, ground.x_min, F, 1, 0, -1e4, 1e4, "m", "grid area along x, from"),
    KEY("fuser.ground.x_max", FU, fc_t, ground.x_max, F, 1, 0, -1e4, 1e4, "m", "... to"),
    KEY("fuser.ground.y_min", FU, fc_t, ground.y_min, F, 1, 0, -1e4, 1e4, "m", "grid area along y, from"),
    KEY("fuser.ground.y_max", FU, fc_t, ground.y_max, F, 1, 0, -1e4, 1e4, "m", "... to"),
    KEY("fuser.ground.cell_m", FU, fc_t, ground.cell_m, F, 1, LO, 0, 1e3, "m", "cell size"),
    KEY("fuser.ground.z_min", FU, fc_t, ground.z_min, F, 1, 0, -1e3, 1e3, "m", "ground candidates: z from"),
    KEY("fuser.ground.z_max", FU, fc_t, ground.z_max, F, 1, 0, -1e3, 1e3, "m", "... to"),
    KEY("fuser.ground.max_slope", FU, fc_t, ground.max_slope, F, 1, LO, 0, 1e3, "m/m", "rise per metre over the lowest cell near it"),
    KEY("fuser.ground.step_tol_m", FU, fc_t, ground.step_tol_m, F, 1, 0, 0, 1e3, "m", "extra height above the neighbourhood (kerbs)"),
    KEY("fuser.ground.plane", FU, fc_t, ground.plane, F, 3, 0, -1e4, 1e4, "m, m/m, m/m", "fallback plane z = c0 + c1 x + c2 y (LiDAR frame); KITTI: -1.73 0 0"),
    KEY("fuser.ground.fill_passes", FU, fc_t, ground.fill_passes, I, 1, 0, 0, 64, "cells", "empty cells take the nearest ground cell within this"),
    KEY("fuser.ground.clear_radius_cells", FU, fc_t, ground.clear_radius_cells, I, 1, 0, 1, 16, "cells", "neighbourhood of the slope check"),
    KEY("fuser.ground_view_margin_m", FU, fc_t, ground_view_margin_m, F, 1, 0, -1e4, 1e4, "m", "the grid takes points within the cameras' view grown by this and its reach (< 0: the whole grid)"),
    KEY("fuser.ground_plane", FU, fc_t, ground_plane, F, 3, 0, -1e4, 1e4, "m, m/m, m/m", "second copy of fuser.ground.plane: must equal it"),
    /* ---- add ---- */
    KCLS("fuser.add.size_prior.*", FU, fc_t, add.size_prior, F, 3, 0, 0, 1e3, "m", "l w h prior per class (l = 0: never added)"),
    KCLS("fuser.add.min_score_2d.*", FU, fc_t, add.min_score_2d, F, 1, 0, 0, 1, "", "normalised 2D score below which a box is not added"),
    KEY("fuser.add.min_height_px", FU, fc_t, add.min_height_px, F, 1, 0, 0, 1e6, "px", "2D boxes lower than this are not added"),
    KEY("fuser.add.explained_iou", FU, fc_t, add.explained_iou, F, 1, LO, 0, 1, "", "a 2D box covered this much by a projected output box is explained"),
    KEY("fuser.add.nonground_m", FU, fc_t, add.nonground_m, F, 1, LO, 0, 1e3, "m", "a point this high above the ground is non-ground"),
    KEY("fuser.add.step_m", FU, fc_t, add.step_m, F, 1, LO, 0, 1e3, "m", "sweep step dd"),
    KEY("fuser.add.ground_radius_m", FU, fc_t, add.ground_radius_m, F, 1, 0, 0, 1e3, "m", "radius r of the mean ground height after the sweep"),
    KEY("fuser.add.max_range_m", FU, fc_t, add.max_range_m, F, 1, LO, 0, 1e4, "m", "a ground hit farther than this is the horizon"),
    KEY("fuser.add.dup_shrink", FU, fc_t, add.dup_shrink, F, 1, LO, 0, 1, "", "size scale of the duplicate test"),
    KEY("fuser.add.score_scale", FU, fc_t, add.score_scale, F, 1, 0, 0, 1, "", "added score = this x normalised 2D score"),
    KEY("fuser.add.max_points", FU, fc_t, add.max_points, I, 1, 0, 8, 8192, "", "frustum points kept per candidate"),
    KEY("fuser.add.min_points", FU, fc_t, add.min_points, I, 1, 0, 0, 65535, "", "fewer non-ground frustum points: not added"),
    KEY("fuser.add.n_yaw", FU, fc_t, add.n_yaw, I, 1, 0, 1, 64, "", "yaw samples over [0, pi)"),
    KEY("fuser.add.n_steps", FU, fc_t, add.n_steps, I, 1, 0, 1, 200, "", "sweep steps N"),
    KENUM("fuser.add.mode", FU, fc_t, add.mode, k_add_mode, "sweep: Algorithm 1, both ways, or none"),
    KEY("fuser.add.camera_only", FU, fc_t, add.camera_only, B, 1, 0, 0, 1, "", "add without LiDAR support too (score halved)"),
    KEY("fuser.add.reseat_z", FU, fc_t, add.reseat_z, B, 1, 0, 0, 1, "", "each sweep step on the ground under it (false: Algorithm 1)"),
    KEY("fuser.add.bottom_margin_px", FU, fc_t, add.bottom_margin_px, F, 1, 0, -1e6, 1e6, "px", "bottom edge this near the image bottom: depth from the points (< 0: off)"),
    KEY("fuser.add.trunc_quantile", FU, fc_t, add.trunc_quantile, F, 1, 0, 0, 1, "", "that quantile of the frustum points' distance"),
    KEY("fuser.add.yaw_points", FU, fc_t, add.yaw_points, I, 1, 0, 0, 255, "", "yaw fitted to the points in this many steps (0: off)"),
    KEY("fuser.add.ccd_max_iterations", FU, fc_t, add.ccd_max_iterations, I, 1, 0, 1, 65535, "", "libccd GJK iteration bound"),
    /* ---- scores, keep-or-delete, limits ---- */
    KEY("fuser.max_points", FU, fc_t, max_points, I, 1, 0, 1, 4294967295.0, "", "points used per frame (more: subsampled)"),
    KCLS("fuser.kod_threshold.*", FU, fc_t, kod_threshold, F, 1, 0, 0, 1, "", "delete an unmatched box below this normalised score"),
    KEY("fuser.kod_min_height_px", FU, fc_t, kod_min_height_px, F, 1, 0, 0, 1e6, "px", "... only where its projection is at least this high"),
    KEY("fuser.kod_max_occlusion", FU, fc_t, kod_max_occlusion, F, 1, 0, 0, 1, "", "... and at most this share of it is covered by nearer matched boxes"),
    KENUM("fuser.score3d.kind", FU, fc_t, score3d.kind, k_score_kind, "raw 3D score -> [0, 1]: clamp((s - offset) / scale) or logistic"),
    KEY("fuser.score3d.offset", FU, fc_t, score3d.offset, F, 1, 0, -BIG, BIG, "raw score", "the map's offset"),
    KEY("fuser.score3d.scale", FU, fc_t, score3d.scale, F, 1, LO, 0, BIG, "raw score", "the map's scale"),
    KENUM("fuser.score2d.kind", FU, fc_t, score2d.kind, k_score_kind, "raw 2D score -> [0, 1]"),
    KEY("fuser.score2d.offset", FU, fc_t, score2d.offset, F, 1, 0, -BIG, BIG, "raw score", "the map's offset"),
    KEY("fuser.score2d.scale", FU, fc_t, score2d.scale, F, 1, LO, 0, BIG, "raw score", "the map's scale"),
    KENUM("fuser.score_fuse", FU, fc_t, score_fuse, k_score_fuse, "a refined object's score from s3 and s2"),
    KEY("fuser.score_boost", FU, fc_t, score_boost, F, 1, 0, 0, 1, "", "boost: s3 + boost (1 - s3) s2"),
    KENUM("fuser.multicam", FU, fc_t, multicam, k_multicam, "a box matched in several cameras: the best pair, or every pair"),
    KEY("fuser.w_near_m", FU, fc_t, w_near_m, F, 1, LO, 0, 1e3, "m", "near plane"),
    KEY("fuser.image_margin_px", FU, fc_t, image_margin_px, F, 1, 0, -1e6, 1e6, "px", "a 3D box is a candidate when its centre projects within the image grown by this"),
    KEY("fuser.max_boxes_3d", FU, fc_t, max_boxes_3d, I, 1, 0, 1, GOOD_MAX_BOXES_3D, "", "3D boxes per frame (the highest scores)"),
    KEY("fuser.max_boxes_2d", FU, fc_t, max_boxes_2d, I, 1, 0, 1, GOOD_MAX_BOXES_2D, "", "2D boxes per camera and frame"),
    /* ---- tracker, per class ---- */
    TCLSENUM("metric", metric, k_metric, "affinity: 3D IoU, 3D GIoU or minus the centre distance"),
    TCLSENUM("assign", assign, k_assign, "assignment"),
    TCLS("threshold", threshold, F, 0, -1e4, 1, "", "a pair is kept when affinity >= this"),
    TCLS("gate_m", gate_m, F, LO, 0, 1e4, "m", "pairs farther apart (BEV) get the metric's floor"),
    TCLS("fallback_m", fallback_m, F, 0, 0, 1e4, "m", "unmatched track and detection closer than this are paired (0: off)"),
    TCLS("min_hits", min_hits, I, 0, 1, 255, "", "detections before a track is confirmed"),
    TCLS("max_age", max_age, I, 0, 1, 255, "frames", "missed frames after which a track dies"),
    TCLS("tentative_score_scale", tentative_score_scale, F, 0, 0, 1, "", "score factor of an unconfirmed track's detection"),
    TCLS("confirm_score", confirm_score, F, 0, 0, BIG, "", "one detection this strong confirms (> 1: off)"),
    TCLS("emit_coast_frames", emit_coast_frames, I, 0, 0, 255, "frames", "a confirmed track missed up to this many frames is emitted"),
    TCLSENUM("box_output", box_output, k_box, "box of a matched confirmed track"),
    TCLS("coast_min_hits", coast_min_hits, I, 0, 1, 65535, "", "... only with at least this many hits"),
    TCLS("max_speed_mps", max_speed_mps, F, 0, 0, 1e4, "m/s", "speed gate and limit (0: off)"),
    TCLS("vel_min_hits", vel_min_hits, I, 0, 2, 255, "", "velocity valid from this many detections"),
    TCLS("size_avg", size_avg, I, 0, 0, 2, "", "output size: 0 the detection's, 1 the mean l w h, 2 the mean l w"),
    TCLS("rescore_w", rescore_w, F, 0, 0, 1, "", "temporal re-scoring weight (0: the detection's score)"),
    TCLS("rescore_hits", rescore_hits, I, 0, 1, 255, "", "hits at which the track score counts in full"),
    TCLSENUM("rescore_mode", rescore_mode, k_rescore, "how the track score enters"),
    TCLS("p0_vel_m2s2", p0_vel_m2s2, F, 0, 0, BIG, "(m/s)^2", "initial velocity variance of the class (0: track.p0_vel_m2s2)"),
    /* ---- tracker ---- */
    KEY("track.max_tracks", TR, tc_t, max_tracks, I, 1, 0, 1, GOOD_MAX_TRACKS, "", "run-time limit of tracks"),
    KEY("track.coast_decay", TR, tc_t, coast_decay, F, 1, 0, 0, 1, "", "score factor per missed frame of a coasting track"),
    KEY("track.max_gap_s", TR, tc_t, max_gap_s, F, 1, LO, 0, BIG, "s", "a time step above this resets the tracks"),
    KEY("track.gate_slack_m", TR, tc_t, gate_slack_m, F, 1, 0, 0, 1e4, "m", "noise on top of max_speed_mps x elapsed"),
    KEY("track.ego_speed_max_mps", TR, tc_t, ego_speed_max_mps, F, 1, 0, 0, 1e4, "m/s", "without a pose: added to the speed gate"),
    KEY("track.p0_pos_m2", TR, tc_t, p0_pos_m2, F, 1, LO, 0, BIG, "m^2", "initial variance of x, y, z"),
    KEY("track.p0_yaw_rad2", TR, tc_t, p0_yaw_rad2, F, 1, LO, 0, BIG, "rad^2", "initial variance of yaw"),
    KEY("track.p0_size_m2", TR, tc_t, p0_size_m2, F, 1, LO, 0, BIG, "m^2", "initial variance of l, w, h"),
    KEY("track.p0_vel_m2s2", TR, tc_t, p0_vel_m2s2, F, 1, LO, 0, BIG, "(m/s)^2", "initial variance of the velocity"),
    KEY("track.q_pos_m2_per_s", TR, tc_t, q_pos_m2_per_s, F, 1, 0, 0, BIG, "m^2/s", "process noise of x, y, z"),
    KEY("track.q_yaw_rad2_per_s", TR, tc_t, q_yaw_rad2_per_s, F, 1, 0, 0, BIG, "rad^2/s", "process noise of yaw"),
    KEY("track.q_size_m2_per_s", TR, tc_t, q_size_m2_per_s, F, 1, 0, 0, BIG, "m^2/s", "process noise of l, w, h"),
    KEY("track.q_vel_m2s2_per_s", TR, tc_t, q_vel_m2s2_per_s, F, 1, 0, 0, BIG, "(m/s)^2/s", "process noise of the velocity"),
    KEY("track.r_pos_m2", TR, tc_t, r_pos_m2, F, 1, LO, 0, BIG, "m^2", "measurement variance of x, y, z"),
    KEY("track.r_yaw_rad2", TR, tc_t, r_yaw_rad2, F, 1, LO, 0, BIG, "rad^2", "measurement variance of yaw"),
    KEY("track.r_size_m2", TR, tc_t, r_size_m2, F, 1, LO, 0, BIG, "m^2", "measurement variance of l, w, h"),
    /* ---- frame assembly (LCM) ---- */
    KEY("collector.n_cameras", CO, cc_t, n_cameras, I, 1, 0, 0, GOOD_MAX_CAMERAS, "", "cameras expected per frame"),
    KEY("collector.window_us", CO, cc_t, window_us, I, 1, 0, 0, BIG, "us", "a 2D message belongs to a sweep within this"),
    {"collector.cam_offset_us.*", CO, I, GOOD_CONF_PER_CAMERA, 1, FSZ(cc_t, cam_offset_us[0]), 0, 0,
     offsetof(cc_t, cam_offset_us), FSZ(cc_t, cam_offset_us[0]), -BIG, BIG, NULL, "us", "per-camera offset added to t_2d"},
    KEY("collector.timeout_us", CO, cc_t, timeout_us, I, 1, LO, 0, BIG, "us", "a frame is fused this long after its 3D message"),
    KEY("collector.n_slots", CO, cc_t, n_slots, I, 1, 0, 1, GOOD_LCM_MAX_SLOTS, "", "pending frames"),
    KEY("collector.max_points", CO, cc_t, max_points, I, 1, 0, 0, (double)GOOD_LCM_MAX_CHUNKS * GOOD_LCM_CHUNK_POINTS, "", "points kept per scan"),
    KEY("collector.resync_us", CO, cc_t, resync_us, I, 1, 0, 0, BIG, "us", "a 3D message older by more is a clock jump (0: never)"),
    /* ---- CAN output ---- */
    KENUM("can.layout", CA, kc_t, layout, k_layout, "classic CAN (8-byte messages) or CAN FD"),
    KEY("can.base_id", CA, kc_t, base_id, I, 1, 0, 0, 0x7FB, "", "11-bit id of the header; objects use base_id + 1..4"),
    KEY("can.max_objects", CA, kc_t, max_objects, I, 1, 0, 1, GOOD_CAN_MAX_OBJECTS, "", "objects per frame"),
    KEY("can.period_us", CA, kc_t, period_us, I, 1, 0, 0, 4294967295.0, "us", "minimum time between encoded frames (0: every frame)"),
};

/* Point-GNN's raw scores are about 0..160. Chosen by leave-one-sequence-out folds on the dev sequences
 * (crossval.py --family joint-pointgnn, 9 of 11 folds; docs/EVALUATION.md): refine only where the 2D box
 * disagrees with the projection (IoU < 0.9) and is off the border, no keep-or-delete, the score
 * s3 + 0.95 (1 - s3) s2. Noisy-OR (in-sample best pooled) lost on 5 of the 11 sequences. The second joint
 * pass (--family joint-refine, all 11 folds): a trust region for a precise detector (half the position and
 * yaw bounds, sizes within 10 %); the match gate at 0.3 is the library's default. Its files: Car only,
 * rotation_y off by pi (det3d.*: keys of the KITTI tools, fuse_cli.h; a program without them ignores them).
 * PointRCNN's settings are the library defaults (no section). */
const char good_conf_builtin[] =
    "detector.pointgnn.fuser.score3d.kind = logistic\n"
    "detector.pointgnn.fuser.score3d.offset = 25      # about the median raw score: 0.5\n"
    "detector.pointgnn.fuser.score3d.scale = 20       # the 90th percentile (95) maps to 0.97\n"
    "detector.pointgnn.fuser.score_fuse = boost\n"
    "detector.pointgnn.fuser.score_boost = 0.95\n"
    "detector.pointgnn.fuser.enable_kod = false\n"
    "detector.pointgnn.fuser.kod_threshold.Car = 0.3  # with --kod: the threshold measured for it\n"
    "detector.pointgnn.fuser.refine_gate_iou2d_max = 0.9\n"
    "detector.pointgnn.fuser.refine_gate_border_px = 2\n"
    "detector.pointgnn.fuser.refine.bound_xy_m = 0.5\n"
    "detector.pointgnn.fuser.refine.bound_yaw_rad = 0.15\n"
    "detector.pointgnn.fuser.refine.bound_size_rel = 0.1\n"
    "detector.pointgnn.det3d.classes = Car\n"
    "detector.pointgnn.det3d.format = pointgnn\n";

const good_conf_key_t *good_conf_keys(size_t *n)
{
    if (n != NULL) {
        *n = sizeof k_keys / sizeof k_keys[0];
    }
    return k_keys;
}

good_status_t good_conf_init_checked(good_conf_t *c, size_t state_bytes, uint32_t abi_fp)
{
    GOOD_ABI_CHECK(state_bytes, sizeof(good_conf_t), abi_fp, GOOD_ABI_FP_CORE);
    if (c == NULL) {
        return GOOD_ERR_INVAL;
    }
    (void)memset(c, 0, sizeof *c);
    c->class_names = k_kitti_classes;
    c->n_class_names = NN(k_kitti_classes);
    return GOOD_OK;
}

/* ------------------------------------------------------------------ errors */
/* Appends s to the NUL-terminated dst of cap bytes (cut where it does not fit). */
static void cat(char *dst, size_t cap, const char *s)
{
    size_t l = strlen(dst), n = strlen(s);
    if (l + 1u >= cap) {
        return;
    }
    if (n > cap - l - 1u) {
        n = cap - l - 1u;
    }
    (void)memcpy(dst + l, s, n);
    dst[l + n] = '\0';
}

/* errmsg = "line N: LABEL: a b c" (the parts that are not NULL); returns st. */
static good_status_t fail(good_conf_t *c, good_status_t st, const char *label, const char *a, const char *b,
                          const char *d)
{
    c->errmsg[0] = '\0';
    if (c->line > 0u) {
        char num[24];
        (void)snprintf(num, sizeof num, "line %lu: ", (unsigned long)c->line);
        cat(c->errmsg, sizeof c->errmsg, num);
    }
    cat(c->errmsg, sizeof c->errmsg, label);
    cat(c->errmsg, sizeof c->errmsg, ": ");
    cat(c->errmsg, sizeof c->errmsg, a);
    if (b != NULL) cat(c->errmsg, sizeof c->errmsg, b);
    if (d != NULL) cat(c->errmsg, sizeof c->errmsg, d);
    return st;
}

/* ------------------------------------------------------------------ key lookup */
static bool span_eq(const char *s, size_t n, const char *z)
{
    return strlen(z) == n && strncmp(s, z, n) == 0;
}

/* The element of a `*` token: a class name or number, a camera number, or -1 for `*` (all); -2: none. */
static int rep_index(const good_conf_t *c, uint8_t rep, const char *s, size_t n)
{
    const int count = rep == GOOD_CONF_PER_CLASS ? GOOD_MAX_CLASSES : GOOD_MAX_CAMERAS;
    size_t i;
    int v = 0;
    if (n == 1u && s[0] == '*') {
        return -1;
    }
    if (rep == GOOD_CONF_PER_CLASS && c->class_names != NULL) {
        for (i = 0; i < c->n_class_names && i < (size_t)GOOD_MAX_CLASSES; i++) {
            if (c->class_names[i] != NULL && span_eq(s, n, c->class_names[i])) {
                return (int)i;
            }
        }
    }
    if (n == 0u || n > 3u) {
        return -2;
    }
    for (i = 0; i < n; i++) {
        if (s[i] < '0' || s[i] > '9') {
            return -2;
        }
        v = v * 10 + (s[i] - '0');
    }
    return v < count ? v : -2;
}

/* Finds the key of `name` (n chars): its entry and element (-1: every element; 0 for a single key). */
static const good_conf_key_t *find_key(const good_conf_t *c, const char *name, size_t n, int *elem)
{
    size_t t, i;
    for (t = 0; t < 2u; t++) {
        const good_conf_key_t *keys = t == 0u ? k_keys : c->user_keys;
        const size_t nk = t == 0u ? sizeof k_keys / sizeof k_keys[0] : c->n_user_keys;
        for (i = 0; keys != NULL && i < nk; i++) {
            const good_conf_key_t *k = &keys[i];
            const char *star = strchr(k->name, '*');
            if (star == NULL) {
                if (span_eq(name, n, k->name)) {
                    *elem = 0;
                    return k;
                }
            } else {
                const size_t pre = (size_t)(star - k->name), suf = strlen(star + 1);
                if (n > pre + suf && memcmp(name, k->name, pre) == 0 &&
                    memcmp(name + n - suf, star + 1, suf) == 0 &&
                    memchr(name + pre, '.', n - pre - suf) == NULL) {
                    const int e = rep_index(c, k->rep, name + pre, n - pre - suf);
                    if (e >= -1) {
                        *elem = e;
                        return k;
                    }
                }
            }
        }
    }
    return NULL;
}

/* ------------------------------------------------------------------ values */
static size_t rep_count(const good_conf_key_t *k)
{
    return k->rep == GOOD_CONF_PER_CLASS ? (size_t)GOOD_MAX_CLASSES : k->rep == GOOD_CONF_PER_CAMERA ? (size_t)GOOD_MAX_CAMERAS : 1u;
}

static bool in_range(const good_conf_key_t *k, double v)
{
    const bool lo_ok = (k->flags & GOOD_CONF_LO_OPEN) != 0u ? v > k->lo : v >= k->lo;
    const bool hi_ok = (k->flags & GOOD_CONF_HI_OPEN) != 0u ? v < k->hi : v <= k->hi;
    return lo_ok && hi_ok;
}

static void range_text(const good_conf_key_t *k, char *buf, size_t cap)
{
    (void)snprintf(buf, cap, "%c%.9g, %.9g%c", (k->flags & GOOD_CONF_LO_OPEN) != 0u ? '(' : '[', k->lo, k->hi,
                   (k->flags & GOOD_CONF_HI_OPEN) != 0u ? ')' : ']');
}

static void store_int(void *p, uint8_t size, long long v)
{
    switch (size) {
    case 1: { const uint8_t x = (uint8_t)v; (void)memcpy(p, &x, 1); break; }
    case 2: { const uint16_t x = (uint16_t)v; (void)memcpy(p, &x, 2); break; }
    case 4: { const uint32_t x = (uint32_t)v; (void)memcpy(p, &x, 4); break; }
    default: { const int64_t x = (int64_t)v; (void)memcpy(p, &x, 8); break; }
    }
}

static long long load_int(const void *p, uint8_t size, bool is_signed)
{
    switch (size) {
    case 1: { uint8_t x; (void)memcpy(&x, p, 1); return is_signed ? (long long)(int8_t)x : (long long)x; }
    case 2: { uint16_t x; (void)memcpy(&x, p, 2); return is_signed ? (long long)(int16_t)x : (long long)x; }
    case 4: { uint32_t x; (void)memcpy(&x, p, 4); return is_signed ? (long long)(int32_t)x : (long long)x; }
    default: { int64_t x; (void)memcpy(&x, p, 8); return (long long)x; }
    }
}

/* Parses one value token (NUL-terminated) of key k into out (NULL: check only). */
static good_status_t parse_one(good_conf_t *c, const good_conf_key_t *k, const char *tok, void *out,
                               const char *label)
{
    char rng[80];
    char *end = NULL;
    range_text(k, rng, sizeof rng);
    switch (k->type) {
    case GOOD_CONF_FLOAT: {
        /* strtof, not strtod then a cast: the float nearest the text, as a literal 0.95f is */
        float f;
        errno = 0;
        f = strtof(tok, &end);
        if (end == tok || *end != '\0' || !isfinite(f) || tok[0] == ' ' || tok[0] == '\t') {
            return fail(c, GOOD_ERR_INVAL, label, "'", tok, "' is not a number");
        }
        if (!in_range(k, (double)f)) {
            return fail(c, GOOD_ERR_RANGE, label, tok, " is outside ", rng);
        }
        if (out != NULL) {
            (void)memcpy(out, &f, sizeof f);
        }
        return GOOD_OK;
    }
    case GOOD_CONF_INT:
    case GOOD_CONF_ENUM: {
        long long v = 0;
        const bool hex = tok[0] == '0' && (tok[1] == 'x' || tok[1] == 'X');
        if (k->type == GOOD_CONF_ENUM) {
            uint16_t j;
            for (j = 0; j < k->n_names; j++) {
                if (strcmp(tok, k->names[j]) == 0) {
                    if (out != NULL) {
                        store_int(out, k->size, (long long)j);
                    }
                    return GOOD_OK;
                }
            }
        }
        if ((tok[0] == '-' || tok[0] == '+') && k->lo >= 0.0) {
            end = NULL;
        } else {
            errno = 0;
            v = strtoll(tok, &end, hex ? 16 : 10);
        }
        if (end == NULL || end == tok || *end != '\0' || errno == ERANGE || tok[0] == ' ') {
            if (k->type == GOOD_CONF_ENUM) {
                char names[120] = "' is not one of ";
                uint16_t j;
                for (j = 0; j < k->n_names; j++) {
                    cat(names, sizeof names, j ? "|" : "");
                    cat(names, sizeof names, k->names[j]);
                }
                return fail(c, GOOD_ERR_INVAL, label, "'", tok, names);
            }
            return fail(c, GOOD_ERR_INVAL, label, "'", tok, "' is not an integer");
        }
        if (!in_range(k, (double)v)) {
            return fail(c, GOOD_ERR_RANGE, label, tok, " is outside ", rng);
        }
        if (out != NULL) {
            store_int(out, k->size, v);
        }
        return GOOD_OK;
    }
    case GOOD_CONF_BOOL: {
        bool b;
        if (strcmp(tok, "true") == 0 || strcmp(tok, "1") == 0) b = true;
        else if (strcmp(tok, "false") == 0 || strcmp(tok, "0") == 0) b = false;
        else return fail(c, GOOD_ERR_INVAL, label, "'", tok, "' is not true or false");
        if (out != NULL) {
            (void)memcpy(out, &b, sizeof b);
        }
        return GOOD_OK;
    }
    case GOOD_CONF_STR: {
        const size_t n = strlen(tok);
        if (n + 1u > k->size) {
            (void)snprintf(rng, sizeof rng, "' is longer than %u characters", (unsigned)(k->size - 1u));
            return fail(c, GOOD_ERR_RANGE, label, "'", tok, rng);
        }
        if (out != NULL) {
            (void)memset(out, 0, k->size);
            (void)memcpy(out, tok, n);
        }
        return GOOD_OK;
    }
    default:
        return fail(c, GOOD_ERR_INVAL, label, "bad table entry", NULL, NULL);
    }
}

/* A class list "Car Pedestrian" (or "Car,Pedestrian"; "none": empty) into a bit mask. */
static good_status_t parse_mask(good_conf_t *c, const char *v, size_t n, uint32_t *mask, const char *label)
{
    size_t i = 0;
    *mask = 0;
    if (span_eq(v, n, "none")) {
        return GOOD_OK;
    }
    while (i < n) {
        size_t j;
        int id;
        while (i < n && (v[i] == ' ' || v[i] == '\t' || v[i] == ',')) i++;
        if (i >= n) break;
        for (j = i; j < n && v[j] != ' ' && v[j] != '\t' && v[j] != ','; j++) {
        }
        id = rep_index(c, GOOD_CONF_PER_CLASS, v + i, j - i);
        if (id < 0 || (unsigned)id >= MASK_BITS) {
            char tok[64];
            const size_t m = j - i < sizeof tok - 1u ? j - i : sizeof tok - 1u;
            (void)memcpy(tok, v + i, m);
            tok[m] = '\0';
            return fail(c, GOOD_ERR_INVAL, label, "'", tok, "' is not a class");
        }
        *mask |= 1u << id;
        i = j;
    }
    return GOOD_OK;
}

/* Sets (store) or checks (!store) key `key` (kn chars) to the value v (vn chars). */
static good_status_t set_span(good_conf_t *c, const char *key, size_t kn, const char *v, size_t vn,
                              const char *label_in, bool store)
{
    char label[96], tok[128];
    const good_conf_key_t *k;
    unsigned char tmp[8 * 3 + 256];
    int elem = 0;
    size_t e, e0, e1, i = 0, got = 0, ni;
    char *base;
    good_status_t st;
    (void)snprintf(label, sizeof label, "%.*s", (int)(kn < 90u ? kn : 90u), key);
    if (label_in != NULL) {
        (void)snprintf(label, sizeof label, "%s", label_in);
    }
    k = find_key(c, key, kn, &elem);
    if (k == NULL) {
        size_t j;
        for (j = 0; c->ignore_prefixes != NULL && c->ignore_prefixes[j] != NULL; j++) {
            const size_t pn = strlen(c->ignore_prefixes[j]);
            if (kn > pn && strncmp(key, c->ignore_prefixes[j], pn) == 0) {
                return GOOD_OK; /* another program's key */
            }
        }
        return fail(c, GOOD_ERR_INVAL, label, "unknown key", NULL, NULL);
    }
    if (vn == 0u) {
        return fail(c, GOOD_ERR_INVAL, label, "no value", NULL, NULL);
    }
    base = (char *)c->base[k->group];
    if (base == NULL) {
        store = false; /* a group this program does not have: checked, not stored */
    }
    if (k->type == GOOD_CONF_MASK) {
        uint32_t m;
        if ((st = parse_mask(c, v, vn, &m, label)) < 0) {
            return st;
        }
        (void)memcpy(tmp, &m, sizeof m);
        got = 1u;
    } else if (k->type == GOOD_CONF_STR) {
        if (vn >= sizeof tok || memchr(v, ' ', vn) != NULL || memchr(v, '\t', vn) != NULL) {
            return fail(c, GOOD_ERR_INVAL, label, "the value is not one word", NULL, NULL);
        }
        (void)memcpy(tok, v, vn);
        tok[vn] = '\0';
        if (strcmp(tok, "\"\"") == 0) {
            tok[0] = '\0'; /* "": the empty text */
        }
        if ((st = parse_one(c, k, tok, tmp, label)) < 0) {
            return st;
        }
        got = 1u;
    } else {
        /* n values separated by blanks or commas, each parsed into tmp */
        while (i < vn) {
            size_t j;
            while (i < vn && (v[i] == ' ' || v[i] == '\t' || v[i] == ',')) i++;
            if (i >= vn) break;
            for (j = i; j < vn && v[j] != ' ' && v[j] != '\t' && v[j] != ','; j++) {
            }
            if (got >= k->n) {
                (void)snprintf(tok, sizeof tok, "more than %u value%s", (unsigned)k->n, k->n > 1u ? "s" : "");
                return fail(c, GOOD_ERR_INVAL, label, tok, NULL, NULL);
            }
            if (j - i >= sizeof tok) {
                return fail(c, GOOD_ERR_INVAL, label, "a value is too long", NULL, NULL);
            }
            (void)memcpy(tok, v + i, j - i);
            tok[j - i] = '\0';
            if ((st = parse_one(c, k, tok, tmp + got * k->size, label)) < 0) {
                return st;
            }
            got++;
            i = j;
        }
        if (got != k->n) {
            (void)snprintf(tok, sizeof tok, "needs %u value%s", (unsigned)k->n, k->n > 1u ? "s" : "");
            return fail(c, GOOD_ERR_INVAL, label, tok, NULL, NULL);
        }
    }
    if (!store) {
        return GOOD_OK;
    }
    ni = rep_count(k);
    e0 = elem < 0 ? 0u : (size_t)elem;
    e1 = elem < 0 ? ni : (size_t)elem + 1u;
    for (e = e0; e < e1; e++) {
        (void)memcpy(base + k->offset + e * k->stride, tmp, (size_t)k->size * got);
    }
    return GOOD_OK;
}

good_status_t good_conf_set(good_conf_t *c, const char *key, const char *value, const char *label)
{
    GOOD_ASSERT_OR_RETURN(c != NULL && key != NULL && value != NULL, GOOD_ERR_INVAL);
    while (*value == ' ' || *value == '\t') value++;
    {
        size_t vn = strlen(value);
        while (vn > 0u && (value[vn - 1u] == ' ' || value[vn - 1u] == '\t')) vn--;
        c->line = 0;
        return set_span(c, key, strlen(key), value, vn, label, true);
    }
}

/* ------------------------------------------------------------------ text */
#define DET_PREFIX "detector."

static bool is_blank(char ch)
{
    return ch == ' ' || ch == '\t' || ch == '\r';
}

/* One pass over the lines: pass 0 sets the lines without a detector and checks the others; pass 1 sets
 * the selected detector's lines. */
static good_status_t parse_pass(good_conf_t *c, const char *text, size_t len, int pass)
{
    size_t p = 0;
    uint32_t line = 0;
    while (p < len) {
        const char *s = text + p, *eq, *hash, *nl;
        size_t n, kb, ke, vb, ve;
        good_status_t st;
        nl = memchr(s, '\n', len - p);
        n = nl != NULL ? (size_t)(nl - s) : len - p;
        p += n + 1u;
        line++;
        hash = memchr(s, '#', n);
        if (hash != NULL) {
            n = (size_t)(hash - s);
        }
        kb = 0;
        while (kb < n && is_blank(s[kb])) kb++;
        if (kb == n) {
            continue; /* blank or comment */
        }
        c->line = line;
        eq = memchr(s, '=', n);
        if (eq == NULL) {
            char what[64];
            (void)snprintf(what, sizeof what, "%.*s", (int)((n - kb) < 60u ? (n - kb) : 60u), s + kb);
            return fail(c, GOOD_ERR_INVAL, what, "not a 'key = value' line", NULL, NULL);
        }
        ke = (size_t)(eq - s);
        while (ke > kb && is_blank(s[ke - 1u])) ke--;
        vb = (size_t)(eq - s) + 1u;
        while (vb < n && is_blank(s[vb])) vb++;
        ve = n;
        while (ve > vb && is_blank(s[ve - 1u])) ve--;
        if (ke == kb || memchr(s + kb, ' ', ke - kb) != NULL || memchr(s + kb, '\t', ke - kb) != NULL) {
            return fail(c, GOOD_ERR_INVAL, "(key)", "a key is one word before '='", NULL, NULL);
        }
        if (ke - kb > strlen(DET_PREFIX) && strncmp(s + kb, DET_PREFIX, strlen(DET_PREFIX)) == 0) {
            const char *name = s + kb + strlen(DET_PREFIX);
            const char *dot = memchr(name, '.', (size_t)(s + ke - name));
            bool mine;
            if (dot == NULL || dot == name || dot + 1 >= s + ke) {
                char what[96];
                (void)snprintf(what, sizeof what, "%.*s", (int)((ke - kb) < 90u ? (ke - kb) : 90u), s + kb);
                return fail(c, GOOD_ERR_INVAL, what, "a detector line is detector.NAME.KEY", NULL, NULL);
            }
            mine = c->detector != NULL && span_eq(name, (size_t)(dot - name), c->detector);
            if (pass == 0 || mine) {
                char label[160];
                (void)snprintf(label, sizeof label, "%.*s", (int)((ke - kb) < 150u ? (ke - kb) : 150u), s + kb);
                st = set_span(c, dot + 1, (size_t)(s + ke - dot - 1), s + vb, ve - vb, label, pass == 1 && mine);
                if (st < 0) {
                    return st;
                }
            }
        } else if (pass == 0) {
            if ((st = set_span(c, s + kb, ke - kb, s + vb, ve - vb, NULL, true)) < 0) {
                return st;
            }
        }
    }
    c->line = 0;
    return GOOD_OK;
}

good_status_t good_conf_parse(good_conf_t *c, const char *text, size_t len)
{
    good_status_t st;
    GOOD_ASSERT_OR_RETURN(c != NULL && (text != NULL || len == 0u), GOOD_ERR_INVAL);
    if ((st = parse_pass(c, text, len, 0)) < 0) {
        return st;
    }
    return c->detector != NULL ? parse_pass(c, text, len, 1) : GOOD_OK;
}

bool good_conf_has_detector(const char *text, size_t len, const char *name)
{
    size_t nn, p = 0;
    const size_t pn = strlen(DET_PREFIX);
    if (name == NULL || text == NULL) {
        return false;
    }
    nn = strlen(name);
    while (p < len) {
        const char *s = text + p, *nl = memchr(s, '\n', len - p);
        const size_t n = nl != NULL ? (size_t)(nl - s) : len - p;
        size_t b = 0;
        p += n + 1u;
        while (b < n && is_blank(s[b])) {
            b++;
        }
        /* "detector." NAME "." and at least one more character, within the line */
        if (b + pn + nn + 1u < n && strncmp(s + b, DET_PREFIX, pn) == 0 && strncmp(s + b + pn, name, nn) == 0 &&
            s[b + pn + nn] == '.') {
            return true;
        }
    }
    return false;
}

/* ------------------------------------------------------------------ printing */
static void elem_name(const good_conf_t *c, const good_conf_key_t *k, size_t e, char *buf, size_t cap)
{
    if (k->rep == GOOD_CONF_PER_CLASS && c->class_names != NULL && e < c->n_class_names && c->class_names[e] != NULL) {
        (void)snprintf(buf, cap, "%s", c->class_names[e]);
    } else {
        (void)snprintf(buf, cap, "%u", (unsigned)e);
    }
}

/* The value(s) of element e of key k as text. */
static void value_text(const good_conf_t *c, const good_conf_key_t *k, const char *base, size_t e, char *buf,
                       size_t cap)
{
    const char *p = base + k->offset + e * k->stride;
    size_t j, used = 0;
    buf[0] = '\0';
    for (j = 0; j < k->n && used + 1u < cap; j++) {
        const char *q = p + j * k->size;
        char one[64];
        switch (k->type) {
        case GOOD_CONF_FLOAT: {
            /* the shortest text that reads back as the same float (9 digits always do) */
            float f;
            int digits;
            (void)memcpy(&f, q, sizeof f);
            for (digits = 6; digits <= 9; digits++) {
                float back;
                uint32_t ub, uf;
                (void)snprintf(one, sizeof one, "%.*g", digits, (double)f);
                back = strtof(one, NULL);
                (void)memcpy(&ub, &back, sizeof ub);
                (void)memcpy(&uf, &f, sizeof uf);
                if (ub == uf || isnan(f)) { /* the same bits (-0 stays -0) */
                    break;
                }
            }
            break;
        }
        case GOOD_CONF_BOOL: {
            bool b;
            (void)memcpy(&b, q, sizeof b);
            (void)snprintf(one, sizeof one, "%s", b ? "true" : "false");
            break;
        }
        case GOOD_CONF_ENUM: {
            const long long v = load_int(q, k->size, false);
            if (v >= 0 && v < (long long)k->n_names) (void)snprintf(one, sizeof one, "%s", k->names[v]);
            else (void)snprintf(one, sizeof one, "%lld", v);
            break;
        }
        case GOOD_CONF_STR:
            (void)snprintf(one, sizeof one, "%.*s", (int)k->size, q);
            if (one[0] == '\0') (void)snprintf(one, sizeof one, "\"\"");
            break;
        case GOOD_CONF_MASK: {
            uint32_t m;
            unsigned b;
            (void)memcpy(&m, q, sizeof m);
            one[0] = '\0';
            for (b = 0; b < MASK_BITS; b++) {
                if ((m >> b) & 1u) {
                    char nm[32];
                    size_t l = strlen(one);
                    good_conf_key_t cls = *k;
                    cls.rep = GOOD_CONF_PER_CLASS;
                    elem_name(c, &cls, b, nm, sizeof nm);
                    (void)snprintf(one + l, sizeof one - l, "%s%s", l ? " " : "", nm);
                }
            }
            if (m == 0u) (void)snprintf(one, sizeof one, "none");
            break;
        }
        default: {
            const long long v = load_int(q, k->size, k->lo < 0.0);
            (void)snprintf(one, sizeof one, "%lld", v);
            break;
        }
        }
        used += (size_t)snprintf(buf + used, cap - used, "%s%s", j ? " " : "", one);
    }
}

static const char *type_name(const good_conf_key_t *k)
{
    switch (k->type) {
    case GOOD_CONF_FLOAT: return k->n > 1u ? "float x3" : "float";
    case GOOD_CONF_BOOL: return "bool";
    case GOOD_CONF_ENUM: return "enum";
    case GOOD_CONF_STR: return "text";
    case GOOD_CONF_MASK: return "classes";
    default: return k->lo < 0.0 ? "int" : "uint";
    }
}

static void print_keys(const good_conf_t *c, const good_conf_key_t *keys, size_t nk, unsigned flags,
                       good_conf_emit_fn emit, void *ctx)
{
    char line[1400], val[512], name[128], rng[160];
    size_t i, e;
    for (i = 0; i < nk; i++) {
        const good_conf_key_t *k = &keys[i];
        const char *base = (const char *)c->base[k->group];
        const char *star = strchr(k->name, '*');
        if (base == NULL) {
            continue;
        }
        if ((flags & GOOD_CONF_PRINT_DOC) != 0u) {
            size_t used = 0;
            if (k->type == GOOD_CONF_ENUM) {
                uint16_t j;
                rng[0] = '\0';
                for (j = 0; j < k->n_names; j++) {
                    const size_t l = strlen(rng);
                    (void)snprintf(rng + l, sizeof rng - l, "%s`%s`", j ? " \\| " : "", k->names[j]);
                }
            } else if (k->type == GOOD_CONF_BOOL) {
                (void)snprintf(rng, sizeof rng, "`true` \\| `false`");
            } else if (k->type == GOOD_CONF_STR) {
                (void)snprintf(rng, sizeof rng, "up to %u characters", (unsigned)(k->size - 1u));
            } else if (k->type == GOOD_CONF_MASK) {
                (void)snprintf(rng, sizeof rng, "class names, or `none`");
            } else {
                range_text(k, rng, sizeof rng);
            }
            val[0] = '\0';
            for (e = 0; e < rep_count(k); e++) { /* the value of each class / camera */
                char one[160];
                value_text(c, k, base, e, one, sizeof one);
                used += (size_t)snprintf(val + used, sizeof val - used, "%s%s", e ? " / " : "", one);
                if (used >= sizeof val) break;
            }
            (void)snprintf(line, sizeof line, "| `%s` | %s | %s | %s | %s | %s |", k->name, type_name(k),
                           k->unit[0] ? k->unit : "-", rng, val, k->doc);
            emit(ctx, line);
            continue;
        }
        if (k->rep == GOOD_CONF_PER_CLASS && star != NULL && star[1] == '.') {
            /* a run of per-class fields of one struct (track.cls.*.x, .y, ...): class by class */
            const size_t pre = (size_t)(star - k->name);
            size_t j = i + 1u;
            while (j < nk && keys[j].rep == GOOD_CONF_PER_CLASS && keys[j].group == k->group &&
                   strncmp(keys[j].name, k->name, pre + 2u) == 0) {
                j++;
            }
            if (j > i + 1u) {
                for (e = 0; e < rep_count(k); e++) {
                    size_t m;
                    for (m = i; m < j; m++) {
                        char en[32];
                        elem_name(c, &keys[m], e, en, sizeof en);
                        (void)snprintf(name, sizeof name, "%.*s%s%s", (int)pre, keys[m].name, en, keys[m].name + pre + 1u);
                        value_text(c, &keys[m], base, e, val, sizeof val);
                        (void)snprintf(line, sizeof line, "%s = %s", name, val);
                        emit(ctx, line);
                    }
                }
                i = j - 1u;
                continue;
            }
        }
        for (e = 0; e < rep_count(k); e++) {
            if (star != NULL) {
                char en[32];
                elem_name(c, k, e, en, sizeof en);
                (void)snprintf(name, sizeof name, "%.*s%s%s", (int)(star - k->name), k->name, en, star + 1);
            } else {
                (void)snprintf(name, sizeof name, "%s", k->name);
            }
            value_text(c, k, base, e, val, sizeof val);
            (void)snprintf(line, sizeof line, "%s = %s", name, val);
            emit(ctx, line);
        }
    }
}

void good_conf_print(const good_conf_t *c, unsigned flags, good_conf_emit_fn emit, void *ctx)
{
    if (c == NULL || emit == NULL) {
        return;
    }
    print_keys(c, k_keys, sizeof k_keys / sizeof k_keys[0], flags, emit, ctx);
    if (c->user_keys != NULL) {
        print_keys(c, c->user_keys, c->n_user_keys, flags, emit, ctx);
    }
}
