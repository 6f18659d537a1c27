/* SPDX-License-Identifier: MIT */
/*
 * A program that links the library and the system's NLopt (Debian's shared libnlopt, NLopt::nlopt).
 * The refine stage keeps its own NLopt (libgood_nlopt.a: every symbol prefixed good_nl_, its heap
 * calls served by the refine arena); the program's own nlopt_* calls go to the system's.
 *
 *   1. the system's NLopt is really linked and used: nlopt_version() is 2.x, dladdr() finds
 *      nlopt_optimize in a libnlopt shared object, and one BOBYQA run through it makes heap calls
 *      (which the heap guard sees: the zero below is a measured zero);
 *   2. FRAMES calls of good_fuser_step, each with one matched box: 0 heap calls over all of them,
 *      refine ran (n_refined == 1 and refine_evals > 0 in every frame), the output is the refined
 *      box near its input, and the same input gives the same output bit for bit.
 *   With GOOD_TEST_SHARED (linked with libgood.so, GOOD_SHARED): dladdr() also finds
 *   good_fuser_step in libgood.so, not in the executable.
 *
 * Built three ways: test_consumer_nlopt (the tree's static libraries), test_consumer_shared
 * (libgood.so) and, against the installed package, by tests/consumer (tests/check_install.sh).
 * Prints "consumer: ... ok" and exits 0, or prints what failed and exits 1.
 */
#define _GNU_SOURCE /* dladdr */
#include <dlfcn.h>
#include <math.h>
#include <nlopt.h> /* the system's NLopt: unprefixed */
#include <stdio.h>
#include <string.h>

#include "good/good.h"
#include "heap_guard.h"

#define FRAMES 20
#define PERIOD 5 /* frame k and frame k + PERIOD have the same input */

static good_fuser_t fuser; /* the whole state: static storage, no heap */
static int failures;

static void check(int ok, const char *what)
{
    if (!ok) {
        printf("FAILED: %s\n", what);
        failures++;
    }
}

/* the shared object that holds fn ("" when dladdr cannot tell) */
static const char *object_of(void (*fn)(void))
{
    Dl_info info;
    void *p;
    memcpy(&p, &fn, sizeof p);
    if (dladdr(p, &info) == 0 || info.dli_fname == NULL) {
        return "";
    }
    return info.dli_fname;
}

static double sphere(unsigned n, const double *x, double *grad, void *data)
{
    double f = 0.0;
    unsigned i;
    (void)grad;
    (void)data;
    for (i = 0; i < n; i++) {
        f += (x[i] - 0.25) * (x[i] - 0.25);
    }
    return f;
}

/* one BOBYQA run through the system's NLopt; returns its heap calls */
static size_t system_nlopt_heap_calls(void)
{
    double lb[3] = {-1, -1, -1}, ub[3] = {1, 1, 1}, dx[3] = {0.1, 0.1, 0.1}, x[3] = {0, 0, 0}, f = 0.0;
    nlopt_opt opt;
    nlopt_result r;
    good_heap_counts_t c;
    good_heap_guard_begin();
    opt = nlopt_create(NLOPT_LN_BOBYQA, 3);
    (void)nlopt_set_lower_bounds(opt, lb);
    (void)nlopt_set_upper_bounds(opt, ub);
    (void)nlopt_set_initial_step(opt, dx);
    (void)nlopt_set_min_objective(opt, sphere, NULL);
    (void)nlopt_set_maxeval(opt, 200);
    r = nlopt_optimize(opt, x, &f);
    nlopt_destroy(opt);
    c = good_heap_guard_end();
    check(r > 0 && fabs(x[0] - 0.25) < 1e-3, "the system's NLopt minimises a sphere");
    return good_heap_calls(&c);
}

int main(void)
{
    static good_fuser_config_t cfg;
    static good_object_t out[FRAMES][8];
    good_calib_t calib;
    good_camera_t *cam = &calib.cam[0];
    const float P[12] = {700, 0, 620, 0, 0, 700, 190, 0, 0, 0, 1, 0};
    const float R[9] = {0, -1, 0, 0, 0, -1, 1, 0, 0};
    good_box3d_t boxes3d[2] = {{{15.0f, 1.0f, -0.9f}, {4.1f, 1.7f, 1.5f}, 0.1f, 8.0f, GOOD_CLASS_CAR},
                               {{30.0f, -6.0f, -0.9f}, {4.0f, 1.7f, 1.5f}, 0.0f, -1.0f, GOOD_CLASS_CAR}};
    good_box2d_t boxes2d[1] = {{510.0f, 190.0f, 625.0f, 265.0f, 0.95f, GOOD_CLASS_CAR}};
    good_frame_t frame;
    good_fuser_stats_t st[FRAMES];
    size_t n[FRAMES], sys_calls, i, k;
    int maj = 0, min = 0, bug = 0, rc[FRAMES];
    good_heap_counts_t c;
    const char *where;

    /* 1. the system's NLopt */
    nlopt_version(&maj, &min, &bug);
    printf("system NLopt %d.%d.%d\n", maj, min, bug);
    check(maj == 2, "nlopt_version() of the system's NLopt is 2.x");
    where = object_of((void (*)(void))nlopt_optimize);
    printf("nlopt_optimize from %s\n", where);
    check(strstr(where, "libnlopt") != NULL, "nlopt_optimize resolves to the system's libnlopt");
    sys_calls = system_nlopt_heap_calls();
    printf("system nlopt_optimize: %zu heap calls\n", sys_calls);
    check(sys_calls > 0, "the system's NLopt makes heap calls that the guard counts");
#ifdef GOOD_TEST_SHARED
    where = object_of((void (*)(void))good_fuser_step);
    printf("good_fuser_step from %s\n", where);
    check(strstr(where, "libgood.so") != NULL, "good_fuser_step resolves to libgood.so");
#endif

    /* 2. the fuser: a camera, two 3D boxes, one 2D box that matches the first */
    memset(&calib, 0, sizeof calib);
    for (i = 0; i < 12; i++) {
        cam->P[i] = P[i];
    }
    for (i = 0; i < 9; i++) {
        cam->T_cam_lidar.R[i] = R[i];
    }
    cam->width_px = 1240.0f;
    cam->height_px = 380.0f;
    cam->class_mask = 1u << GOOD_CLASS_CAR;
    calib.n_cameras = 1;
    good_fuser_config_default(&cfg);
    if (good_fuser_init(&fuser, &cfg, &calib) < 0) {
        printf("FAILED: good_fuser_init\n");
        return 1;
    }
    memset(&frame, 0, sizeof frame);
    frame.boxes3d = boxes3d;
    frame.n_boxes3d = 2;
    frame.cam[0].boxes = boxes2d;
    frame.cam[0].n_boxes = 1;
    frame.cam[0].present = true;

    good_heap_guard_begin();
    for (k = 0; k < FRAMES; k++) {
        /* a different start for the refinement in each frame of the period */
        boxes3d[0].center[0] = 15.0f + 0.05f * (float)(k % PERIOD);
        frame.t_us = (int64_t)k * 100000;
        rc[k] = good_fuser_step(&fuser, &frame, out[k], 8, &n[k], &st[k]);
    }
    c = good_heap_guard_end();
    printf("%d frames of good_fuser_step: %zu heap calls\n", FRAMES, good_heap_calls(&c));
    check(good_heap_calls(&c) == 0, "0 heap calls in good_fuser_step");

    for (k = 0; k < FRAMES; k++) {
        const good_object_t *o = &out[k][0];
        check(rc[k] >= 0 && n[k] == 1, "one object per frame");
        check(st[k].n_matched == 1 && st[k].n_deleted == 1, "matched 1, deleted 1");
        check(st[k].n_refined == 1 && st[k].refine_evals > 0, "refine ran (n_refined 1, refine_evals > 0)");
        check(o->provenance == GOOD_PROV_REFINED && o->idx_3d == 0 && o->refine_status == 1,
              "the object is the refined 3D box 0");
        check(fabsf(o->box.center[0] - boxes3d[0].center[0]) < 2.0f && fabsf(o->box.center[1] - 1.0f) < 2.0f,
              "the refined box is near its input");
        if (k >= PERIOD) {
            const good_object_t *p = &out[k - PERIOD][0];
            check(memcmp(o->box.center, p->box.center, sizeof o->box.center) == 0
                      && memcmp(o->box.size_m, p->box.size_m, sizeof o->box.size_m) == 0
                      && memcmp(&o->box.yaw, &p->box.yaw, sizeof o->box.yaw) == 0
                      && st[k].refine_evals == st[k - PERIOD].refine_evals,
                  "the same input gives the same refined box");
        }
    }
    for (k = 0; k < PERIOD; k++) {
        const good_box3d_t *b = &out[k][0].box;
        printf("frame %zu: refined x %.4f y %.4f z %.4f l %.4f w %.4f h %.4f yaw %.4f, %u evaluations\n", k,
               (double)b->center[0], (double)b->center[1], (double)b->center[2], (double)b->size_m[0],
               (double)b->size_m[1], (double)b->size_m[2], (double)b->yaw, (unsigned)st[k].refine_evals);
    }
    if (failures != 0) {
        printf("consumer: %d checks failed\n", failures);
        return 1;
    }
    printf("consumer: the library's NLopt and the system's side by side, 0 heap calls per frame: ok\n");
    return 0;
}
