/* SPDX-License-Identifier: MIT */
/* Grid ground height: two lowest heights per cell, slope check, bounded fill. */
#include <math.h>
#include <string.h>

#include "good/good_geometry.h"
#include "good/good_ground.h"
#include "good_core_internal.h"

good_status_t good_ground_config_default_checked(good_ground_config_t *cfg, size_t config_bytes, uint32_t abi_fp)
{
    GOOD_ABI_CHECK(config_bytes, sizeof(good_ground_config_t), abi_fp, GOOD_ABI_FP_GROUND);
    if (cfg == NULL) {
        return GOOD_ERR_INVAL;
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
    return GOOD_OK;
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

good_status_t good_ground_init_checked(good_ground_state_t *st, const good_ground_config_t *cfg, void *ws, size_t bytes,
                                       size_t state_bytes, uint32_t abi_fp)
{
    uint16_t nx, ny;
    size_t n;
    GOOD_ABI_CHECK(state_bytes, sizeof(good_ground_state_t), abi_fp, GOOD_ABI_FP_GROUND);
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
    st->ax1 = nx;
    st->ay1 = ny;
    st->cfg = cfg;
    return GOOD_OK;
}

/* [lo, hi] (m) along one axis of the grid -> the cells [*c0, *c1) that overlap it (false: none) */
static bool area_cells(float lo, float hi, float origin, float cell, uint16_t n, uint16_t *c0, uint16_t *c1)
{
    const double a = floor(((double)lo - (double)origin) / (double)cell);
    const double b = floor(((double)hi - (double)origin) / (double)cell) + 1.0;
    const double a0 = (a < 0.0) ? 0.0 : a;
    const double b1 = (b > (double)n) ? (double)n : b;
    const bool some = b1 > a0;
    if (some) {
        *c0 = (uint16_t)a0;
        *c1 = (uint16_t)b1;
    }
    return some;
}

good_status_t good_ground_set_area(good_ground_state_t *st, float x0, float x1, float y0, float y1)
{
    good_status_t rc = GOOD_ERR_INVAL;
    uint16_t ax0 = 0;
    uint16_t ax1 = 0;
    uint16_t ay0 = 0;
    uint16_t ay1 = 0;
    const bool finite = (isfinite(x0) != 0) && (isfinite(x1) != 0) && (isfinite(y0) != 0) && (isfinite(y1) != 0);
    if ((st != NULL) && (st->cfg != NULL) && finite && (x1 >= x0) && (y1 >= y0) &&
        area_cells(x0, x1, st->cfg->x_min, st->cfg->cell_m, st->nx, &ax0, &ax1) &&
        area_cells(y0, y1, st->cfg->y_min, st->cfg->cell_m, st->ny, &ay0, &ay1)) {
        st->ax0 = ax0;
        st->ax1 = ax1;
        st->ay0 = ay0;
        st->ay1 = ay1;
        rc = GOOD_OK;
    }
    return rc;
}

/* The cells that hold points: columns [x0, x1), rows [y0, y1) (empty when x0 >= x1). Every later phase
 * works inside this box, or inside it grown by the fill reach: the cells beyond get the plane. */
typedef struct ground_box {
    int x0, x1, y0, y1;
} ground_box_t;

/* Distances of the fill are small integers kept in bytes (character type: may alias the float
 * workspace); any distance beyond fill_passes (<= 64) only has to stay beyond it. */
#define GROUND_FAR 255u
#define GROUND_NONE 1048576u /* a distance beyond any fill: nothing on that side */
/* Columns per chunk of a row in the fill (its keys and its plane on the stack: 1 KiB) */
#define GROUND_CHUNK 128

/* Same expression as good_plane_z (bitwise equal), inlined: the fill writes it for most cells. */
static float plane_at(const good_ground_config_t *c, int x, float cy)
{
    const float cx = c->x_min + ((float)x + 0.5f) * c->cell_m;
    return c->plane[0] + (c->plane[1] * cx) + (c->plane[2] * cy);
}

/* Points per block of phase 1: their cell offsets are computed first (a loop without stores to the
 * grid: vectorisable), then applied; 64 from each quarter of the scan. */
#define GROUND_BLOCK 256u

/* Phase 1a, one block of points: per point the offset of its pair in lo1 (even), or 1 for a point outside
 * the area or the height band (applied to cell 0 as +inf: no change), and the counts; no branch, no
 * store to the grid: vectorisable. The box is not reduced here (SSE2 has no 32-bit integer min / max:
 * four reductions were a quarter of the loop's instructions): used_box finds it in the grid. */
static void block_offsets(const good_ground_state_t *st, const float *pts, size_t m, size_t stride,
                          uint32_t idle, uint32_t *off, uint32_t *used, uint32_t *rejected)
{
    const good_ground_config_t *c = st->cfg;
    const float inv = 1.0f / c->cell_m;
    /* the area's cells (good_ground_set_area; the whole grid by default): the same cell of every point as
     * without it, since the offsets are still taken from the grid's origin */
    const float fx0 = (float)st->ax0, fy0 = (float)st->ay0, fx1 = (float)st->ax1, fy1 = (float)st->ay1;
    /* locals: the points are floats, and so are the config fields (aliasing) */
    const float x0 = c->x_min, y0 = c->y_min, zlo = c->z_min, zhi = c->z_max;
    const uint16_t nx16 = st->nx;
    uint32_t u = 0, r = 0;
    size_t j;
    for (j = 0; j < m; j++) {
        const float *p = pts + j * stride;
        const float z = p[2];
        const float fx = (p[0] - x0) * inv, fy = (p[1] - y0) * inv;
        /* outside the area or the height band; NaN fails every comparison */
        const bool ok = ((fx >= fx0) & (fy >= fy0) & (fx < fx1) & (fy < fy1) & (z >= zlo) & (z <= zhi)) != 0;
        const int ix = (int)(ok ? fx : 0.0f), iy = (int)(ok ? fy : 0.0f); /* floor: >= 0 */
        /* 16 x 16 -> 32 bit multiply (SSE2 has it; not 32 x 32) */
        off[j] = ok ? 2u * ((uint32_t)(uint16_t)iy * nx16 + (uint32_t)ix) : idle;
        u += ok ? 1u : 0u;
        /* non-finite: p - p is NaN for an Inf or a NaN, 0 for any finite p (fewer instructions than three
         * isfinite; the same count) */
        r += isnan((p[0] - p[0]) + (p[1] - p[1]) + (z - z)) ? 1u : 0u;
    }
    *used += u;
    *rejected += r;
}

/* Whether row y of the grid holds a point (a count over the row: vectorisable, no early exit) */
static bool row_used(const float *lo, int nx, int y)
{
    const size_t row = 2u * (size_t)y * (size_t)nx;
    uint32_t k = 0;
    int x;
    for (x = 0; x < nx; x++) {
        k += (lo[row + (2u * (size_t)x)] < INFINITY) ? 1u : 0u;
    }
    return k > 0u;
}

/* The box of the cells that hold points, from the grid after phase 1: a cell holds a used point exactly
 * when its lowest height is finite. The rows from both ends until one holds a point, then per row only
 * the cells left of the box so far and right of it: on a full scan a few hundred cells, at most the
 * grid once. */
static void used_box(const good_ground_state_t *st, ground_box_t *box)
{
    const int nx = (int)st->nx, ny = (int)st->ny;
    const float *lo = st->lo1;
    int x, y, y0 = 0, y1 = ny, x0 = nx, x1 = 0;
    while ((y0 < ny) && !row_used(lo, nx, y0)) {
        y0++;
    }
    if (y0 == ny) { /* no point used: an empty box */
        y1 = 0;
    }
    while ((y1 > y0) && !row_used(lo, nx, y1 - 1)) {
        y1--;
    }
    for (y = y0; y < y1; y++) {
        const size_t row = 2u * (size_t)y * (size_t)nx;
        for (x = 0; x < x0; x++) {
            if (lo[row + (2u * (size_t)x)] < INFINITY) {
                x0 = x;
                break;
            }
        }
        for (x = nx - 1; x >= x1; x--) {
            if (lo[row + (2u * (size_t)x)] < INFINITY) {
                x1 = x + 1;
                break;
            }
        }
    }
    box->x0 = x0;
    box->x1 = x1;
    box->y0 = y0;
    box->y1 = y1;
}

/* Phase 1, one pass over the points: the two lowest heights per cell, kept as interleaved pairs in
 * lo1..lo2 (one cache line per point instead of two) and updated without branches:
 * lo_b = min(lo_b, max(lo_a, z)), lo_a = min(lo_a, z). The four quarters of the scan are applied in
 * turn, so that a run of points in one cell (a near ring: tens of points per cell) is four chains of
 * stores, not one (four: 6 % faster than two halves on a full scan); the two lowest of a cell do not
 * depend on the order. */
#define GROUND_STREAMS 4u
static void cell_lows(good_ground_state_t *st, const float *pts, size_t n_pts, size_t stride, ground_box_t *box)
{
    const size_t n = (size_t)st->nx * st->ny, q = (n_pts + GROUND_STREAMS - 1u) / GROUND_STREAMS;
    const size_t part = GROUND_BLOCK / GROUND_STREAMS;
    float *lo = st->lo1; /* 2 n floats: lo1 and lo2 are contiguous */
    uint32_t off[GROUND_BLOCK]; /* each quarter's block in turn */
    /* a point not used goes to its quarter's own cell (0..3, unchanged by +inf): four short store chains
     * instead of one through cell 0 */
    const uint32_t idle[GROUND_STREAMS] = {1u, n > 1u ? 3u : 1u, n > 2u ? 5u : 1u, n > 3u ? 7u : 1u};
    uint32_t used = 0, rejected = 0;
    size_t i, j, s;
    for (i = 0; i < 2u * n; i++) {
        lo[i] = INFINITY;
    }
    for (i = 0; i < q; i += part) {
        const float *ps[GROUND_STREAMS];
        for (s = 0; s < GROUND_STREAMS; s++) {
            const size_t b0 = s * q + i, e = (s + 1u) * q < n_pts ? (s + 1u) * q : n_pts;
            const size_t m = b0 < e ? (e - b0 < part ? e - b0 : part) : 0u;
            ps[s] = pts + b0 * stride;
            if (stride == 4u) { /* the usual layout (x y z intensity): a constant stride vectorises */
                block_offsets(st, ps[s], m, 4u, idle[s], off + s * part, &used, &rejected);
            } else {
                block_offsets(st, ps[s], m, stride, idle[s], off + s * part, &used, &rejected);
            }
            for (j = m; j < part; j++) {
                off[s * part + j] = idle[s]; /* no point */
            }
        }
        for (j = 0; j < part; j++) {
            for (s = 0; s < GROUND_STREAMS; s++) {
                const uint32_t o = off[s * part + j];
                float *cc = lo + (o & ~1u);
                const float zz = (o & 1u) != 0u ? INFINITY : ps[s][j * stride + 2u];
                const float a = cc[0], b = cc[1], hi = a > zz ? a : zz; /* never NaN: +inf for the rest */
                cc[1] = b < hi ? b : hi;
                cc[0] = a < zz ? a : zz;
            }
        }
    }
    st->n_points_used = used;
    st->n_points_rejected = rejected;
    used_box(st, box);
}

/* z of the cells of rect: inside box the second lowest height (or the lowest), NaN elsewhere. */
static void cell_z(good_ground_state_t *st, const ground_box_t *box, const ground_box_t *rect)
{
    const size_t nx = st->nx;
    int x, y;
    for (y = rect->y0; y < rect->y1; y++) {
        float *z = st->z + (size_t)y * nx;
        const float *lo = st->lo1 + 2u * (size_t)y * nx;
        const bool in_rows = y >= box->y0 && y < box->y1;
        for (x = rect->x0; x < rect->x1; x++) {
            const float a = lo[2 * x], b = lo[2 * x + 1];
            z[x] = !in_rows || x < box->x0 || x >= box->x1 ? NAN : isfinite(b) ? b : isfinite(a) ? a : NAN;
        }
    }
}

/* out[x] = min(in[x - b], in[x], in[x + b]) over the columns [x0, x1), a neighbour outside taken at the
 * nearest edge: in[] holds minima of radius a >= (b - 1) / 2 clipped to [x0, x1), and the edge cell's
 * window covers what the missing neighbour's did inside [x0, x1) without reaching past the new radius. */
static void row_min3(const float *in, float *out, int x0, int x1, int b)
{
    int x;
    for (x = x0; x < x1; x++) {
        const int xl = x - b < x0 ? x0 : x - b, xr = x + b >= x1 ? x1 - 1 : x + b;
        /* cppcheck-suppress knownConditionTrueFalse ; false positive: true once x >= x0 + b (docs/STATIC_ANALYSIS.md) */
        if (xl == x - b && xr == x + b) {
            break; /* the interior: below */
        }
        out[x] = in[xl] < in[x] ? in[xl] : in[x];
        out[x] = in[xr] < out[x] ? in[xr] : out[x];
    }
    for (; x + b < x1; x++) { /* contiguous, vectorisable */
        const float l = in[x - b], m = in[x], r = in[x + b];
        const float lm = l < m ? l : m;
        out[x] = r < lm ? r : lm;
    }
    for (; x < x1; x++) {
        const int xl = x - b < x0 ? x0 : x - b, xr = x1 - 1;
        out[x] = in[xl] < in[x] ? in[xl] : in[x];
        out[x] = in[xr] < out[x] ? in[xr] : out[x];
    }
}

/* The shifts that grow a minimum's radius from 0 to rad, by 3-way minima of shifted copies: a radius a
 * becomes a + b with b <= 2a + 1 (the three windows touch); returns their count (at most 5 for 16). */
static int min_shifts(int rad, int shift[8])
{
    int a = 0, k = 0;
    while (a < rad && k < 8) {
        const int b = 2 * a + 1 < rad - a ? 2 * a + 1 : rad - a;
        shift[k++] = b;
        a += b;
    }
    return k;
}

/* Phase 2: clear cells that stand above the lowest cell of their (2r+1)^2 neighbourhood more than the
 * slope allows (no ground return under a car roof, a wall, a bush). Separable minimum over the box
 * (cells outside it have no ground), each way in a few 3-way minima of shifted copies (radius 1, then
 * 4, ...: two passes for the default 4): rows into lo1 (lo2 for the passes before the last), columns
 * between lo1 and lo2, the last column pass compared with z directly. Minima are exact: the same
 * cells are cleared as with any other order. */
static void clear_steep(good_ground_state_t *st, const ground_box_t *box)
{
    const good_ground_config_t *c = st->cfg;
    const int rad = (int)c->clear_radius_cells;
    const float lim = c->step_tol_m + c->max_slope * (float)rad * c->cell_m;
    const size_t nx = st->nx;
    const int x0 = box->x0, x1 = box->x1, y0 = box->y0, y1 = box->y1;
    int shift[8], n_shift, x, y, k;
    const float *in;
    float *buf[2];
    if (x0 >= x1) {
        return;
    }
    n_shift = min_shifts(rad, shift);
    for (y = y0; y < y1; y++) {
        const float *row = st->z + (size_t)y * nx;
        float *t = st->lo2 + (size_t)y * nx, *r = st->lo1 + (size_t)y * nx;
        float *from = n_shift % 2 == 0 ? r : t, *to = n_shift % 2 == 0 ? t : r; /* ends in lo1 */
        for (x = x0; x < x1; x++) {
            from[x] = row[x] < INFINITY ? row[x] : INFINITY; /* NaN (no ground) -> +inf */
        }
        for (k = 0; k < n_shift; k++) {
            float *tmp;
            row_min3(from, to, x0, x1, shift[k]);
            tmp = from;
            from = to;
            to = tmp;
        }
    }
    /* columns: whole row segments at once (contiguous, vectorisable) */
    buf[0] = st->lo1;
    buf[1] = st->lo2;
    for (k = 0; k < n_shift; k++) {
        const int b = shift[k];
        in = buf[k % 2];
        for (y = y0; y < y1; y++) {
            const float *mid = in + (size_t)y * nx;
            /* a neighbour row outside the box: the box's edge row (row_min3) */
            const float *up = in + (size_t)(y - b >= y0 ? y - b : y0) * nx;
            const float *dn = in + (size_t)(y + b < y1 ? y + b : y1 - 1) * nx;
            if (k + 1 < n_shift) {
                float *out = buf[(k + 1) % 2] + (size_t)y * nx;
                for (x = x0; x < x1; x++) {
                    float m = mid[x];
                    m = up[x] < m ? up[x] : m;
                    out[x] = dn[x] < m ? dn[x] : m;
                }
            } else {
                float *z = st->z + (size_t)y * nx;
                for (x = x0; x < x1; x++) {
                    float m = mid[x];
                    m = up[x] < m ? up[x] : m;
                    m = dn[x] < m ? dn[x] : m;
                    z[x] = z[x] - m > lim ? NAN : z[x]; /* NaN stays NaN */
                }
            }
        }
    }
}

/* Phase 3, bounded fill: every empty cell takes the value of its nearest cell with ground (city-block
 * distance, two sweeps), up to fill_passes cells away; beyond, the plane. Only the rectangle rect (the
 * box grown by fill_passes) can be within reach: the sweeps stay in it (the distances inside a
 * rectangle are the grid's) and every cell outside gets the plane. Per cell the candidates are its own
 * value, the one before it in the row and the one from the row before, in this order of preference on a
 * tie (the order of the two sweeps' comparisons): key = 4 distance + rank, and the row's chain (the only
 * serial part) is one add, one compare and one select per cell. Each row goes in chunks of
 * GROUND_CHUNK cells: first own against up (down) for the whole chunk, a loop on integers only that gcc
 * vectorises (a select of floats beside it is not if-converted), then the chain, which takes the value
 * the key names; then z from the distances and the values, or the plane. lo1 holds the distances
 * (bytes), lo2 the values; the backward sweep writes z. */
static void fill_empty(good_ground_state_t *st, const ground_box_t *rect)
{
    const good_ground_config_t *c = st->cfg;
    const int nx = (int)st->nx, ny = (int)st->ny;
    const int dmax = (int)c->fill_passes;
    const int X0 = rect->x0, X1 = rect->x1, Y0 = rect->y0, Y1 = rect->y1;
    uint8_t *dist = (uint8_t *)(void *)st->lo1;
    float *val = st->lo2;
    uint32_t mk[GROUND_CHUNK]; /* one chunk of a row: the key of the better of own and up (down) */
    float pl[GROUND_CHUNK];    /* the plane under that chunk */
    const size_t snx = (size_t)nx;
    int x, y, xa, xb;
    (void)memset(mk, 0, sizeof mk); /* (clang-tidy cannot see that every read follows a write) */
    for (y = Y0; y < Y1; y++) { /* forward: from the left and from above */
        uint32_t dl = GROUND_NONE; /* nothing left of the rectangle */
        float vl = 0.0f;
        for (xa = X0; xa < X1; xa = xb) {
            const size_t k0 = ((size_t)y * snx) + (size_t)xa;
            const int w = X1 - xa > GROUND_CHUNK ? GROUND_CHUNK : X1 - xa;
            xb = xa + w;
            for (x = 0; x < w; x++) { /* own against up: no chain, integers only: vectorisable */
                const size_t k = k0 + (size_t)x;
                const uint32_t nan_z = isnan(st->z[k]) ? 1u : 0u;
                const uint32_t own = (0u - nan_z) & (4u * GROUND_FAR); /* 4 x own distance: 0 or far */
                /* up: key 4 (d + 1) + 2; none above the rectangle's first row */
                const uint32_t up = y > Y0 ? 4u * ((uint32_t)dist[k - snx] + 1u) + 2u : 4u * GROUND_NONE;
                mk[x] = up < own ? up : own; /* own value first on a tie */
            }
            for (x = 0; x < w; x++) { /* the row's chain: against the left neighbour */
                const size_t k = k0 + (size_t)x;
                const uint32_t m = mk[x];
                const float mv = (m & 2u) != 0u ? val[k - snx] : st->z[k]; /* the value the key names */
                const bool left = 4u * dl + 5u < m; /* the left neighbour's key: 4 (dl + 1) + 1 */
                dl = left ? dl + 1u : m >> 2;
                vl = left ? vl : mv;
                dist[k] = (uint8_t)(dl < GROUND_FAR ? dl : GROUND_FAR);
                val[k] = vl;
            }
        }
    }
    for (y = Y1 - 1; y >= Y0; y--) { /* backward: from the right and from below; writes z */
        const float cy = c->y_min + ((float)y + 0.5f) * c->cell_m;
        uint32_t dr = GROUND_NONE;
        float vr = 0.0f;
        for (xb = X1; xb > X0; xb = xa) {
            const int w = xb - X0 > GROUND_CHUNK ? GROUND_CHUNK : xb - X0;
            size_t k0;
            xa = xb - w;
            k0 = ((size_t)y * snx) + (size_t)xa;
            for (x = 0; x < w; x++) { /* own against down: no chain, integers only: vectorisable */
                const size_t k = k0 + (size_t)x;
                const uint32_t own = 4u * (uint32_t)dist[k];
                const uint32_t down = y + 1 < Y1 ? 4u * ((uint32_t)dist[k + snx] + 1u) + 2u : 4u * GROUND_NONE;
                mk[x] = down < own ? down : own;
            }
            for (x = w - 1; x >= 0; x--) { /* the row's chain: against the right neighbour */
                const size_t k = k0 + (size_t)x;
                const uint32_t m = mk[x];
                const float mv = (m & 2u) != 0u ? val[k + snx] : val[k];
                const bool right = 4u * dr + 5u < m;
                dr = right ? dr + 1u : m >> 2;
                vr = right ? vr : mv;
                dist[k] = (uint8_t)(dr < GROUND_FAR ? dr : GROUND_FAR);
                val[k] = vr;
            }
            for (x = 0; x < w; x++) {
                pl[x] = plane_at(c, xa + x, cy);
            }
            for (x = 0; x < w; x++) { /* within reach: the nearest value, else the plane; vectorisable */
                const size_t k = k0 + (size_t)x;
                const float v = val[k];
                const float q = pl[x];
                st->z[k] = ((int)dist[k] <= dmax) ? v : q;
            }
        }
    }
    for (y = 0; y < ny; y++) { /* beyond reach: the plane */
        const float cy = c->y_min + ((float)y + 0.5f) * c->cell_m;
        float *z = st->z + (size_t)y * (size_t)nx;
        const bool in_rows = y >= Y0 && y < Y1;
        for (x = 0; x < (in_rows ? X0 : nx); x++) {
            z[x] = plane_at(c, x, cy);
        }
        for (x = in_rows ? X1 : nx; x < nx; x++) {
            z[x] = plane_at(c, x, cy);
        }
    }
}

good_status_t good_ground_step(good_ground_state_t *st, const float *pts, size_t n_pts, size_t stride)
{
    ground_box_t box, rect;
    int grow;
    GOOD_ASSERT_OR_RETURN(st != NULL && st->cfg != NULL, GOOD_ERR_INVAL);
    GOOD_ASSERT_OR_RETURN((pts != NULL || n_pts == 0u) && stride >= 3u, GOOD_ERR_INVAL);
    st->n_points_used = st->n_points_rejected = 0;
    cell_lows(st, pts, n_pts, stride, &box); /* the two lowest heights per cell */
    grow = (int)st->cfg->fill_passes;
    rect.x0 = box.x0 - grow < 0 ? 0 : box.x0 - grow;
    rect.x1 = box.x1 + grow > (int)st->nx ? (int)st->nx : box.x1 + grow;
    rect.y0 = box.y0 - grow < 0 ? 0 : box.y0 - grow;
    rect.y1 = box.y1 + grow > (int)st->ny ? (int)st->ny : box.y1 + grow;
    if (box.x0 >= box.x1) {
        rect.x0 = rect.x1 = rect.y0 = rect.y1 = 0;
    }
    cell_z(st, &box, &rect); /* z over the rectangle: NaN outside the box */
    clear_steep(st, &box);   /* cells above the slope limit cleared */
    fill_empty(st, &rect);   /* empty cells from their nearest ground cell, or the plane */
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
