/* SPDX-License-Identifier: MIT */
/* Grid ground height: two lowest heights per cell, slope check, bounded fill. */
#include <math.h>
#include <string.h>

#include "good/good_geometry.h"
#include "good/good_ground.h"
#include "good_core_internal.h"

void good_ground_config_default(good_ground_config_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    cfg->x_min = -50.0f;
    cfg->x_max = 50.0f;
    cfg->y_min = -50.0f;
    cfg->y_max = 50.0f;
    cfg->cell_m = 0.5f;
    cfg->z_min = -4.0f;
    cfg->z_max = 1.0f;
    cfg->max_slope = 0.05f;  /* measured on KITTI 0001 + object 000000: docs/stages/ground.md */
    cfg->step_tol_m = 0.05f;
    cfg->plane[0] = -1.73f;
    cfg->plane[1] = 0.0f;
    cfg->plane[2] = 0.0f;
    cfg->fill_passes = 8;
    cfg->clear_radius_cells = 4;
}

static bool dims(const good_ground_config_t *c, uint16_t *nx, uint16_t *ny)
{
    float fx, fy;
    if (!(c->cell_m > 0.0f) || !(c->x_max > c->x_min) || !(c->y_max > c->y_min) || !isfinite(c->x_min) ||
        !isfinite(c->x_max) || !isfinite(c->y_min) || !isfinite(c->y_max)) {
        return false;
    }
    fx = ceilf((c->x_max - c->x_min) / c->cell_m);
    fy = ceilf((c->y_max - c->y_min) / c->cell_m);
    if (!(fx >= 1.0f && fx <= 4096.0f && fy >= 1.0f && fy <= 4096.0f)) {
        return false;
    }
    *nx = (uint16_t)fx;
    *ny = (uint16_t)fy;
    return true;
}

size_t good_ground_workspace_bytes(const good_ground_config_t *cfg)
{
    uint16_t nx, ny;
    if (cfg == NULL || !dims(cfg, &nx, &ny)) {
        return 0;
    }
    return GOOD_GROUND_WORKSPACE_BYTES(nx, ny);
}

good_status_t good_ground_init(good_ground_state_t *st, const good_ground_config_t *cfg, void *ws, size_t bytes)
{
    uint16_t nx, ny;
    size_t n;
    GOOD_ASSERT_OR_RETURN(st != NULL && cfg != NULL, GOOD_ERR_INVAL);
    (void)memset(st, 0, sizeof *st);
    if (!dims(cfg, &nx, &ny) || !(cfg->max_slope > 0.0f) || !(cfg->step_tol_m >= 0.0f) ||
        !(cfg->z_max > cfg->z_min) || cfg->fill_passes > 64u || cfg->clear_radius_cells < 1u ||
        cfg->clear_radius_cells > 16u || !isfinite(cfg->plane[0]) ||
        !isfinite(cfg->plane[1]) || !isfinite(cfg->plane[2])) {
        return GOOD_ERR_INVAL;
    }
    n = (size_t)nx * ny;
    if (ws == NULL || bytes < GOOD_GROUND_WORKSPACE_BYTES(nx, ny) || ((uintptr_t)ws % sizeof(float)) != 0u) {
        return GOOD_ERR_WORKSPACE;
    }
    st->z = (float *)ws;
    st->lo1 = st->z + n;
    st->lo2 = st->lo1 + n;
    st->nx = nx;
    st->ny = ny;
    st->cfg = cfg;
    return GOOD_OK;
}

/* Phase 1, one pass over the points: the two lowest heights per cell, kept as interleaved pairs in
 * lo1..lo2 (one cache line per point instead of two) and updated without branches:
 * lo_b = min(lo_b, max(lo_a, z)), lo_a = min(lo_a, z); then z = the second lowest (or the lowest). */
static void cell_lows(good_ground_state_t *st, const float *pts, size_t n_pts, size_t stride)
{
    const good_ground_config_t *c = st->cfg;
    const size_t n = (size_t)st->nx * st->ny;
    const float inv = 1.0f / c->cell_m;
    float *lo = st->lo1; /* 2 n floats: lo1 and lo2 are contiguous */
    const float fnx = (float)st->nx, fny = (float)st->ny;
    /* locals: the points are floats, and so are the config fields (aliasing) */
    const float x0 = c->x_min, y0 = c->y_min, zlo = c->z_min, zhi = c->z_max;
    const size_t nxs = st->nx;
    uint32_t used = 0, rejected = 0;
    size_t i;
    for (i = 0; i < 2u * n; i++) {
        lo[i] = INFINITY;
    }
    for (i = 0; i < n_pts; i++) {
        const float *p = pts + i * stride;
        const float z = p[2];
        const float fx = (p[0] - x0) * inv, fy = (p[1] - y0) * inv;
        size_t k;
        if (!(fx >= 0.0f && fy >= 0.0f && fx < fnx && fy < fny && z >= zlo && z <= zhi)) {
            /* outside the area or the height band; NaN fails every comparison */
            if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(z)) {
                rejected++;
            }
            continue;
        }
        k = 2u * ((size_t)fy * nxs + (size_t)fx);
        {
            const float a = lo[k], b = lo[k + 1u];
            const float hi = a > z ? a : z; /* all finite here: plain compares (minss / maxss) */
            lo[k + 1u] = b < hi ? b : hi;
            lo[k] = a < z ? a : z;
        }
        used++;
    }
    st->n_points_used = used;
    st->n_points_rejected = rejected;
    for (i = 0; i < n; i++) {
        const float a = lo[2u * i], b = lo[2u * i + 1u];
        st->z[i] = isfinite(b) ? b : isfinite(a) ? a : NAN;
    }
}

/* Phase 2: clear cells that stand above the lowest cell of their (2r+1)^2 neighbourhood more than the
 * slope allows (no ground return under a car roof, a wall, a bush). Separable minimum: rows into lo1,
 * columns into lo2 (the raw lows are no longer needed). */
static void clear_steep(good_ground_state_t *st)
{
    const good_ground_config_t *c = st->cfg;
    const size_t n = (size_t)st->nx * st->ny;
    const int rad = (int)c->clear_radius_cells;
    const float lim = c->step_tol_m + c->max_slope * (float)rad * c->cell_m;
    const int nx = (int)st->nx, ny = (int)st->ny;
    int x, y, d;
    size_t i;
    for (y = 0; y < ny; y++) { /* shifted whole-row minima: contiguous, vectorisable */
        const float *row = st->z + (size_t)y * (size_t)nx;
        float *out = st->lo1 + (size_t)y * (size_t)nx;
        for (x = 0; x < nx; x++) {
            out[x] = row[x] < INFINITY ? row[x] : INFINITY; /* NaN (no ground) -> +inf */
        }
        for (d = 1; d <= rad && d < nx; d++) {
            for (x = 0; x + d < nx; x++) { /* right neighbour d away */
                const float v = row[x + d];
                out[x] = v < out[x] ? v : out[x]; /* NaN compares false: skipped */
            }
            for (x = d; x < nx; x++) { /* left neighbour */
                const float v = row[x - d];
                out[x] = v < out[x] ? v : out[x];
            }
        }
    }
    for (y = 0; y < ny; y++) {
        const int lo_y = y - rad < 0 ? 0 : y - rad, hi_y = y + rad >= ny ? ny - 1 : y + rad;
        float *out = st->lo2 + (size_t)y * (size_t)nx;
        for (x = 0; x < nx; x++) {
            out[x] = INFINITY;
        }
        for (d = lo_y; d <= hi_y; d++) { /* row by row: contiguous, vectorisable */
            const float *in = st->lo1 + (size_t)d * (size_t)nx;
            for (x = 0; x < nx; x++) {
                out[x] = in[x] < out[x] ? in[x] : out[x];
            }
        }
    }
    for (i = 0; i < n; i++) {
        if (st->z[i] - st->lo2[i] > lim) {
            st->z[i] = NAN;
        }
    }
}

/* Phase 3, bounded fill: every empty cell takes the value of its nearest cell with ground (city-block
 * distance, two sweeps), up to fill_passes cells away; beyond, the plane. lo1 holds the distance, lo2
 * the value. */
static void fill_empty(good_ground_state_t *st)
{
    const good_ground_config_t *c = st->cfg;
    const size_t n = (size_t)st->nx * st->ny;
    const int nx = (int)st->nx, ny = (int)st->ny;
    const float dmax = (float)c->fill_passes;
    int x, y;
    size_t i;
    for (i = 0; i < n; i++) {
        const bool known = !isnan(st->z[i]);
        st->lo1[i] = known ? 0.0f : INFINITY;
        st->lo2[i] = known ? st->z[i] : 0.0f;
    }
    for (y = 0; y < ny; y++) { /* forward: from the left and from above */
        for (x = 0; x < nx; x++) {
            const size_t k = (size_t)y * (size_t)nx + (size_t)x;
            if (x > 0 && st->lo1[k - 1] + 1.0f < st->lo1[k]) {
                st->lo1[k] = st->lo1[k - 1] + 1.0f;
                st->lo2[k] = st->lo2[k - 1];
            }
            if (y > 0 && st->lo1[k - (size_t)nx] + 1.0f < st->lo1[k]) {
                st->lo1[k] = st->lo1[k - (size_t)nx] + 1.0f;
                st->lo2[k] = st->lo2[k - (size_t)nx];
            }
        }
    }
    for (y = ny - 1; y >= 0; y--) { /* backward: from the right and from below */
        for (x = nx - 1; x >= 0; x--) {
            const size_t k = (size_t)y * (size_t)nx + (size_t)x;
            if (x + 1 < nx && st->lo1[k + 1] + 1.0f < st->lo1[k]) {
                st->lo1[k] = st->lo1[k + 1] + 1.0f;
                st->lo2[k] = st->lo2[k + 1];
            }
            if (y + 1 < ny && st->lo1[k + (size_t)nx] + 1.0f < st->lo1[k]) {
                st->lo1[k] = st->lo1[k + (size_t)nx] + 1.0f;
                st->lo2[k] = st->lo2[k + (size_t)nx];
            }
        }
    }
    /* filled within reach: the nearest value; beyond: the plane */
    for (y = 0; y < ny; y++) {
        const float cy = c->y_min + ((float)y + 0.5f) * c->cell_m;
        for (x = 0; x < nx; x++) {
            const size_t k = (size_t)y * (size_t)nx + (size_t)x;
            if (!isnan(st->z[k])) {
                continue;
            }
            st->z[k] = st->lo1[k] <= dmax ? st->lo2[k]
                                           : good_plane_z(c->plane, c->x_min + ((float)x + 0.5f) * c->cell_m, cy);
        }
    }
}

good_status_t good_ground_step(good_ground_state_t *st, const float *pts, size_t n_pts, size_t stride)
{
    GOOD_ASSERT_OR_RETURN(st != NULL && st->cfg != NULL, GOOD_ERR_INVAL);
    GOOD_ASSERT_OR_RETURN((pts != NULL || n_pts == 0u) && stride >= 3u, GOOD_ERR_INVAL);
    st->n_points_used = st->n_points_rejected = 0;
    cell_lows(st, pts, n_pts, stride); /* the two lowest heights per cell */
    clear_steep(st);                   /* cells above the slope limit cleared */
    fill_empty(st);                    /* empty cells from their nearest ground cell, or the plane */
    return GOOD_OK;
}

float good_ground_z(const good_ground_state_t *st, float x, float y)
{
    const good_ground_config_t *c = st->cfg;
    float fx, fy, tx, ty;
    int x0, y0, x1, y1;
    if (c == NULL || !isfinite(x) || !isfinite(y)) {
        return NAN;
    }
    fx = (x - c->x_min) / c->cell_m - 0.5f;
    fy = (y - c->y_min) / c->cell_m - 0.5f;
    if (!(fx > -1.0f && fy > -1.0f && fx < (float)st->nx && fy < (float)st->ny)) {
        return good_plane_z(c->plane, x, y);
    }
    x0 = (int)floorf(fx);
    y0 = (int)floorf(fy);
    tx = fx - (float)x0;
    ty = fy - (float)y0;
    x1 = x0 + 1;
    y1 = y0 + 1;
    if (x0 < 0) {
        x0 = 0;
    }
    if (y0 < 0) {
        y0 = 0;
    }
    if (x1 >= (int)st->nx) {
        x1 = (int)st->nx - 1;
    }
    if (y1 >= (int)st->ny) {
        y1 = (int)st->ny - 1;
    }
    {
        const float z00 = st->z[(size_t)y0 * st->nx + (size_t)x0], z10 = st->z[(size_t)y0 * st->nx + (size_t)x1];
        const float z01 = st->z[(size_t)y1 * st->nx + (size_t)x0], z11 = st->z[(size_t)y1 * st->nx + (size_t)x1];
        return (1.0f - ty) * ((1.0f - tx) * z00 + tx * z10) + ty * ((1.0f - tx) * z01 + tx * z11);
    }
}

float good_ground_height(const good_ground_state_t *st, const float p[3])
{
    return p[2] - good_ground_z(st, p[0], p[1]);
}

float good_ground_mean_z(const good_ground_state_t *st, float x, float y, float r)
{
    const good_ground_config_t *c = st->cfg;
    const int rc = (int)ceilf(r / c->cell_m);
    float s = 0.0f;
    int n = 0, dx, dy;
    if (!isfinite(x) || !isfinite(y) || !(r >= 0.0f) || rc > 64) {
        return good_ground_z(st, x, y);
    }
    for (dy = -rc; dy <= rc; dy++) {
        for (dx = -rc; dx <= rc; dx++) {
            const float px = x + (float)dx * c->cell_m, py = y + (float)dy * c->cell_m;
            if ((float)(dx * dx + dy * dy) * c->cell_m * c->cell_m <= r * r) {
                s += good_ground_z(st, px, py);
                n++;
            }
        }
    }
    return n > 0 ? s / (float)n : good_ground_z(st, x, y);
}
