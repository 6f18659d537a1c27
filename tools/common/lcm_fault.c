/* SPDX-License-Identifier: MIT */
/* Fault injection on an LCM event stream: see lcm_fault.h. */
#define _POSIX_C_SOURCE 200809L /* strdup */
#include "lcm_fault.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "good/good_lcm.h"
#include "good_msg_calib_t.h"
#include "good_msg_det2d_t.h"
#include "good_msg_det3d_t.h"
#include "good_msg_points_t.h"

typedef union fault_msg {
    good_msg_det3d_t d3;
    good_msg_det2d_t d2;
    good_msg_points_t pt;
    good_msg_calib_t cal;
} fault_msg_t;

enum { CH_OTHER = 0, CH_DET3D, CH_DET2D, CH_POINTS, CH_CALIB };

static int channel_kind(const char *ch)
{
    if (strcmp(ch, GOOD_LCM_CH_DET3D) == 0) return CH_DET3D;
    if (strcmp(ch, GOOD_LCM_CH_DET2D) == 0) return CH_DET2D;
    if (strcmp(ch, GOOD_LCM_CH_POINTS) == 0) return CH_POINTS;
    if (strcmp(ch, GOOD_LCM_CH_CALIB) == 0) return CH_CALIB;
    return CH_OTHER;
}

void lcm_fault_init(lcm_fault_t *f)
{
    memset(f, 0, sizeof *f);
    f->nan_sweep_t = INT64_MIN;
}

void lcm_fault_usage(FILE *out)
{
    fputs("  fault injection (repeatable; T in seconds of sensor time from the log's start):\n"
          "    --fault drop-cam=C@T0-T1 | drop-lidar@T0-T1 | late-2d=MS@T0-T1 | reorder-2d@T0-T1\n"
          "    --fault time-jump=S@T | calib-change=DEG@T | calib-bad@T | nan-frame@T\n",
          out);
}

static int parse_range(const char *s, lcm_fault_spec_t *sp, bool range)
{
    char *end;
    double a = strtod(s, &end), b;
    if (end == s) return -1;
    sp->t0 = (int64_t)llround(a * 1e6);
    sp->t1 = INT64_MAX;
    if (range) {
        if (*end != '-') return -1;
        b = strtod(end + 1, &end);
        if (!(b > a)) return -1;
        sp->t1 = (int64_t)llround(b * 1e6);
    }
    return *end == '\0' ? 0 : -1;
}

int lcm_fault_arg(lcm_fault_t *f, int argc, char **argv, int *i)
{
    static const struct {
        const char *name;
        int kind;
        bool value, range;
    } k[] = {{"drop-cam", FAULT_DROP_CAM, true, true},       {"drop-lidar", FAULT_DROP_LIDAR, false, true},
             {"late-2d", FAULT_LATE_2D, true, true},         {"reorder-2d", FAULT_REORDER_2D, false, true},
             {"time-jump", FAULT_TIME_JUMP, true, false},    {"calib-change", FAULT_CALIB_CHANGE, true, false},
             {"nan-frame", FAULT_NAN_FRAME, false, false},  {"calib-bad", FAULT_CALIB_BAD, false, false}};
    const char *spec, *at;
    lcm_fault_spec_t sp;
    size_t j;
    if (strcmp(argv[*i], "--fault") != 0) return 0;
    if (*i + 1 >= argc || f->n >= LCM_FAULT_MAX) {
        fprintf(stderr, "--fault: a SPEC is needed (at most %d)\n", LCM_FAULT_MAX);
        return -1;
    }
    spec = argv[++*i];
    memset(&sp, 0, sizeof sp);
    at = strchr(spec, '@');
    for (j = 0; j < sizeof k / sizeof k[0]; j++) {
        const size_t n = strlen(k[j].name);
        if (strncmp(spec, k[j].name, n) != 0 || at == NULL) continue;
        if (k[j].value) {
            char *end;
            if (spec[n] != '=') break;
            if (k[j].kind == FAULT_DROP_CAM && strncmp(spec + n + 1, "all@", 4) == 0) {
                sp.cam = -1;
            } else {
                sp.value = strtod(spec + n + 1, &end);
                if (end != at) break;
                sp.cam = (int)sp.value;
            }
        } else if (spec + n != at) {
            break;
        }
        if (parse_range(at + 1, &sp, k[j].range) != 0) break;
        sp.kind = k[j].kind;
        f->spec[f->n++] = sp;
        return 1;
    }
    fprintf(stderr, "--fault: cannot read '%s'\n", spec);
    lcm_fault_usage(stderr);
    return -1;
}

static int hold(lcm_fault_t *f, int64_t release, const char *ch, const void *data, size_t len)
{
    lcm_fault_held_t *h;
    if (f->n_held >= LCM_FAULT_MAX_HELD) return -1;
    h = &f->held[f->n_held++];
    h->release_ts = release;
    h->channel = strdup(ch);
    h->data = malloc(len > 0u ? len : 1u);
    h->len = len;
    if (h->channel == NULL || h->data == NULL) return -1;
    memcpy(h->data, data, len);
    return 0;
}

static int out(lcm_fault_t *f, lcm_fault_emit_fn emit, void *ctx, int64_t ts, const char *ch, const void *d, size_t n)
{
    f->n_out++;
    return emit(ctx, ts, ch, d, n);
}

/* Held events due at ts (all of them with ts == INT64_MAX), earliest first; reorder ones when `after2d`. */
static int release(lcm_fault_t *f, int64_t ts, bool after2d, int64_t ts_after, lcm_fault_emit_fn emit, void *ctx)
{
    for (;;) {
        int best = -1, j, r;
        for (j = 0; j < f->n_held; j++) {
            const lcm_fault_held_t *h = &f->held[j];
            const bool due = h->release_ts == INT64_MAX ? (after2d || ts == INT64_MAX) : h->release_ts <= ts;
            if (due && (best < 0 || h->release_ts < f->held[best].release_ts)) best = j;
        }
        if (best < 0) return 0;
        {
            lcm_fault_held_t h = f->held[best];
            const int64_t at = h.release_ts == INT64_MAX ? ts_after : h.release_ts;
            f->held[best] = f->held[--f->n_held];
            r = out(f, emit, ctx, at, h.channel, h.data, h.len);
            free(h.channel);
            free(h.data);
            if (r != 0) return r;
        }
    }
}

static void turn_calib(good_msg_calib_t *c, double deg)
{
    const double a = deg * 3.14159265358979323846 / 180.0, ca = cos(a), sa = sin(a);
    int i, r;
    for (i = 0; i < c->n_cameras && i < 6; i++) {
        float *R = c->cam[i].R;
        for (r = 0; r < 3; r++) { /* R' = R Rz(a): the LiDAR frame turned about its z axis */
            const double x = R[3 * r], y = R[3 * r + 1];
            R[3 * r] = (float)(x * ca + y * sa);
            R[3 * r + 1] = (float)(-x * sa + y * ca);
        }
    }
}

static void nan_all(float *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) p[i] = NAN;
}

int lcm_fault_feed(lcm_fault_t *f, int64_t ts, const char *channel, const void *data, size_t len,
                   lcm_fault_emit_fn emit, void *ctx)
{
    const int kind = channel_kind(channel);
    fault_msg_t *m;
    int64_t *utime = NULL, rel = 0;
    bool changed = false, drop = false;
    int j, r, enc = -1, hold_kind = 0;
    int64_t hold_ts = 0;
    f->n_in++;
    if (f->buf == NULL) {
        f->buf = malloc(GOOD_LCM_TX_BYTES);
        f->msg = malloc(sizeof(fault_msg_t));
        if (f->buf == NULL || f->msg == NULL) return -1;
    }
    m = (fault_msg_t *)f->msg;
    if ((r = release(f, ts, false, ts, emit, ctx)) != 0) return r;
    switch (kind) {
    case CH_DET3D:
        if (good_msg_det3d_t_decode(data, 0, (int)len, &m->d3) >= 0) utime = &m->d3.utime;
        break;
    case CH_DET2D:
        if (good_msg_det2d_t_decode(data, 0, (int)len, &m->d2) >= 0) utime = &m->d2.utime;
        break;
    case CH_POINTS:
        if (good_msg_points_t_decode(data, 0, (int)len, &m->pt) >= 0) utime = &m->pt.utime;
        break;
    case CH_CALIB:
        if (good_msg_calib_t_decode(data, 0, (int)len, &m->cal) >= 0) utime = &m->cal.utime;
        break;
    default:
        break;
    }
    if (utime == NULL) { /* not ours or undecodable: passed on as it is */
        return out(f, emit, ctx, ts, channel, data, len);
    }
    if (kind != CH_CALIB && !f->have_t0) {
        f->have_t0 = true;
        f->t0_us = *utime;
    }
    rel = *utime - f->t0_us;
    for (j = 0; j < f->n; j++) {
        lcm_fault_spec_t *sp = &f->spec[j];
        const bool in = f->have_t0 && rel >= sp->t0 && rel < sp->t1;
        switch (sp->kind) {
        case FAULT_DROP_CAM:
            if (in && kind == CH_DET2D && (sp->cam < 0 || sp->cam == m->d2.camera)) drop = true, sp->hits++;
            break;
        case FAULT_DROP_LIDAR:
            if (in && (kind == CH_DET3D || kind == CH_POINTS)) drop = true, sp->hits++;
            break;
        case FAULT_LATE_2D:
            if (in && kind == CH_DET2D) hold_kind = 1, hold_ts = ts + (int64_t)llround(sp->value * 1000.0), sp->hits++;
            break;
        case FAULT_REORDER_2D:
            if (in && kind == CH_DET2D && (sp->hits++ % 2u) == 0u) hold_kind = 2;
            break;
        case FAULT_NAN_FRAME:
            if (in && kind != CH_CALIB && f->nan_sweep_t == INT64_MIN) f->nan_sweep_t = *utime;
            if (kind != CH_CALIB && *utime == f->nan_sweep_t) {
                if (kind == CH_DET3D) {
                    int b;
                    for (b = 0; b < m->d3.n && b < 128; b++) {
                        nan_all(m->d3.boxes[b].center, 3);
                        nan_all(m->d3.boxes[b].size_m, 3);
                        m->d3.boxes[b].yaw = m->d3.boxes[b].score = NAN;
                    }
                } else if (kind == CH_DET2D) {
                    int b;
                    for (b = 0; b < m->d2.n && b < 64; b++) {
                        m->d2.boxes[b].u_min = m->d2.boxes[b].v_min = m->d2.boxes[b].u_max = NAN;
                        m->d2.boxes[b].v_max = m->d2.boxes[b].score = NAN;
                    }
                } else {
                    nan_all(&m->pt.xyzi[0][0], 4u * 2048u);
                }
                changed = true;
                sp->hits++;
            }
            break;
        case FAULT_TIME_JUMP:
            if (in && kind != CH_CALIB) *utime += (int64_t)llround(sp->value * 1e6), changed = true, sp->hits++;
            break;
        case FAULT_CALIB_CHANGE:
        case FAULT_CALIB_BAD:
            if (kind == CH_CALIB && in && sp->kind == FAULT_CALIB_CHANGE) {
                turn_calib(&m->cal, sp->value);
                changed = true;
                sp->hits++;
            }
            if (kind == CH_CALIB && !in) { /* the last calibration before T: kept to send it changed at T */
                free(f->held_calib);
                f->held_calib = malloc(sizeof m->cal);
                if (f->held_calib != NULL) memcpy(f->held_calib, &m->cal, sizeof m->cal);
            }
            if (kind != CH_CALIB && in && !sp->fired && f->held_calib != NULL) {
                good_msg_calib_t c = *(good_msg_calib_t *)f->held_calib;
                sp->fired = true;
                if (sp->kind == FAULT_CALIB_CHANGE) {
                    turn_calib(&c, sp->value);
                } else {
                    int ci, e;
                    for (ci = 0; ci < c.n_cameras && ci < 6; ci++) {
                        for (e = 0; e < 9; e++) c.cam[ci].R[e] *= 2.0f;
                    }
                }
                c.utime = *utime;
                enc = good_msg_calib_t_encode(f->buf, 0, GOOD_LCM_TX_BYTES, &c);
                if (enc < 0 || out(f, emit, ctx, ts, GOOD_LCM_CH_CALIB, f->buf, (size_t)enc) != 0) return -1;
                f->n_added++;
                sp->hits++;
            }
            break;
        default:
            break;
        }
    }
    if (drop) {
        f->n_dropped++;
        return 0;
    }
    if (changed) {
        switch (kind) {
        case CH_DET3D: enc = good_msg_det3d_t_encode(f->buf, 0, GOOD_LCM_TX_BYTES, &m->d3); break;
        case CH_DET2D: enc = good_msg_det2d_t_encode(f->buf, 0, GOOD_LCM_TX_BYTES, &m->d2); break;
        case CH_POINTS: enc = good_msg_points_t_encode(f->buf, 0, GOOD_LCM_TX_BYTES, &m->pt); break;
        default: enc = good_msg_calib_t_encode(f->buf, 0, GOOD_LCM_TX_BYTES, &m->cal); break;
        }
        if (enc < 0) return -1;
        data = f->buf;
        len = (size_t)enc;
    }
    if (hold_kind == 1) return hold(f, hold_ts, channel, data, len);
    if (hold_kind == 2) return hold(f, INT64_MAX, channel, data, len);
    if ((r = out(f, emit, ctx, ts, channel, data, len)) != 0) return r;
    return kind == CH_DET2D ? release(f, 0, true, ts, emit, ctx) : 0;
}

int lcm_fault_finish(lcm_fault_t *f, lcm_fault_emit_fn emit, void *ctx)
{
    return release(f, INT64_MAX, true, INT64_MAX, emit, ctx);
}

void lcm_fault_print(const lcm_fault_t *f, FILE *o)
{
    static const char *const name[] = {"", "drop-cam", "drop-lidar", "late-2d", "reorder-2d", "time-jump",
                                       "calib-change", "nan-frame", "calib-bad"};
    int j;
    for (j = 0; j < f->n; j++) {
        fprintf(o, "  fault %s: %llu messages changed\n", name[f->spec[j].kind], (unsigned long long)f->spec[j].hits);
    }
    if (f->n > 0) {
        fprintf(o, "  faults: %llu events in, %llu out (%llu dropped, %llu added)\n", (unsigned long long)f->n_in,
                (unsigned long long)f->n_out, (unsigned long long)f->n_dropped, (unsigned long long)f->n_added);
    }
}

void lcm_fault_free(lcm_fault_t *f)
{
    int j;
    for (j = 0; j < f->n_held; j++) {
        free(f->held[j].channel);
        free(f->held[j].data);
    }
    free(f->buf);
    free(f->msg);
    free(f->held_calib);
    f->n_held = 0;
    f->buf = NULL;
    f->msg = NULL;
    f->held_calib = NULL;
}
