/* SPDX-License-Identifier: MIT */
#ifndef GOOD_CONFIG_H
#define GOOD_CONFIG_H
/**
 * @file good_config.h
 * @brief Compile-time capacities of the library.
 *
 * Every capacity is a macro with a default; a user header named by
 * `-DGOOD_USER_CONFIG=my_cfg.h` is included first and may define any of them.
 * Run-time limits in the stage configs must be <= these and are checked in
 * each stage's `_init`. docs/MEMORY.md lists them with the bytes they cost.
 */

#define GOOD_STRINGIFY_(x) #x
#define GOOD_STRINGIFY(x) GOOD_STRINGIFY_(x)
#ifdef GOOD_USER_CONFIG
#include GOOD_STRINGIFY(GOOD_USER_CONFIG)
#endif

/** Cameras per frame (nuScenes has 6). */
#ifndef GOOD_MAX_CAMERAS
#define GOOD_MAX_CAMERAS 6
#endif
/** 3D boxes per frame (LiDAR detector output after validation). */
#ifndef GOOD_MAX_BOXES_3D
#define GOOD_MAX_BOXES_3D 128
#endif
/** 2D boxes per camera per frame. */
#ifndef GOOD_MAX_BOXES_2D
#define GOOD_MAX_BOXES_2D 64
#endif
/** Object classes known to one configuration. */
#ifndef GOOD_MAX_CLASSES
#define GOOD_MAX_CLASSES 8
#endif
/** Fused objects per frame. */
#ifndef GOOD_MAX_OBJECTS
#define GOOD_MAX_OBJECTS 192
#endif
/** Tracks alive at once. */
#ifndef GOOD_MAX_TRACKS
#define GOOD_MAX_TRACKS 128
#endif
/** Vertices of one convex polygon given to the polygon IoU (an intersection
 *  of two such polygons has at most twice as many). */
#ifndef GOOD_POLY_MAX_VERTS
#define GOOD_POLY_MAX_VERTS 16
#endif

/** C99 static assertion (nanopb's typedef trick). */
#define GOOD_STATIC_ASSERT_CAT_(a, b) a##b
#define GOOD_STATIC_ASSERT_CAT(a, b) GOOD_STATIC_ASSERT_CAT_(a, b)
#define GOOD_STATIC_ASSERT(cond, msg) \
    typedef char GOOD_STATIC_ASSERT_CAT(good_static_assert_, __LINE__)[(cond) ? 1 : -1]

GOOD_STATIC_ASSERT(GOOD_MAX_CAMERAS >= 1 && GOOD_MAX_CAMERAS <= 32, cameras);
GOOD_STATIC_ASSERT(GOOD_MAX_BOXES_3D >= 1 && GOOD_MAX_BOXES_3D <= 4096, boxes3d);
GOOD_STATIC_ASSERT(GOOD_MAX_BOXES_2D >= 1 && GOOD_MAX_BOXES_2D <= 4096, boxes2d);
GOOD_STATIC_ASSERT(GOOD_MAX_CLASSES >= 1 && GOOD_MAX_CLASSES <= 64, classes);
GOOD_STATIC_ASSERT(GOOD_MAX_TRACKS >= 1 && GOOD_MAX_TRACKS <= 4096, tracks);
GOOD_STATIC_ASSERT(GOOD_POLY_MAX_VERTS >= 4 && GOOD_POLY_MAX_VERTS <= 64, polyverts);

#endif /* GOOD_CONFIG_H */
