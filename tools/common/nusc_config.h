/* SPDX-License-Identifier: MIT */
#ifndef GOOD_NUSC_CONFIG_H
#define GOOD_NUSC_CONFIG_H
/*
 * The capacities good-nusc's copy of the library is built with (-DGOOD_USER_CONFIG=nusc_config.h,
 * tools/common/CMakeLists.txt: good_nusc_lib). The RAM they cost is in docs/MEMORY.md ("nuScenes
 * capacities", printed by good-memreport-nusc and checked by the memory_doc_nusc test).
 */
/* nuScenes has six cameras */
#define GOOD_MAX_CAMERAS 6
/* a nuScenes submission holds at most 500 boxes per sample (the devkit's max_boxes_per_sample); CenterPoint
 * gives up to 206 in the dev pack (mean 172), over the default 128 */
#define GOOD_MAX_BOXES_3D 512
/* 2D boxes per camera: the camera detector's boxes projected (Fast-BEV: at most 126 per sample over all six) */
#define GOOD_MAX_BOXES_2D 128
/* the ten nuScenes detection classes, one library class each (no merging; docs/NUSCENES.md) */
#define GOOD_MAX_CLASSES 10
/* fused objects: every 3D box plus the add stage's candidates (GOOD_ADD_MAX_CANDIDATES = 32 per camera) */
#define GOOD_MAX_OBJECTS (512 + 6 * 32)
/* tracks: one per 3D box of a full sample, with the dying ones of the samples before */
#define GOOD_MAX_TRACKS 512
#endif /* GOOD_NUSC_CONFIG_H */
