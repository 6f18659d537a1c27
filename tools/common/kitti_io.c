/* SPDX-License-Identifier: MIT */
#define _POSIX_C_SOURCE 200809L /* opendir (kitti_object_frames) */
#include "kitti_io.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "good/good_geometry.h"

static int read_key(FILE *f, const char *key, double *v, int n)
{
    char line[4096];
    size_t kl = strlen(key);
    rewind(f);
    while (fgets(line, sizeof line, f) != NULL) {
        if (strncmp(line, key, kl) == 0 && (line[kl] == ':' || line[kl] == ' ')) {
            char *p = line + kl + 1, *end;
            int i;
            for (i = 0; i < n; i++) {
                v[i] = strtod(p, &end);
                if (end == p) {
                    return -1;
                }
                p = end;
            }
            return 0;
        }
    }
    return -1;
}

/* 3x4 [A | a] * 3x4 [B | b] as 4x4 with a last row 0 0 0 1 */
static void compose(const double *A, const double *B, double *C)
{
    int r, c;
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 4; c++) {
            C[4 * r + c] = A[4 * r + 0] * B[c] + A[4 * r + 1] * B[4 + c] + A[4 * r + 2] * B[8 + c] +
                           (c == 3 ? A[4 * r + 3] : 0.0);
        }
    }
}

/* inverse of a rigid-ish 3x4: the core's general 3x3 inverse (not only a rotation), then -R^-1 t */
static int invert(const double *T, double *I)
{
    const double A[9] = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
    double R[9];
    int r;
    if (good_mat3_inv_d(A, R) != GOOD_OK) return -1;
    for (r = 0; r < 3; r++) {
        I[4 * r + 0] = R[3 * r + 0];
        I[4 * r + 1] = R[3 * r + 1];
        I[4 * r + 2] = R[3 * r + 2];
        I[4 * r + 3] = -(R[3 * r + 0] * T[3] + R[3 * r + 1] * T[7] + R[3 * r + 2] * T[11]);
    }
    return 0;
}

int kitti_read_imu_to_velo(const char *calib_path, double T[12])
{
    FILE *f = fopen(calib_path, "r");
    int ok;
    if (f == NULL) {
        return -1;
    }
    ok = read_key(f, "Tr_imu_to_velo", T, 12) == 0 || read_key(f, "Tr_imu_velo", T, 12) == 0;
    fclose(f);
    return ok ? 0 : -1;
}

/* The devkit's pose of one oxts line: [Rz(yaw) Ry(pitch) Rx(roll) | Mercator x, y, alt] */
static void oxts_pose(const double *o, double scale, double P[12])
{
    const double er = 6378137.0, pi = 3.14159265358979323846;
    const double cx = cos(o[3]), sx = sin(o[3]), cy = cos(o[4]), sy = sin(o[4]), cz = cos(o[5]), sz = sin(o[5]);
    /* Rz * Ry * Rx */
    P[0] = cz * cy;
    P[1] = cz * sy * sx - sz * cx;
    P[2] = cz * sy * cx + sz * sx;
    P[4] = sz * cy;
    P[5] = sz * sy * sx + cz * cx;
    P[6] = sz * sy * cx - cz * sx;
    P[8] = -sy;
    P[9] = cy * sx;
    P[10] = cy * cx;
    P[3] = scale * o[1] * pi * er / 180.0;
    P[7] = scale * er * log(tan((90.0 + o[0]) * pi / 360.0));
    P[11] = o[2];
}

long kitti_read_oxts_poses(const char *oxts_path, const double Tr_imu_velo[12], double (*T)[12], long cap,
                           long *n_bad)
{
    FILE *f = fopen(oxts_path, "r");
    char line[4096];
    double Tvi[12], W0inv[12] = {0}, scale = 1.0;
    long n = 0;
    bool stop = false;
    *n_bad = 0;
    if (f == NULL) {
        return -1;
    }
    if (invert(Tr_imu_velo, Tvi) != 0) { /* p_imu = Tvi p_velo */
        fclose(f);
        return -1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        double o[6], P[12], W[12];
        char *p = line, *end;
        int k, got = 0;
        if (stop || n >= cap) {
            *n_bad += stop ? 1 : 0;
            continue;
        }
        for (k = 0; k < 6; k++) {
            o[k] = strtod(p, &end);
            if (end == p || !isfinite(o[k])) {
                break;
            }
            p = end;
            got++;
        }
        if (got < 6 || fabs(o[0]) >= 90.0) {
            stop = true;
            (*n_bad)++;
            continue;
        }
        if (n == 0) {
            scale = cos(o[0] * 3.14159265358979323846 / 180.0);
        }
        oxts_pose(o, scale, P);
        compose(P, Tvi, W); /* LiDAR(i) -> world */
        if (n == 0 && invert(W, W0inv) != 0) {
            stop = true;
            (*n_bad)++;
            continue;
        }
        compose(W0inv, W, T[n]); /* LiDAR(i) -> LiDAR(0) */
        n++;
    }
    fclose(f);
    return n;
}

int kitti_read_calib(const char *path, kitti_calib_t *c)
{
    FILE *f = fopen(path, "r");
    double R0[12] = {0};
    long bytes = -1;
    int ok;
    if (f == NULL) {
        perror(path);
        return -1;
    }
    ok = read_key(f, "P2", c->P2, 12) == 0;
    ok = ok && (read_key(f, "R0_rect", c->R0, 9) == 0 || read_key(f, "R_rect", c->R0, 9) == 0);
    ok = ok && (read_key(f, "Tr_velo_to_cam", c->Tr, 12) == 0 || read_key(f, "Tr_velo_cam", c->Tr, 12) == 0);
    if (fseek(f, 0, SEEK_END) == 0) {
        bytes = ftell(f);
    }
    fclose(f);
    if (!ok) {
        fprintf(stderr, "%s: missing P2, R0_rect or Tr_velo_to_cam, or fewer numbers than they need (%ld bytes)\n",
                path, bytes);
        return -1;
    }
    R0[0] = c->R0[0], R0[1] = c->R0[1], R0[2] = c->R0[2];
    R0[4] = c->R0[3], R0[5] = c->R0[4], R0[6] = c->R0[5];
    R0[8] = c->R0[6], R0[9] = c->R0[7], R0[10] = c->R0[8];
    compose(R0, c->Tr, c->T_cam_lidar);
    if (invert(c->T_cam_lidar, c->T_lidar_cam) != 0) {
        fprintf(stderr, "%s: R0_rect * Tr_velo_to_cam is singular\n", path);
        return -1;
    }
    return 0;
}

static void apply(const double *T, const double p[3], double q[3])
{
    int r;
    for (r = 0; r < 3; r++) {
        q[r] = T[4 * r] * p[0] + T[4 * r + 1] * p[1] + T[4 * r + 2] * p[2] + T[4 * r + 3];
    }
}

static void apply_dir(const double *T, const double p[3], double q[3])
{
    int r;
    for (r = 0; r < 3; r++) {
        q[r] = T[4 * r] * p[0] + T[4 * r + 1] * p[1] + T[4 * r + 2] * p[2];
    }
}

void kitti_cam_to_lidar(const kitti_calib_t *c, const kitti_cam_box_t *k, good_box3d_t *b)
{
    /* geometric centre in the camera frame (y points down), then the heading:
     * rotation_y turns the box's length axis (camera +x at ry = 0) about +y */
    const double pc[3] = {k->x, k->y - 0.5 * k->h, k->z};
    const double dc[3] = {cos(k->ry), 0.0, -sin(k->ry)};
    double pl[3], dl[3];
    apply(c->T_lidar_cam, pc, pl);
    apply_dir(c->T_lidar_cam, dc, dl);
    b->center[0] = (float)pl[0];
    b->center[1] = (float)pl[1];
    b->center[2] = (float)pl[2];
    b->size_m[0] = (float)k->l;
    b->size_m[1] = (float)k->w;
    b->size_m[2] = (float)k->h;
    b->yaw = good_wrap_pi((float)atan2(dl[1], dl[0]));
}

void kitti_lidar_to_cam(const kitti_calib_t *c, const good_box3d_t *b, kitti_cam_box_t *k)
{
    const double pl[3] = {b->center[0], b->center[1], b->center[2]};
    const double dl[3] = {cos((double)b->yaw), sin((double)b->yaw), 0.0};
    double pc[3], dc[3];
    apply(c->T_cam_lidar, pl, pc);
    apply_dir(c->T_cam_lidar, dl, dc);
    k->l = b->size_m[0];
    k->w = b->size_m[1];
    k->h = b->size_m[2];
    k->x = pc[0];
    k->y = pc[1] + 0.5 * k->h;
    k->z = pc[2];
    k->ry = (double)good_wrap_pi_d(atan2(-dc[2], dc[0]));
}

void kitti_camera(const kitti_calib_t *c, float width_px, float height_px, uint32_t class_mask, good_camera_t *cam)
{
    int i, r;
    for (i = 0; i < 12; i++) {
        cam->P[i] = (float)c->P2[i];
    }
    for (r = 0; r < 3; r++) {
        for (i = 0; i < 3; i++) {
            cam->T_cam_lidar.R[3 * r + i] = (float)c->T_cam_lidar[4 * r + i];
        }
        cam->T_cam_lidar.t[r] = (float)c->T_cam_lidar[4 * r + 3];
    }
    cam->width_px = width_px;
    cam->height_px = height_px;
    cam->class_mask = class_mask;
}

static int push(kitti_det_list_t *l, const kitti_det_t *d)
{
    if (l->n == l->cap) {
        size_t nc = l->cap ? 2 * l->cap : 1024;
        kitti_det_t *p = realloc(l->d, nc * sizeof *p);
        if (p == NULL) {
            return -1;
        }
        l->d = p;
        l->cap = nc;
    }
    l->d[l->n++] = *d;
    return 0;
}

void kitti_det_list_free(kitti_det_list_t *l)
{
    free(l->d);
    l->d = NULL;
    l->n = l->cap = 0;
}

int kitti_read_dets(const char *path, const char *fmt, int16_t class_id, kitti_det_list_t *out, size_t *n_bad)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    const int is_rrc = strcmp(fmt, "rrc") == 0, is_gnn = strcmp(fmt, "pointgnn") == 0;
    if (f == NULL) {
        return 1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        double v[16];
        int n = 0;
        char *p = line, *end;
        kitti_det_t d;
        memset(&d, 0, sizeof d);
        while (n < 16) {
            while (*p == ' ' || *p == ',' || *p == '\t') {
                p++;
            }
            if (*p == '\0' || *p == '\n' || *p == '\r') {
                break;
            }
            v[n] = strtod(p, &end);
            if (end == p) {
                n = -1;
                break;
            }
            n++;
            p = end;
        }
        if (n < 0 || (is_rrc && n != 6) || (!is_rrc && n < 15)) {
            if (n != 0) {
                (*n_bad)++;
            }
            continue;
        }
        d.frame = (int)v[0];
        if (is_rrc) {
            d.class_id = class_id;
            d.box2d[0] = (float)v[1];
            d.box2d[1] = (float)v[2];
            d.box2d[2] = (float)v[3];
            d.box2d[3] = (float)v[4];
            d.score = (float)v[5];
        } else {
            const int t = (int)v[1];
            d.class_id = (int16_t)(t == 1 ? GOOD_CLASS_PEDESTRIAN : t == 2 ? GOOD_CLASS_CAR : t == 3 ? GOOD_CLASS_CYCLIST : -1);
            d.box2d[0] = (float)v[2];
            d.box2d[1] = (float)v[3];
            d.box2d[2] = (float)v[4];
            d.box2d[3] = (float)v[5];
            d.score = (float)v[6];
            d.cam.h = v[7];
            d.cam.w = v[8];
            d.cam.l = v[9];
            d.cam.x = v[10];
            d.cam.y = v[11];
            d.cam.z = v[12];
            d.cam.ry = is_gnn ? good_wrap_pi_d(v[13] + GOOD_PI_D) : v[13];
        }
        if (push(out, &d) != 0) {
            fclose(f);
            return -1;
        }
    }
    fclose(f);
    return 0;
}

/* Splits a line at spaces, tabs, CR and LF (in place): the number of tokens, up to max + 1 (more than max). */
static int split_ws(char *line, char **tok, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') {
            p++;
        }
        if (*p == '\0') {
            return n;
        }
        if (n == max) {
            return max + 1;
        }
        tok[n++] = p;
        while (*p != '\0' && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n') {
            p++;
        }
        if (*p != '\0') {
            *p++ = '\0';
        }
    }
}

/* tok[0..n) as finite doubles, 0 or -1 */
static int parse_numbers(char *const *tok, int n, double *v)
{
    int i;
    for (i = 0; i < n; i++) {
        char *end;
        v[i] = strtod(tok[i], &end);
        if (end == tok[i] || *end != '\0' || !isfinite(v[i])) {
            return -1;
        }
    }
    return 0;
}

int kitti_read_object_result(const char *path, int frame, kitti_det_list_t *out, size_t *n_bad)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    if (f == NULL) {
        return 1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        char *tok[17];
        double v[15];
        kitti_det_t d;
        const int n = split_ws(line, tok, 16);
        if (n == 0) {
            continue;
        }
        if (n != 16 || parse_numbers(tok + 1, 15, v) != 0) {
            (*n_bad)++;
            continue;
        }
        memset(&d, 0, sizeof d);
        d.frame = frame;
        d.class_id = (int16_t)kitti_class_id(tok[0]);
        /* v: truncated occluded alpha x1 y1 x2 y2 h w l x y z rotation_y score */
        d.box2d[0] = (float)v[3];
        d.box2d[1] = (float)v[4];
        d.box2d[2] = (float)v[5];
        d.box2d[3] = (float)v[6];
        d.cam.h = v[7];
        d.cam.w = v[8];
        d.cam.l = v[9];
        d.cam.x = v[10];
        d.cam.y = v[11];
        d.cam.z = v[12];
        d.cam.ry = v[13];
        d.score = (float)v[14];
        if (push(out, &d) != 0) {
            fclose(f);
            return -1;
        }
    }
    fclose(f);
    return 0;
}

/* The frame number of an image path: the digits of its file name before the extension, or -1. */
static int frame_of_image(const char *path)
{
    const char *b = strrchr(path, '/');
    long v = 0;
    int nd = 0;
    b = b != NULL ? b + 1 : path;
    for (; *b >= '0' && *b <= '9' && nd < 7; b++, nd++) {
        v = 10 * v + (*b - '0');
    }
    return (nd == 0 || nd > 6 || (*b != '.' && *b != '\0')) ? -1 : (int)v;
}

int kitti_read_fpointnet(const char *path, kitti_det_list_t *out, size_t *n_bad)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    if (f == NULL) {
        return 1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        char *tok[8], *end = NULL;
        double v[5];
        kitti_det_t d;
        const int n = split_ws(line, tok, 7);
        long t = 0;
        if (n == 0) {
            continue;
        }
        if (n == 7) {
            t = strtol(tok[1], &end, 10);
        }
        memset(&d, 0, sizeof d);
        if (n != 7 || *end != '\0' || t < 1 || t > 3 || parse_numbers(tok + 2, 5, v) != 0 ||
            (d.frame = frame_of_image(tok[0])) < 0) {
            (*n_bad)++; /* class 1 Pedestrian, 2 Car, 3 Cyclist only */
            continue;
        }
        d.class_id = (int16_t)(t == 1 ? GOOD_CLASS_PEDESTRIAN : t == 2 ? GOOD_CLASS_CAR : GOOD_CLASS_CYCLIST);
        d.score = (float)v[0];
        d.box2d[0] = (float)v[1];
        d.box2d[1] = (float)v[2];
        d.box2d[2] = (float)v[3];
        d.box2d[3] = (float)v[4];
        if (push(out, &d) != 0) {
            fclose(f);
            return -1;
        }
    }
    fclose(f);
    return 0;
}

/* The split of ../shared/data/kitti_object (its README) where ROOT/ImageSets/ has no list */
static const int k_object_val[] = {5, 6, 19, 20, 21, 24, 28, 1545};
static const int k_object_train[] = {3, 10, 11, 13, 14, 16, 18, 22, 26, 29, 142, 217};

/* a frame id: 1 to 6 decimal digits, the whole of [s, e) */
static int parse_frame_id(const char *s, const char *e)
{
    long v = 0;
    const char *p;
    if (e <= s || e - s > 6) {
        return -1;
    }
    for (p = s; p < e; p++) {
        if (*p < '0' || *p > '9') {
            return -1;
        }
        v = 10 * v + (*p - '0');
    }
    return (int)v;
}

static int push_id(int **ids, size_t *n, size_t *cap, int id)
{
    if (*n == *cap) {
        const size_t nc = *cap != 0u ? 2u * *cap : 64u;
        int *p = realloc(*ids, nc * sizeof *p);
        if (p == NULL) {
            return -1;
        }
        *ids = p;
        *cap = nc;
    }
    (*ids)[(*n)++] = id;
    return 0;
}

static int by_int(const void *a, const void *b)
{
    const int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

long kitti_object_frames(const char *root, const char *spec, int **ids)
{
    char path[4096];
    size_t n = 0, cap = 0, i, j;
    int is_val = strcmp(spec, "val") == 0, is_train = strcmp(spec, "train") == 0;
    *ids = NULL;
    if (is_val || is_train) {
        FILE *f;
        (void)snprintf(path, sizeof path, "%s/ImageSets/%s.txt", root, spec);
        f = fopen(path, "r");
        if (f != NULL) { /* the usual KITTI split file: one id a line */
            char line[256];
            while (fgets(line, sizeof line, f) != NULL) {
                char *tok[2] = {NULL, NULL};
                const int nt = split_ws(line, tok, 1);
                const int id = nt == 1 ? parse_frame_id(tok[0], tok[0] + strlen(tok[0])) : -1;
                if (nt == 0) {
                    continue;
                }
                if (id < 0 || push_id(ids, &n, &cap, id) != 0) {
                    fprintf(stderr, "%s: not a list of frame ids (one a line)\n", path);
                    fclose(f);
                    free(*ids);
                    *ids = NULL;
                    return -1;
                }
            }
            fclose(f);
        } else {
            const int *l = is_val ? k_object_val : k_object_train;
            const size_t nl = is_val ? sizeof k_object_val / sizeof k_object_val[0]
                                     : sizeof k_object_train / sizeof k_object_train[0];
            for (i = 0; i < nl; i++) {
                if (push_id(ids, &n, &cap, l[i]) != 0) {
                    free(*ids);
                    *ids = NULL;
                    return -1;
                }
            }
        }
    } else if (strcmp(spec, "all") == 0) { /* every frame with a calibration */
        DIR *d;
        const struct dirent *e;
        (void)snprintf(path, sizeof path, "%s/training/calib", root);
        d = opendir(path);
        if (d == NULL) {
            perror(path);
            return -1;
        }
        while ((e = readdir(d)) != NULL) {
            const size_t len = strlen(e->d_name);
            const int id = len == 10u && strcmp(e->d_name + 6, ".txt") == 0 ? parse_frame_id(e->d_name, e->d_name + 6)
                                                                          : -1;
            if (id >= 0 && push_id(ids, &n, &cap, id) != 0) {
                closedir(d);
                free(*ids);
                *ids = NULL;
                return -1;
            }
        }
        closedir(d);
        qsort(*ids, n, sizeof **ids, by_int);
    } else { /* ID[,ID...] */
        const char *p = spec;
        for (;;) {
            const char *c = strchr(p, ',');
            const char *e = c != NULL ? c : p + strlen(p);
            const int id = parse_frame_id(p, e);
            if (id < 0 || push_id(ids, &n, &cap, id) != 0) {
                fprintf(stderr, "--frames: '%s' is not val, train, all or a list of frame ids (ID[,ID...])\n", spec);
                free(*ids);
                *ids = NULL;
                return -1;
            }
            if (c == NULL) {
                break;
            }
            p = c + 1;
        }
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < i; j++) {
            if ((*ids)[j] == (*ids)[i]) {
                fprintf(stderr, "--frames %s: frame %06d twice\n", spec, (*ids)[i]);
                free(*ids);
                *ids = NULL;
                return -1;
            }
        }
    }
    if (n == 0u) {
        fprintf(stderr, "--frames %s: no frame\n", spec);
        free(*ids);
        *ids = NULL;
        return -1;
    }
    return (long)n;
}

static const char *const k_names[GOOD_CLASS_COUNT_BUILTIN] = {"Car", "Pedestrian", "Cyclist"};

int kitti_class_id(const char *name)
{
    int i;
    for (i = 0; i < GOOD_CLASS_COUNT_BUILTIN; i++) {
        if (strcmp(name, k_names[i]) == 0) {
            return i;
        }
    }
    return -1;
}

const char *kitti_class_name(int class_id)
{
    return class_id >= 0 && class_id < GOOD_CLASS_COUNT_BUILTIN ? k_names[class_id] : "DontCare";
}

int kitti_png_size(const char *path, int *w, int *h)
{
    unsigned char b[24];
    FILE *f = fopen(path, "rb");
    size_t n;
    if (f == NULL) {
        return -1;
    }
    n = fread(b, 1, sizeof b, f);
    fclose(f);
    if (n != sizeof b || memcmp(b + 12, "IHDR", 4) != 0) {
        return -1;
    }
    *w = (b[16] << 24) | (b[17] << 16) | (b[18] << 8) | b[19];
    *h = (b[20] << 24) | (b[21] << 16) | (b[22] << 8) | b[23];
    return 0;
}

int kitti_seq_frames(const char *root, const char *seq)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/seqmaps/dev.seqmap", root);
    return kitti_seqmap_frames(path, seq);
}

int kitti_seqmap_frames(const char *seqmap, const char *seq)
{
    char s[64], e[64];
    int first, last;
    FILE *f = fopen(seqmap, "r");
    if (f == NULL) {
        return -1;
    }
    while (fscanf(f, "%63s %63s %d %d", s, e, &first, &last) == 4) {
        if (strcmp(s, seq) == 0) {
            fclose(f);
            return last;
        }
    }
    fclose(f);
    return -1;
}

static int by_frame(const void *a, const void *b)
{
    const kitti_det_t *x = a, *y = b;
    return (x->frame > y->frame) - (x->frame < y->frame);
}

/* stable enough: qsort is not stable, so sort by (frame, original index) */
typedef struct { kitti_det_t d; size_t i; } keyed_t;
static int by_frame_index(const void *a, const void *b)
{
    const keyed_t *x = a, *y = b;
    const int c = by_frame(&x->d, &y->d);
    return c != 0 ? c : (x->i > y->i) - (x->i < y->i);
}

static int group(kitti_det_list_t *l, int n_frames, size_t **off)
{
    keyed_t *k = malloc((l->n + 1) * sizeof *k);
    size_t i, f;
    *off = calloc((size_t)n_frames + 1, sizeof **off);
    if (k == NULL || *off == NULL) {
        free(k);
        return -1;
    }
    for (i = 0; i < l->n; i++) {
        k[i].d = l->d[i];
        k[i].i = i;
    }
    qsort(k, l->n, sizeof *k, by_frame_index);
    for (i = 0; i < l->n; i++) {
        l->d[i] = k[i].d;
    }
    free(k);
    for (f = 0, i = 0; f <= (size_t)n_frames; f++) {
        while (i < l->n && l->d[i].frame < (int)f) {
            i++;
        }
        (*off)[f] = i;
    }
    return 0;
}

/* The largest frame number of a KITTI tracking label file (first column) + 1, or -1 (no file, no line). */
static int label_frames(const char *path)
{
    char line[1024];
    int n = -1;
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return -1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        char *end;
        const long fr = strtol(line, &end, 10);
        if (end != line && (*end == ' ' || *end == '\t') && fr >= 0 && fr < 1000000 && (int)fr + 1 > n) {
            n = (int)fr + 1;
        }
    }
    fclose(f);
    return n;
}

/* The largest NNNNNN of the files DIR/NNNNNN.EXT + 1, or -1 (no folder, no such file). */
static int folder_frames(const char *dir, const char *ext)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = -1;
    const size_t ne = strlen(ext);
    if (d == NULL) {
        return -1;
    }
    while ((e = readdir(d)) != NULL) {
        const size_t len = strlen(e->d_name);
        char *end;
        long fr;
        if (len != 6u + ne || strcmp(e->d_name + 6, ext) != 0) {
            continue;
        }
        fr = strtol(e->d_name, &end, 10);
        if (end == e->d_name + 6 && fr >= 0 && (int)fr + 1 > n) {
            n = (int)fr + 1;
        }
    }
    closedir(d);
    return n;
}

static int det_frames(const kitti_det_list_t *a, const kitti_det_list_t *b)
{
    int n = -1;
    size_t i;
    for (i = 0; i < a->n; i++) {
        n = a->d[i].frame >= 0 && a->d[i].frame + 1 > n ? a->d[i].frame + 1 : n;
    }
    for (i = 0; i < b->n; i++) {
        n = b->d[i].frame >= 0 && b->d[i].frame + 1 > n ? b->d[i].frame + 1 : n;
    }
    return n;
}

int kitti_seq_load(const char *root, const char *seq, const char *det3d, const char *det2d, kitti_seq_t *out)
{
    const int gnn = strcmp(det3d, "pointgnn") == 0;
    return kitti_seq_load_det(root, seq, det3d, gnn ? 1u : 7u, gnn ? "pointgnn" : "kitti", det2d, NULL, out);
}

int kitti_seq_load_det(const char *root, const char *seq, const char *dir3d, uint32_t classes3d, const char *fmt3d,
                       const char *det2d, const char *seqmap, kitti_seq_t *out)
{
    static const char *const cls[3] = {"Car", "Pedestrian", "Cyclist"};
    kitti_det_list_t d3 = {0}, d2 = {0};
    char path[4096];
    size_t i;
    int c;
    memset(out, 0, sizeof *out);
    out->img_w = 1242; /* KITTI's usual size where no image is at hand */
    out->img_h = 375;
    snprintf(path, sizeof path, "%s/training/calib/%s.txt", root, seq);
    if (kitti_read_calib(path, &out->calib) != 0) {
        return -1;
    }
    snprintf(path, sizeof path, "%s/training/image_02/%s/000000.png", root, seq);
    (void)kitti_png_size(path, &out->img_w, &out->img_h);
    out->good_calib.n_cameras = 1;
    kitti_camera(&out->calib, (float)out->img_w, (float)out->img_h,
                 (1u << GOOD_CLASS_CAR) | (1u << GOOD_CLASS_PEDESTRIAN), &out->good_calib.cam[0]);
    if (seqmap != NULL) { /* given: it must name the sequence */
        out->n_frames = kitti_seqmap_frames(seqmap, seq);
        if (out->n_frames < 0) {
            fprintf(stderr, "sequence %s not in %s (or the file cannot be read)\n", seq, seqmap);
            return -1;
        }
        out->frames_from = "seqmap";
    } else if ((out->n_frames = kitti_seq_frames(root, seq)) >= 0) {
        out->frames_from = "seqmap";
    } else {
        snprintf(path, sizeof path, "%s/training/label_02/%s.txt", root, seq);
        if ((out->n_frames = label_frames(path)) >= 0) {
            out->frames_from = "labels";
        }
    }
    for (c = 0; c < 5; c++) { /* the 3D files (classes in classes3d), then the 2D ones (Car, Pedestrian) */
        const int is3 = c < 3;
        kitti_det_list_t *l = is3 ? &d3 : &d2;
        const size_t n0 = l->n, bad0 = out->n_bad_lines;
        if (is3 && ((classes3d >> c) & 1u) == 0u) {
            continue;
        }
        snprintf(path, sizeof path, "%s/detections/%s/%s/%s.txt", root, is3 ? dir3d : det2d, cls[is3 ? c : c - 3],
                 seq);
        if (kitti_read_dets(path, is3 ? fmt3d : "rrc", (int16_t)(is3 ? c : c - 3), l, &out->n_bad_lines) < 0 ||
            out->n_bad_lines != bad0) { /* a truncated or foreign file: refused, not fused in part */
            fprintf(stderr, "%s: %zu malformed lines (%zu detections read; a %s file has %s)\n", path,
                    out->n_bad_lines - bad0, l->n - n0, is3 ? fmt3d : "rrc",
                    is3 ? "15 or more numbers a line" : "6 comma-separated numbers a line");
            kitti_det_list_free(&d3);
            kitti_det_list_free(&d2);
            return -1;
        }
    }
    out->n3_read = d3.n;
    out->n2_read = d2.n;
    if (out->frames_from == NULL && (out->n_frames = det_frames(&d3, &d2)) >= 0) {
        out->frames_from = "detections";
    }
    if (out->frames_from == NULL) {
        snprintf(path, sizeof path, "%s/training/image_02/%s", root, seq);
        if ((out->n_frames = folder_frames(path, ".png")) >= 0) {
            out->frames_from = "image_02";
        }
    }
    if (out->frames_from == NULL) {
        snprintf(path, sizeof path, "%s/training/velodyne/%s", root, seq);
        if ((out->n_frames = folder_frames(path, ".bin")) >= 0) {
            out->frames_from = "velodyne";
        }
    }
    if (out->frames_from == NULL) {
        fprintf(stderr, "sequence %s: no frame count: not in %s/seqmaps/dev.seqmap, and no label_02/%s.txt, "
                        "detections, image_02/%s/ or velodyne/%s/ under %s/training\n", seq, root, seq, seq, seq, root);
        kitti_det_list_free(&d3);
        kitti_det_list_free(&d2);
        return -1;
    }
    if (group(&d3, out->n_frames, &out->off3) != 0 || group(&d2, out->n_frames, &out->off2) != 0) {
        return -1;
    }
    out->b3 = calloc(d3.n + 1, sizeof *out->b3);
    out->b2 = calloc(d2.n + 1, sizeof *out->b2);
    if (out->b3 == NULL || out->b2 == NULL) {
        return -1;
    }
    for (i = 0; i < d3.n; i++) {
        kitti_cam_to_lidar(&out->calib, &d3.d[i].cam, &out->b3[i]);
        out->b3[i].score = d3.d[i].score;
        out->b3[i].class_id = d3.d[i].class_id;
    }
    for (i = 0; i < d2.n; i++) {
        good_box2d_t *b = &out->b2[i];
        b->u_min = d2.d[i].box2d[0];
        b->v_min = d2.d[i].box2d[1];
        b->u_max = d2.d[i].box2d[2];
        b->v_max = d2.d[i].box2d[3];
        b->score = d2.d[i].score;
        b->class_id = d2.d[i].class_id;
    }
    kitti_det_list_free(&d3);
    kitti_det_list_free(&d2);
    return 0;
}

void kitti_seq_free(kitti_seq_t *s)
{
    free(s->b3);
    free(s->b2);
    free(s->off3);
    free(s->off2);
    memset(s, 0, sizeof *s);
}

long kitti_read_scan(const char *path, float **buf, size_t *cap)
{
    FILE *f = fopen(path, "rb");
    long bytes;
    size_t n;
    if (f == NULL) {
        return -1;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (bytes = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return -1;
    }
    n = (size_t)bytes / (4u * sizeof(float));
    if (n * 4u > *cap) {
        float *nb = (float *)realloc(*buf, (n * 4u + 4u) * sizeof(float));
        if (nb == NULL) {
            fclose(f);
            return -1;
        }
        *buf = nb;
        *cap = n * 4u + 4u;
    }
    if (n > 0u && fread(*buf, 4u * sizeof(float), n, f) != n) {
        fclose(f);
        return -1;
    }
    fclose(f);
    return (long)n;
}

const char *kitti_scan_path(const char *root, const char *seq, int frame, char *path, size_t n)
{
    static const char *const kinds[2] = {"velodyne", "velodyne_reduced"};
    int k;
    for (k = 0; k < 2; k++) {
        FILE *f;
        if (seq != NULL) {
            (void)snprintf(path, n, "%s/training/%s/%s/%06d.bin", root, kinds[k], seq, frame);
        } else {
            (void)snprintf(path, n, "%s/training/%s/%06d.bin", root, kinds[k], frame);
        }
        f = fopen(path, "rb");
        if (f != NULL) {
            fclose(f);
            return kinds[k];
        }
    }
    return NULL;
}

void kitti_write_objects_header(FILE *objects)
{
    fputs("# frame provenance camera idx_3d idx_2d score_3d score_2d match_conf refine_status "
          "(one line per result line, same order)\n", objects);
}

/* The camera box, its image rectangle (zero when outside) and alpha of one fused object. */
static void object_cam(const kitti_calib_t *kc, const float M_img_lidar[12], float w, float h, const good_object_t *o,
                       kitti_cam_box_t *cb, good_box2d_t *r, double *alpha)
{
    uint32_t fl = 0;
    kitti_lidar_to_cam(kc, &o->box, cb);
    if (good_project_box3d(M_img_lidar, 0.1f, &o->box, w, h, r, &fl) < 0 || !(fl & GOOD_PROJ_IN_IMAGE)) {
        r->u_min = r->v_min = r->u_max = r->v_max = 0.0f; /* outside the image */
    }
    *alpha = good_wrap_pi_d(cb->ry - atan2(cb->x, cb->z));
}

static void write_provenance(FILE *objects, long long frame, const good_object_t *o)
{
    static const char *const prov[4] = {"refined", "kept", "added", "tracked"};
    if (objects != NULL) {
        fprintf(objects, "%lld %s %d %d %d %.6f %.6f %.6f %u\n", frame, prov[o->provenance & 3u], o->camera,
                o->idx_3d, o->idx_2d, (double)o->score_3d, (double)o->score_2d, (double)o->match_conf,
                o->refine_status);
    }
}

void kitti_write_object(FILE *out, FILE *objects, long long frame, const kitti_calib_t *kc,
                        const float M_img_lidar[12], float w, float h, const good_object_t *o)
{
    kitti_cam_box_t cb;
    good_box2d_t r;
    double alpha;
    object_cam(kc, M_img_lidar, w, h, o, &cb, &r, &alpha);
    fprintf(out, "%lld %ld %s -1 -1 %.6f %.4f %.4f %.4f %.4f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.9g\n", frame,
            o->track_id != 0 ? (long)o->track_id : -1L, kitti_class_name(o->box.class_id), alpha, (double)r.u_min,
            (double)r.v_min, (double)r.u_max, (double)r.v_max, cb.h, cb.w, cb.l, cb.x, cb.y, cb.z, cb.ry,
            (double)o->box.score);
    write_provenance(objects, frame, o);
}

void kitti_write_object_result(FILE *out, FILE *objects, long long frame, const kitti_calib_t *kc,
                               const float M_img_lidar[12], float w, float h, const good_object_t *o)
{
    kitti_cam_box_t cb;
    good_box2d_t r;
    double alpha;
    object_cam(kc, M_img_lidar, w, h, o, &cb, &r, &alpha);
    fprintf(out, "%s -1 -1 %.6f %.4f %.4f %.4f %.4f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.9g\n",
            kitti_class_name(o->box.class_id), alpha, (double)r.u_min, (double)r.v_min, (double)r.u_max,
            (double)r.v_max, cb.h, cb.w, cb.l, cb.x, cb.y, cb.z, cb.ry, (double)o->box.score);
    write_provenance(objects, frame, o);
}
