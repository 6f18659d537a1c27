/* SPDX-License-Identifier: MIT */
/*
 * Convex-polygon and oriented-rectangle intersection, written once and
 * included twice by polygon.c: with REAL = float (suffix _f) and REAL = double
 * (suffix _d). The caller defines REAL, V (vector type), SFX(name), L(literal),
 * SQRT, SIN, COS, FABS, ISFINITE.
 */

static REAL SFX(cross)(V o, V a, V b)
{
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

static REAL SFX(area_signed)(const V *p, size_t n)
{
    REAL s = L(0.0);
    size_t i, j = n - 1u; /* j: the previous vertex (no modulo in the loop) */
    for (i = 0; i < n; j = i++) {
        s += p[j].x * p[i].y - p[j].y * p[i].x;
    }
    return L(0.5) * s;
}

/* Keeps the part of polygon in[0..n) on the left of the directed line a->b
 * (cross >= 0). Writes at most n + 1 vertices into out. */
static size_t SFX(clip_line)(const V *in, size_t n, V a, V b, V *out)
{
    size_t i, m = 0;
    REAL dq;
    if (n == 0u) {
        return 0u;
    }
    dq = SFX(cross)(a, b, in[0]);
    for (i = 0; i < n; i++) {
        const V p = in[i];
        const V q = in[i + 1u < n ? i + 1u : 0u];
        const REAL dp = dq;
        dq = SFX(cross)(a, b, q);
        if (dp >= L(0.0)) {
            out[m++] = p;
        }
        if ((dp >= L(0.0)) != (dq >= L(0.0))) {
            /* the edge crosses the line: dp and dq have opposite signs, so
             * dp - dq is not zero */
            const REAL t = dp / (dp - dq);
            V x;
            x.x = p.x + t * (q.x - p.x);
            x.y = p.y + t * (q.y - p.y);
            out[m++] = x;
        }
    }
    return m;
}

/* Keeps the part of in[0..n) where sign * coord <= h, coord = x (axis 0) or
 * y (axis 1). The axis-aligned special case of clip_line, cheaper and exact
 * in the clipped coordinate. */
GOOD_HOT_INLINE size_t SFX(clip_axis)(const V *in, size_t n, int axis, REAL sign, REAL h, V *out)
{
    size_t i, m = 0;
    REAL dq;
    if (n == 0u) {
        return 0u;
    }
    dq = h - sign * (axis == 0 ? in[0].x : in[0].y);
    for (i = 0; i < n; i++) {
        const V p = in[i];
        const V q = in[i + 1u < n ? i + 1u : 0u];
        const REAL dp = dq;
        dq = h - sign * (axis == 0 ? q.x : q.y);
        if (dp >= L(0.0)) {
            out[m++] = p;
        }
        if ((dp >= L(0.0)) != (dq >= L(0.0))) {
            const REAL t = dp / (dp - dq);
            V x;
            if (axis == 0) {
                x.x = sign * h;
                x.y = p.y + t * (q.y - p.y);
            } else {
                x.x = p.x + t * (q.x - p.x);
                x.y = sign * h;
            }
            out[m++] = x;
        }
    }
    return m;
}

/* Area of the intersection of convex p and q, both counter-clockwise. */
static REAL SFX(convex_inter_ccw)(const V *p, size_t np, const V *q, size_t nq)
{
    V buf[2][2u * GOOD_POLY_MAX_VERTS + 2u];
    size_t i, n = np;
    int cur = 0;
    REAL a;
    for (i = 0; i < np; i++) {
        buf[0][i] = p[i];
    }
    for (i = 0; i < nq && n > 0u; i++) {
        n = SFX(clip_line)(buf[cur], n, q[i], q[i + 1u < nq ? i + 1u : 0u], buf[1 - cur]);
        cur = 1 - cur;
    }
    if (n < 3u) {
        return L(0.0);
    }
    a = SFX(area_signed)(buf[cur], n);
    return a > L(0.0) ? a : L(0.0);
}

static good_status_t SFX(convex_inter)(const V *p, size_t np, const V *q, size_t nq, REAL *area)
{
    V pc[GOOD_POLY_MAX_VERTS], qc[GOOD_POLY_MAX_VERTS];
    size_t i;
    GOOD_ASSERT_OR_RETURN(area != NULL, GOOD_ERR_INVAL);
    *area = L(0.0);
    GOOD_ASSERT_OR_RETURN(p != NULL && q != NULL, GOOD_ERR_INVAL);
    GOOD_ASSERT_OR_RETURN(np >= 3u && np <= GOOD_POLY_MAX_VERTS, GOOD_ERR_INVAL);
    GOOD_ASSERT_OR_RETURN(nq >= 3u && nq <= GOOD_POLY_MAX_VERTS, GOOD_ERR_INVAL);
    for (i = 0; i < np; i++) {
        if (!ISFINITE(p[i].x) || !ISFINITE(p[i].y)) {
            return GOOD_ERR_RANGE;
        }
    }
    for (i = 0; i < nq; i++) {
        if (!ISFINITE(q[i].x) || !ISFINITE(q[i].y)) {
            return GOOD_ERR_RANGE;
        }
    }
    /* bring both to counter-clockwise order */
    for (i = 0; i < np; i++) {
        pc[i] = p[i];
    }
    if (SFX(area_signed)(pc, np) < L(0.0)) {
        for (i = 0; i < np; i++) {
            pc[i] = p[np - 1u - i];
        }
    }
    for (i = 0; i < nq; i++) {
        qc[i] = q[i];
    }
    if (SFX(area_signed)(qc, nq) < L(0.0)) {
        for (i = 0; i < nq; i++) {
            qc[i] = q[nq - 1u - i];
        }
    }
    *area = SFX(convex_inter_ccw)(pc, np, qc, nq);
    return GOOD_OK;
}

/*
 * Intersection area of two oriented rectangles given as (cx, cy, l, w, yaw).
 * Works in a's frame, where a is the axis-aligned [-l/2, l/2] x [-w/2, w/2]:
 * b's four corners are clipped by four axis-aligned half-planes. Translating
 * to a's centre first keeps the precision for coordinates of hundreds of
 * metres.
 */
static REAL SFX(rect_inter)(REAL acx, REAL acy, REAL al, REAL aw, REAL ayaw,
                         REAL bcx, REAL bcy, REAL bl, REAL bw, REAL byaw)
{
    V buf[2][8];
    const REAL dx = bcx - acx, dy = bcy - acy;
    const REAL ha = L(0.5) * al, hb = L(0.5) * aw;
    const REAL rr = L(0.5) * SQRT(bl * bl + bw * bw) + SQRT(ha * ha + hb * hb);
    REAL ca, sa, cb, sb, cx, cy, ex, ey, fx, fy, a;
    size_t n;
    /* cheap reject before any trigonometry: circumscribed circles apart */
    if (dx * dx + dy * dy > rr * rr) {
        return L(0.0);
    }
    SINCOS(ayaw, &sa, &ca);
    SINCOS(byaw - ayaw, &sb, &cb);
    /* b's centre in a's frame */
    cx = ca * dx + sa * dy;
    cy = -sa * dx + ca * dy;
    /* b's half-axes in a's frame */
    ex = L(0.5) * bl * cb;
    ey = L(0.5) * bl * sb;
    fx = -L(0.5) * bw * sb;
    fy = L(0.5) * bw * cb;
    /* separating-axis test: most close but disjoint pairs end here, before
     * any clipping (axes of a, then of b; b's half-axes are e and f) */
    if (FABS(cx) > ha + FABS(ex) + FABS(fx) || FABS(cy) > hb + FABS(ey) + FABS(fy)) {
        return L(0.0);
    }
    if (FABS(cx * cb + cy * sb) > L(0.5) * bl + ha * FABS(cb) + hb * FABS(sb) ||
        FABS(-cx * sb + cy * cb) > L(0.5) * bw + ha * FABS(sb) + hb * FABS(cb)) {
        return L(0.0);
    }
    buf[0][0].x = cx + ex + fx;
    buf[0][0].y = cy + ey + fy;
    buf[0][1].x = cx - ex + fx;
    buf[0][1].y = cy - ey + fy;
    buf[0][2].x = cx - ex - fx;
    buf[0][2].y = cy - ey - fy;
    buf[0][3].x = cx + ex - fx;
    buf[0][3].y = cy + ey - fy;
    n = SFX(clip_axis)(buf[0], 4u, 0, L(1.0), ha, buf[1]);
    n = SFX(clip_axis)(buf[1], n, 0, L(-1.0), ha, buf[0]);
    n = SFX(clip_axis)(buf[0], n, 1, L(1.0), hb, buf[1]);
    n = SFX(clip_axis)(buf[1], n, 1, L(-1.0), hb, buf[0]);
    if (n < 3u) {
        return L(0.0);
    }
    a = SFX(area_signed)(buf[0], n);
    if (a < L(0.0)) {
        a = L(0.0);
    }
    /* rounding cannot push the overlap above the smaller rectangle */
    if (a > al * aw) {
        a = al * aw;
    }
    if (a > bl * bw) {
        a = bl * bw;
    }
    return a;
}

static REAL SFX(clamp01)(REAL x)
{
    if (!(x > L(0.0))) {
        return L(0.0); /* also maps a NaN to 0 */
    }
    return x < L(1.0) ? x : L(1.0);
}

/* IoU from an intersection and two areas (or volumes), all >= 0, a, b > 0. */
static REAL SFX(iou_from)(REAL inter, REAL a, REAL b)
{
    const REAL u = a + b - inter;
    if (!(u > L(0.0))) {
        return L(0.0);
    }
    return SFX(clamp01)(inter / u);
}

/* Overlap of the intervals [ca - ha/2, ca + ha/2] and [cb - hb/2, cb + hb/2]. */
static REAL SFX(overlap_1d)(REAL ca, REAL ha, REAL cb, REAL hb)
{
    const REAL lo_a = ca - L(0.5) * ha, hi_a = ca + L(0.5) * ha;
    const REAL lo_b = cb - L(0.5) * hb, hi_b = cb + L(0.5) * hb;
    const REAL lo = lo_a > lo_b ? lo_a : lo_b;
    const REAL hi = hi_a < hi_b ? hi_a : hi_b;
    return hi > lo ? hi - lo : L(0.0);
}
