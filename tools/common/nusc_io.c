/* SPDX-License-Identifier: MIT */
#include "nusc_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_min.h"

#define NUSC_PI 3.14159265358979323846

const char *const nusc_camera_names[NUSC_N_CAMERAS] = {"CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_FRONT_LEFT",
                                                        "CAM_BACK", "CAM_BACK_LEFT", "CAM_BACK_RIGHT"};
const char *const nusc_class_names[NUSC_N_CLASSES] = {"car", "pedestrian", "bicycle", "motorcycle", "truck",
                                                       "bus", "trailer", "construction_vehicle",
                                                       "traffic_cone", "barrier"};

int nusc_class_id(const char *name)
{
    int i;
    for (i = 0; i < NUSC_N_CLASSES; i++) {
        if (strcmp(name, nusc_class_names[i]) == 0) return i;
    }
    return -1;
}

/* ---------------------------------------------------------------- frames */
void nusc_mat4_mul(const double A[16], const double B[16], double AB[16])
{
    double r[16];
    int i, j, k;
    for (i = 0; i < 4; i++) {
        for (j = 0; j < 4; j++) {
            double s = 0.0;
            for (k = 0; k < 4; k++) s += A[4 * i + k] * B[4 * k + j];
            r[4 * i + j] = s;
        }
    }
    memcpy(AB, r, sizeof r);
}

void nusc_mat4_inv_rigid(const double M[16], double Minv[16])
{
    double r[16];
    int i, j;
    memset(r, 0, sizeof r);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) r[4 * i + j] = M[4 * j + i];
    }
    for (i = 0; i < 3; i++) {
        r[4 * i + 3] = -(r[4 * i] * M[3] + r[4 * i + 1] * M[7] + r[4 * i + 2] * M[11]);
    }
    r[15] = 1.0;
    memcpy(Minv, r, sizeof r);
}

void nusc_mat4_apply(const double M[16], const double p[3], double out[3])
{
    double r[3];
    int i;
    for (i = 0; i < 3; i++) r[i] = M[4 * i] * p[0] + M[4 * i + 1] * p[1] + M[4 * i + 2] * p[2] + M[4 * i + 3];
    memcpy(out, r, sizeof r);
}

void nusc_T_lidar_global(const nusc_sample_t *s, double T[16])
{
    double a[16], b[16];
    nusc_mat4_inv_rigid(s->lidar2ego, a);
    nusc_mat4_inv_rigid(s->ego2global, b);
    nusc_mat4_mul(a, b, T);
}

void nusc_T_global_lidar(const nusc_sample_t *s, double T[16])
{
    nusc_mat4_mul(s->ego2global, s->lidar2ego, T);
}

static void quat_to_R(const double q_in[4], double R[9])
{
    const double n = sqrt(q_in[0] * q_in[0] + q_in[1] * q_in[1] + q_in[2] * q_in[2] + q_in[3] * q_in[3]);
    const double w = q_in[0] / n, x = q_in[1] / n, y = q_in[2] / n, z = q_in[3] / n;
    R[0] = 1 - 2 * (y * y + z * z);
    R[1] = 2 * (x * y - w * z);
    R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);
    R[4] = 1 - 2 * (x * x + z * z);
    R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);
    R[7] = 2 * (y * z + w * x);
    R[8] = 1 - 2 * (x * x + y * y);
}

double nusc_quat_yaw(const double q[4])
{
    return atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

static double wrap_pi(double a)
{
    a = fmod(a + NUSC_PI, 2.0 * NUSC_PI);
    if (a < 0.0) a += 2.0 * NUSC_PI;
    return a - NUSC_PI;
}

void nusc_box_to_frame(const nusc_box_t *b, const double T[16], good_box3d_t *out)
{
    /* The yaw psi about the frame's z whose heading, taken back to global (nusc_box_from_frame: the xy
     * direction of R (cos psi, sin psi, 0)), is the box's global heading Y: c a + s b = 0 with
     * a = r0 x u, b = r1 x u (r0, r1 the first two columns of R, u = (cos Y, sin Y), 2D cross products);
     * of the two roots, the one pointing along u. The round trip is exact whatever the frame's tilt. */
    const double Y = nusc_quat_yaw(b->q), cY = cos(Y), sY = sin(Y);
    const double a = T[0] * sY - T[1] * cY, bb = T[4] * sY - T[5] * cY; /* R = T's rotation, transposed */
    double psi = atan2(-a, bb), c[3];
    int i;
    if ((T[0] * cos(psi) + T[4] * sin(psi)) * cY + (T[1] * cos(psi) + T[5] * sin(psi)) * sY < 0.0) {
        psi += NUSC_PI;
    }
    nusc_mat4_apply(T, b->t, c);
    memset(out, 0, sizeof *out);
    for (i = 0; i < 3; i++) out->center[i] = (float)c[i];
    out->size_m[0] = (float)b->wlh[1];
    out->size_m[1] = (float)b->wlh[0];
    out->size_m[2] = (float)b->wlh[2];
    out->yaw = (float)wrap_pi(psi);
    if (out->yaw >= (float)NUSC_PI) out->yaw = -(float)NUSC_PI; /* [-pi, pi) after the float rounding */
    out->score = (float)b->score;
    out->class_id = (int16_t)b->cls;
}

void nusc_box_from_frame(const good_box3d_t *b, const double T[16], double t[3], double wlh[3], double q[4])
{
    const double cy = cos((double)b->yaw), sy = sin((double)b->yaw);
    double p[3], dx, dy, yaw;
    int i;
    for (i = 0; i < 3; i++) p[i] = (double)b->center[i];
    nusc_mat4_apply(T, p, t);
    dx = T[0] * cy + T[1] * sy;
    dy = T[4] * cy + T[5] * sy;
    yaw = atan2(dy, dx);
    wlh[0] = (double)b->size_m[1];
    wlh[1] = (double)b->size_m[0];
    wlh[2] = (double)b->size_m[2];
    q[0] = cos(0.5 * yaw);
    q[1] = 0.0;
    q[2] = 0.0;
    q[3] = sin(0.5 * yaw);
}

void nusc_vel_to_global(const float v[3], const double T[16], double out[2])
{
    int i;
    for (i = 0; i < 2; i++) {
        out[i] = T[4 * i] * (double)v[0] + T[4 * i + 1] * (double)v[1] + T[4 * i + 2] * (double)v[2];
    }
}

/* ---------------------------------------------------------------- cameras */
static void T_cam_global(const nusc_sample_t *s, int c, double T[16])
{
    double a[16], b[16];
    nusc_mat4_inv_rigid(s->cam[c].cam2ego, a);
    nusc_mat4_inv_rigid(s->cam[c].ego2global, b);
    nusc_mat4_mul(a, b, T);
}

void nusc_camera(const nusc_sample_t *s, int c, good_camera_t *out)
{
    double Tcg[16], Tgl[16], T[16];
    int i, j;
    const nusc_camera_t *k = &s->cam[c];
    T_cam_global(s, c, Tcg);
    nusc_T_global_lidar(s, Tgl);
    nusc_mat4_mul(Tcg, Tgl, T);
    memset(out, 0, sizeof *out);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            out->P[4 * i + j] = (float)k->K[3 * i + j];
            out->T_cam_lidar.R[3 * i + j] = (float)T[4 * i + j];
        }
        out->T_cam_lidar.t[i] = (float)T[4 * i + 3];
    }
    out->width_px = (float)k->width_px;
    out->height_px = (float)k->height_px;
}

void nusc_box_corners(const nusc_box_t *b, double corners[8][3])
{
    static const double sx[8] = {1, 1, 1, 1, -1, -1, -1, -1};
    static const double sy[8] = {1, -1, -1, 1, 1, -1, -1, 1};
    static const double sz[8] = {1, 1, -1, -1, 1, 1, -1, -1};
    double R[9];
    int k, i;
    quat_to_R(b->q, R);
    for (k = 0; k < 8; k++) {
        const double l[3] = {0.5 * b->wlh[1] * sx[k], 0.5 * b->wlh[0] * sy[k], 0.5 * b->wlh[2] * sz[k]};
        for (i = 0; i < 3; i++) corners[k][i] = b->t[i] + R[3 * i] * l[0] + R[3 * i + 1] * l[1] + R[3 * i + 2] * l[2];
    }
}

nusc_proj_t nusc_project_box(const nusc_sample_t *s, int c, const nusc_box_t *b, double near_m, double uv[4])
{
    static const int edge[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                    {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    const double *K = s->cam[c].K;
    double corners[8][3], pc[8][3], pts[20][3], T[16];
    int k, n = 0, i;
    double u0 = HUGE_VAL, v0 = HUGE_VAL, u1 = -HUGE_VAL, v1 = -HUGE_VAL;
    nusc_box_corners(b, corners);
    T_cam_global(s, c, T);
    for (k = 0; k < 8; k++) {
        nusc_mat4_apply(T, corners[k], pc[k]);
        if (pc[k][2] >= near_m) memcpy(pts[n++], pc[k], sizeof pc[k]);
    }
    if (n == 0) return NUSC_PROJ_BEHIND;
    for (k = 0; k < 12; k++) { /* some corners behind: the cuboid's edges cut at the near plane */
        const double *a = pc[edge[k][0]], *e = pc[edge[k][1]];
        if ((a[2] < near_m) != (e[2] < near_m)) {
            const double f = (near_m - a[2]) / (e[2] - a[2]);
            for (i = 0; i < 3; i++) pts[n][i] = a[i] + f * (e[i] - a[i]);
            pts[n++][2] = near_m;
        }
    }
    for (k = 0; k < n; k++) {
        const double x = K[0] * pts[k][0] + K[1] * pts[k][1] + K[2] * pts[k][2];
        const double y = K[3] * pts[k][0] + K[4] * pts[k][1] + K[5] * pts[k][2];
        const double z = K[6] * pts[k][0] + K[7] * pts[k][1] + K[8] * pts[k][2];
        const double u = x / z, v = y / z;
        if (u < u0) u0 = u;
        if (u > u1) u1 = u;
        if (v < v0) v0 = v;
        if (v > v1) v1 = v;
    }
    if (u0 < 0.0) u0 = 0.0;
    if (v0 < 0.0) v0 = 0.0;
    if (u1 > s->cam[c].width_px) u1 = s->cam[c].width_px;
    if (v1 > s->cam[c].height_px) v1 = s->cam[c].height_px;
    if (!(u1 > u0) || !(v1 > v0)) return NUSC_PROJ_OUTSIDE;
    uv[0] = u0;
    uv[1] = v0;
    uv[2] = u1;
    uv[3] = v1;
    return NUSC_PROJ_OK;
}

void nusc_ground_plane(const nusc_sample_t *s, float plane[3])
{
    /* ego z = 0 in the LiDAR frame: normal n = R^T e_z, a point p0 = R^T (0 - t) with (R, t) = lidar2ego */
    const double *M = s->lidar2ego;
    const double n[3] = {M[8], M[9], M[10]};
    const double p0[3] = {-(M[0] * M[3] + M[4] * M[7] + M[8] * M[11]), -(M[1] * M[3] + M[5] * M[7] + M[9] * M[11]),
                          -(M[2] * M[3] + M[6] * M[7] + M[10] * M[11])};
    const double d = n[0] * p0[0] + n[1] * p0[1] + n[2] * p0[2];
    plane[0] = (float)(d / n[2]);
    plane[1] = (float)(-n[0] / n[2]);
    plane[2] = (float)(-n[1] / n[2]);
}

/* ---------------------------------------------------------------- loading */
static int get_mat(const json_doc_t *d, const json_node_t *o, const char *key, double *out, size_t r, size_t c,
                   const char *path, const char *tok)
{
    if (json_matrix(d, json_get(d, o, key), out, r, c) != 0) {
        fprintf(stderr, "good-nusc: %s: sample %s: '%s' is missing or not a %zux%zu matrix of numbers\n", path,
                tok, key, r, c);
        return -1;
    }
    return 0;
}

static int get_str(const json_doc_t *d, const json_node_t *o, const char *key, char *out, size_t cap, int nullable,
                   const char *path, const char *tok)
{
    const json_node_t *v = json_get(d, o, key);
    if (nullable && v != NULL && v->type == JSON_NULL) {
        out[0] = '\0';
        return 0;
    }
    if (v == NULL || v->type != JSON_STRING || v->n >= cap) {
        fprintf(stderr, "good-nusc: %s: sample %s: '%s' is missing or not a string (of < %zu bytes)\n", path, tok,
                key, cap);
        return -1;
    }
    memcpy(out, v->str, v->n + 1);
    return 0;
}

static int get_num(const json_doc_t *d, const json_node_t *o, const char *key, double *out, const char *path,
                   const char *tok)
{
    const json_node_t *v = json_get(d, o, key);
    if (v == NULL || v->type != JSON_NUMBER) {
        fprintf(stderr, "good-nusc: %s: sample %s: '%s' is missing or not a number\n", path, tok, key);
        return -1;
    }
    *out = v->num;
    return 0;
}

int nusc_load_samples(const char *path, nusc_sample_t **out, size_t *n_out)
{
    json_doc_t d;
    char err[256];
    const json_node_t *root, *e;
    nusc_sample_t *s = NULL;
    size_t n = 0, i;
    *out = NULL;
    *n_out = 0;
    if (json_load_file(&d, path, err, sizeof err) != 0) {
        fprintf(stderr, "good-nusc: %s: %s\n", path, err);
        return -1;
    }
    root = json_root(&d);
    if (root->type != JSON_ARRAY || root->n == 0) {
        fprintf(stderr, "good-nusc: %s: expected a non-empty list of samples\n", path);
        json_free(&d);
        return -1;
    }
    s = calloc(root->n, sizeof *s);
    if (s == NULL) {
        fprintf(stderr, "good-nusc: %s: out of memory\n", path);
        json_free(&d);
        return -1;
    }
    for (e = json_child(&d, root); e != NULL; e = json_next(&d, e), n++) {
        nusc_sample_t *k = &s[n];
        const json_node_t *cams;
        double t;
        int c;
        char idx[32];
        (void)snprintf(idx, sizeof idx, "#%zu", n);
        if (e->type != JSON_OBJECT) {
            fprintf(stderr, "good-nusc: %s: entry %zu is not an object\n", path, n);
            goto bad;
        }
        if (get_str(&d, e, "sample_token", k->token, sizeof k->token, 0, path, idx) != 0 ||
            get_str(&d, e, "scene_name", k->scene, sizeof k->scene, 0, path, k->token) != 0 ||
            get_str(&d, e, "prev", k->prev, sizeof k->prev, 1, path, k->token) != 0 ||
            get_num(&d, e, "timestamp_us", &t, path, k->token) != 0 ||
            get_mat(&d, e, "ego2global", k->ego2global, 4, 4, path, k->token) != 0 ||
            get_mat(&d, e, "lidar2ego", k->lidar2ego, 4, 4, path, k->token) != 0) {
            goto bad;
        }
        k->t_us = (int64_t)t;
        cams = json_get(&d, e, "cameras");
        for (c = 0; c < NUSC_N_CAMERAS; c++) {
            const json_node_t *cj = json_get(&d, cams, nusc_camera_names[c]);
            nusc_camera_t *cc = &k->cam[c];
            if (cj == NULL) {
                fprintf(stderr, "good-nusc: %s: sample %s: camera %s missing\n", path, k->token,
                        nusc_camera_names[c]);
                goto bad;
            }
            if (get_mat(&d, cj, "intrinsic", cc->K, 3, 3, path, k->token) != 0 ||
                get_mat(&d, cj, "cam2ego", cc->cam2ego, 4, 4, path, k->token) != 0 ||
                get_mat(&d, cj, "ego2global", cc->ego2global, 4, 4, path, k->token) != 0 ||
                get_num(&d, cj, "width", &cc->width_px, path, k->token) != 0 ||
                get_num(&d, cj, "height", &cc->height_px, path, k->token) != 0 ||
                get_num(&d, cj, "timestamp_us", &t, path, k->token) != 0) {
                goto bad;
            }
            cc->t_us = (int64_t)t;
            if (!(cc->width_px > 0.0) || !(cc->height_px > 0.0) || !(fabs(cc->K[8]) > 0.0)) {
                fprintf(stderr, "good-nusc: %s: sample %s: camera %s: bad image size or intrinsic\n", path,
                        k->token, nusc_camera_names[c]);
                goto bad;
            }
        }
        for (i = 0; i < n; i++) {
            if (strcmp(s[i].token, k->token) == 0) {
                fprintf(stderr, "good-nusc: %s: sample %s listed twice\n", path, k->token);
                goto bad;
            }
        }
    }
    json_free(&d);
    *out = s;
    *n_out = n;
    return 0;
bad:
    free(s);
    json_free(&d);
    return -1;
}

static int box_from_json(const json_doc_t *d, const json_node_t *j, nusc_box_t *b, const char *path,
                         const char *tok, size_t idx)
{
    const json_node_t *name = json_get(d, j, "detection_name"), *sc = json_get(d, j, "detection_score");
    const json_node_t *vel = json_get(d, j, "velocity");
    memset(b, 0, sizeof *b);
    if (json_numbers(d, json_get(d, j, "translation"), b->t, 3) != 0 ||
        json_numbers(d, json_get(d, j, "size"), b->wlh, 3) != 0 ||
        json_numbers(d, json_get(d, j, "rotation"), b->q, 4) != 0) {
        fprintf(stderr, "good-nusc: %s: sample %s box %zu: translation[3], size[3] and rotation[4] must be numbers\n",
                path, tok, idx);
        return -1;
    }
    if (vel != NULL && vel->type != JSON_NULL && json_numbers(d, vel, b->v, 2) != 0) {
        fprintf(stderr, "good-nusc: %s: sample %s box %zu: velocity must be [vx, vy]\n", path, tok, idx);
        return -1;
    }
    if (sc == NULL || sc->type != JSON_NUMBER) {
        fprintf(stderr, "good-nusc: %s: sample %s box %zu: detection_score missing or not a number\n", path, tok,
                idx);
        return -1;
    }
    b->score = sc->num;
    if (name == NULL || name->type != JSON_STRING || (b->cls = nusc_class_id(name->str)) < 0) {
        fprintf(stderr, "good-nusc: %s: sample %s box %zu: detection_name %s%s%s is not one of the 10 nuScenes "
                        "detection classes\n",
                path, tok, idx, name && name->type == JSON_STRING ? "'" : "",
                name && name->type == JSON_STRING ? name->str : "(missing)", name && name->type == JSON_STRING ? "'" : "");
        return -1;
    }
    if (!(b->q[0] * b->q[0] + b->q[1] * b->q[1] + b->q[2] * b->q[2] + b->q[3] * b->q[3] > 1e-12)) {
        fprintf(stderr, "good-nusc: %s: sample %s box %zu: zero rotation quaternion\n", path, tok, idx);
        return -1;
    }
    return 0;
}

int nusc_load_dets(const char *path, const nusc_sample_t *s, size_t n_samples, nusc_dets_t *dd)
{
    json_doc_t d;
    char err[256];
    const json_node_t *res, *e;
    size_t i, total = 0, k = 0;
    memset(dd, 0, sizeof *dd);
    if (json_load_file(&d, path, err, sizeof err) != 0) {
        fprintf(stderr, "good-nusc: %s: %s\n", path, err);
        return -1;
    }
    res = json_get(&d, json_root(&d), "results");
    if (res == NULL || res->type != JSON_OBJECT) {
        fprintf(stderr, "good-nusc: %s: no 'results' object (not a nuScenes submission file)\n", path);
        json_free(&d);
        return -1;
    }
    for (e = json_child(&d, res); e != NULL; e = json_next(&d, e)) {
        for (i = 0; i < n_samples && strcmp(s[i].token, e->key) != 0; i++) {
        }
        if (i == n_samples) {
            fprintf(stderr, "good-nusc: %s: sample token %s is not in the pack's samples.json\n", path, e->key);
            json_free(&d);
            return -1;
        }
        if (e->type != JSON_ARRAY) {
            fprintf(stderr, "good-nusc: %s: results[%s] is not a list\n", path, e->key);
            json_free(&d);
            return -1;
        }
        total += e->n;
    }
    dd->b = calloc(total ? total : 1, sizeof *dd->b);
    dd->off = calloc(n_samples + 1, sizeof *dd->off);
    if (dd->b == NULL || dd->off == NULL) {
        fprintf(stderr, "good-nusc: %s: out of memory\n", path);
        goto bad;
    }
    for (i = 0; i < n_samples; i++) {
        const json_node_t *lst = json_get(&d, res, s[i].token), *bj;
        size_t j = 0;
        dd->off[i] = k;
        if (lst == NULL) {
            fprintf(stderr, "good-nusc: %s: sample token %s (samples.json) missing from results\n", path,
                    s[i].token);
            goto bad;
        }
        for (bj = json_child(&d, lst); bj != NULL; bj = json_next(&d, bj), j++) {
            const json_node_t *st = json_get(&d, bj, "sample_token");
            if (bj->type != JSON_OBJECT) {
                fprintf(stderr, "good-nusc: %s: sample %s box %zu is not an object\n", path, s[i].token, j);
                goto bad;
            }
            if (st != NULL && (st->type != JSON_STRING || strcmp(st->str, s[i].token) != 0)) {
                fprintf(stderr, "good-nusc: %s: sample %s box %zu has another sample_token\n", path, s[i].token, j);
                goto bad;
            }
            if (box_from_json(&d, bj, &dd->b[k], path, s[i].token, j) != 0) goto bad;
            k++;
        }
    }
    dd->off[n_samples] = k;
    dd->n = k;
    dd->n_samples = n_samples;
    json_free(&d);
    return 0;
bad:
    json_free(&d);
    nusc_dets_free(dd);
    return -1;
}

void nusc_dets_free(nusc_dets_t *d)
{
    free(d->b);
    free(d->off);
    memset(d, 0, sizeof *d);
}
