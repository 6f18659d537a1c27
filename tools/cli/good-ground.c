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
 *
 * Exit status: 0; 1 when SCAN.bin or XY.txt cannot be read, SCAN.bin is empty or not a whole number of
 * 16-byte points (the message gives its size), or the grid settings are refused; 2 for a usage error (an
 * unknown flag, a bad number). --help, --version: on stdout, exit 0.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "good/good_ground.h"
#include "cli_args.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

static void usage(FILE *f)
{
    fputs("usage: good-ground --points SCAN.bin (--query XY.txt | --heights OUT.f32 | --bench N)\n"
          "                   [--cell M] [--slope S] [--tol M] [--radius CELLS] [--fill PASSES]\n"
          "                   [--area XMIN,XMAX,YMIN,YMAX (m: only these cells take points; default all)]\n"
          "  SCAN.bin: float32 x y z intensity per point (LiDAR frame); prints z_ground per \"x y\" line of\n"
          "  XY.txt; --heights: each point's height above the ground (float32); --bench N: ms per grid build\n",
          f);
}

/* Frees the scan and the workspace on every way out of main (the sanitizer build's leak check). */
static int release(void *ws, float *pts, int rc)
{
    free(ws);
    free(pts);
    return rc;
}

/* --area XMIN,XMAX,YMIN,YMAX: the cells that take points (good_ground_set_area); 0 or 1 (an error) */
static int parse_area(const char *v, float area[4])
{
    char tail;
    if (sscanf(v, "%f,%f,%f,%f%c", &area[0], &area[1], &area[2], &area[3], &tail) != 4 || !isfinite(area[0]) ||
        !isfinite(area[1]) || !isfinite(area[2]) || !isfinite(area[3]) || !(area[1] >= area[0]) ||
        !(area[3] >= area[2])) {
        fprintf(stderr, "good-ground: --area '%s': four finite numbers XMIN,XMAX,YMIN,YMAX with XMAX >= XMIN and "
                        "YMAX >= YMIN\n", v);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *scan = NULL, *query = NULL, *heights = NULL;
    good_ground_config_t cfg;
    good_ground_state_t st;
    float *pts = NULL;
    void *ws = NULL;
    size_t n, bytes, n_query = 0;
    long sz;
    int i, bench = 0;
    float area[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    bool have_area = false;
    char line[512];
    FILE *f;
    cli_set_prog("good-ground");
    if (cli_std_flags(argc, argv, usage)) return CLI_EXIT_OK;
    good_ground_config_default(&cfg);
    for (i = 1; i < argc; i += 2) {
        const char *a = argv[i], *v = argv[i + 1]; /* argv[argc] is NULL */
        int bad = 0;
        if (strcmp(a, "--points") != 0 && strcmp(a, "--query") != 0 && strcmp(a, "--cell") != 0 &&
            strcmp(a, "--bench") != 0 && strcmp(a, "--heights") != 0 && strcmp(a, "--slope") != 0 &&
            strcmp(a, "--tol") != 0 && strcmp(a, "--radius") != 0 && strcmp(a, "--fill") != 0 &&
            strcmp(a, "--area") != 0) {
            return cli_unknown(a);
        }
        if (v == NULL) return cli_missing(a);
        /* the ranges of good_ground.h (cell: at least 1 cm, so that the grid's workspace stays bounded) */
        if (strcmp(a, "--points") == 0) scan = v;
        else if (strcmp(a, "--query") == 0) query = v;
        else if (strcmp(a, "--heights") == 0) heights = v;
        else if (strcmp(a, "--cell") == 0) bad = cli_float(a, v, 0.01, 100.0, &cfg.cell_m);
        else if (strcmp(a, "--bench") == 0) bad = cli_int(a, v, 1, 1000000, &bench);
        else if (strcmp(a, "--slope") == 0) bad = cli_float(a, v, 1e-6, 100.0, &cfg.max_slope);
        else if (strcmp(a, "--tol") == 0) bad = cli_float(a, v, 0.0, 100.0, &cfg.step_tol_m);
        else if (strcmp(a, "--radius") == 0) bad = cli_u16(a, v, 1, 16, &cfg.clear_radius_cells);
        else if (strcmp(a, "--area") == 0) {
            bad = parse_area(v, area);
            have_area = true;
        }
        else bad = cli_u16(a, v, 0, 64, &cfg.fill_passes);
        if (bad != 0) return CLI_EXIT_USAGE;
    }
    if (scan == NULL || (query == NULL && bench == 0 && heights == NULL)) {
        usage(stderr);
        return CLI_EXIT_USAGE;
    }
    f = fopen(scan, "rb");
    if (f == NULL) {
        perror(scan);
        return 1;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (sz = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fprintf(stderr, "good-ground: %s: cannot take its size\n", scan);
        return 1;
    }
    if (sz == 0 || sz % 16 != 0) { /* a truncated or foreign file: not float32 x y z intensity */
        fprintf(stderr, "good-ground: %s: %ld bytes, %s (a scan is float32 x y z intensity, 16 bytes a point)\n",
                scan, sz, sz == 0 ? "an empty scan" : "not a whole number of points");
        return 1;
    }
    n = (size_t)sz / 16u;
    pts = malloc(n * 16u + 16u);
    if (pts == NULL || fread(pts, 16u, n, f) != n) {
        fprintf(stderr, "good-ground: cannot read %s\n", scan);
        fclose(f);
        return release(ws, pts, 1);
    }
    fclose(f);
    bytes = good_ground_workspace_bytes(&cfg);
    ws = malloc(bytes);
    if (ws == NULL || good_ground_init(&st, &cfg, ws, bytes) < 0) {
        fprintf(stderr, "good-ground: bad configuration\n");
        return release(ws, pts, 1);
    }
    if (have_area && good_ground_set_area(&st, area[0], area[1], area[2], area[3]) != GOOD_OK) {
        fprintf(stderr, "good-ground: --area %g,%g,%g,%g overlaps no cell of the grid ([%g, %g] x [%g, %g] m)\n",
                (double)area[0], (double)area[1], (double)area[2], (double)area[3], (double)cfg.x_min,
                (double)cfg.x_max, (double)cfg.y_min, (double)cfg.y_max);
        return release(ws, pts, CLI_EXIT_USAGE);
    }
    if (good_ground_step(&st, pts, n, 4) < 0) {
        return release(ws, pts, 1);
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
            return release(ws, pts, 1);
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
            return release(ws, pts, 1);
        }
        while (fgets(line, sizeof line, q) != NULL) {
            char *end;
            n_query++;
            const float x = strtof(line, &end);
            const float y = strtof(end, NULL);
            if (!isfinite(x) || !isfinite(y) || end == line) {
                puts("nan-input");
                continue;
            }
            printf("%.4f\n", (double)good_ground_z(&st, x, y));
        }
        fclose(q);
        if (n_query == 0u) {
            fprintf(stderr, "good-ground: %s: no lines (0 bytes read)\n", query);
            return release(ws, pts, 1);
        }
    }
    return release(ws, pts, 0);
}
