/* SPDX-License-Identifier: MIT */
/*
 * good-ground: the ground grid from the command line (stable command line).
 *
 *   good-ground --points SCAN.bin --query XY.txt [--cell M] [--bench N]
 *
 * SCAN.bin: float32 N x 4 (x y z intensity, LiDAR frame). Prints z_ground for
 * each "x y" line of XY.txt, one number per line ("nan-input" for a line that
 * is not two finite numbers). --bench N builds the grid N times and prints, to
 * stderr, ms per build and ms per plain streaming read of the same scan.
 * --heights OUT.f32 writes each point's height above the local ground.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "good/good_ground.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

int main(int argc, char **argv)
{
    const char *scan = NULL, *query = NULL, *heights = NULL;
    good_ground_config_t cfg;
    good_ground_state_t st;
    float *pts;
    void *ws;
    size_t n, bytes;
    long sz;
    int i, bench = 0;
    char line[512];
    FILE *f;
    good_ground_config_default(&cfg);
    for (i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--points") == 0) scan = argv[i + 1];
        else if (strcmp(argv[i], "--query") == 0) query = argv[i + 1];
        else if (strcmp(argv[i], "--cell") == 0) cfg.cell_m = strtof(argv[i + 1], NULL);
        else if (strcmp(argv[i], "--bench") == 0) bench = atoi(argv[i + 1]);
        else if (strcmp(argv[i], "--heights") == 0) heights = argv[i + 1];
        else if (strcmp(argv[i], "--slope") == 0) cfg.max_slope = strtof(argv[i + 1], NULL);
        else if (strcmp(argv[i], "--tol") == 0) cfg.step_tol_m = strtof(argv[i + 1], NULL);
        else if (strcmp(argv[i], "--radius") == 0) cfg.clear_radius_cells = (uint16_t)atoi(argv[i + 1]);
        else if (strcmp(argv[i], "--fill") == 0) cfg.fill_passes = (uint16_t)atoi(argv[i + 1]);
        else break;
    }
    if (scan == NULL || (query == NULL && bench == 0 && heights == NULL)) {
        fprintf(stderr, "usage: good-ground --points SCAN.bin --query XY.txt [--cell M] [--bench N] "
                        "[--heights OUT.f32]\n");
        return 2;
    }
    f = fopen(scan, "rb");
    if (f == NULL) {
        perror(scan);
        return 1;
    }
    fseek(f, 0, SEEK_END);
    sz = ftell(f);
    fseek(f, 0, SEEK_SET);
    n = sz > 0 ? (size_t)sz / 16u : 0u;
    pts = malloc(n * 16u + 16u);
    if (pts == NULL || fread(pts, 16u, n, f) != n) {
        fprintf(stderr, "good-ground: cannot read %s\n", scan);
        return 1;
    }
    fclose(f);
    bytes = good_ground_workspace_bytes(&cfg);
    ws = malloc(bytes);
    if (ws == NULL || good_ground_init(&st, &cfg, ws, bytes) < 0) {
        fprintf(stderr, "good-ground: bad configuration\n");
        return 1;
    }
    if (good_ground_step(&st, pts, n, 4) < 0) {
        return 1;
    }
    if (bench > 0) {
        double t0, t_grid, t_read, sum = 0.0;
        int r;
        size_t k;
        t0 = now_ms();
        for (r = 0; r < bench; r++) {
            (void)good_ground_step(&st, pts, n, 4);
        }
        t_grid = (now_ms() - t0) / bench;
        t0 = now_ms();
        for (r = 0; r < bench; r++) {
            for (k = 0; k < n; k++) {
                sum += (double)pts[4 * k + 2];
            }
        }
        t_read = (now_ms() - t0) / bench;
        fprintf(stderr, "good-ground: %zu points, grid %.3f ms per scan, streaming read %.3f ms (x%.1f) (%g)\n", n,
                t_grid, t_read, t_grid / t_read, sum);
    }
    if (heights != NULL) { /* float32 height above the local ground, one per point */
        FILE *h = fopen(heights, "wb");
        size_t k;
        if (h == NULL) {
            perror(heights);
            return 1;
        }
        for (k = 0; k < n; k++) {
            const float v = good_ground_height(&st, &pts[4 * k]);
            fwrite(&v, sizeof v, 1, h);
        }
        fclose(h);
    }
    if (query != NULL) {
        FILE *q = fopen(query, "r");
        if (q == NULL) {
            perror(query);
            return 1;
        }
        while (fgets(line, sizeof line, q) != NULL) {
            char *end;
            const float x = strtof(line, &end);
            const float y = strtof(end, NULL);
            if (!isfinite(x) || !isfinite(y) || end == line) {
                puts("nan-input");
                continue;
            }
            printf("%.4f\n", (double)good_ground_z(&st, x, y));
        }
        fclose(q);
    }
    free(ws);
    free(pts);
    return 0;
}
