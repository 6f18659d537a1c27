/* SPDX-License-Identifier: MIT */
/*
 * CAN output: CRC vectors, classic and FD round trips within the scaling step, NaN as the invalid
 * value, clamping (never wrapping), truncation to the highest scores, rolling counters, candump lines,
 * bus bits, and the SocketCAN write / read code over a socketpair (bit-exact, queue full, closed peer),
 * with no heap call.
 */
#define _DEFAULT_SOURCE 1
#include "good_test.h"

#include <errno.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "good/good_can.h"
#include "heap_guard.h"

static good_can_enc_t g_enc;
static good_can_frame_t g_frame;
static good_object_t g_objs[200];

/* scaling steps per field, copied from the DBC files (an independent check of the generated table) */
static const float k_step_classic[GOOD_CAN_F_COUNT] = {1, 1, 1, 1, 1, 0.02f, 0.02f, 0.01f, 0.1f, 0.1f,
                                                       0.02f, 0.02f, 0.02f, 0.002f, 0.004f};
static const float k_step_fd[GOOD_CAN_F_COUNT] = {1, 1, 1, 1, 1, 0.01f, 0.01f, 0.01f, 0.01f, 0.01f,
                                                  0.01f, 0.01f, 0.01f, 0.001f, 0.002f};

static void make_objects(good_object_t *o, size_t n, uint64_t seed)
{
    good_rng_t r = {seed};
    size_t i;
    memset(o, 0, n * sizeof *o);
    for (i = 0; i < n; i++) {
        o[i].box.center[0] = (float)good_rng_uniform(&r, -80, 80);
        o[i].box.center[1] = (float)good_rng_uniform(&r, -40, 40);
        o[i].box.center[2] = (float)good_rng_uniform(&r, -3, 3);
        o[i].box.size_m[0] = (float)good_rng_uniform(&r, 0.3, 12);
        o[i].box.size_m[1] = (float)good_rng_uniform(&r, 0.3, 3);
        o[i].box.size_m[2] = (float)good_rng_uniform(&r, 0.5, 4);
        o[i].box.yaw = (float)good_rng_uniform(&r, -3.14159, 3.14159);
        o[i].box.score = (float)good_rng_uniform(&r, 0, 1);
        o[i].box.class_id = (int16_t)(i % 3u);
        o[i].provenance = (uint8_t)(i % 4u);
        o[i].track_id = (i % 5u == 0u) ? 0u : (uint32_t)(i + 1u);
        o[i].velocity_valid = (uint8_t)(o[i].track_id != 0u && i % 7u != 3u); /* some tracks not estimated yet */
        o[i].velocity[0] = (float)good_rng_uniform(&r, -30, 30);
        o[i].velocity[1] = (float)good_rng_uniform(&r, -30, 30);
    }
}

static float obj_field(const good_object_t *o, unsigned f)
{
    switch (f) {
    case GOOD_CAN_F_CLASS: return (float)o->box.class_id;
    case GOOD_CAN_F_PROV: return (float)o->provenance;
    case GOOD_CAN_F_TRACK_ID: return (float)o->track_id;
    case GOOD_CAN_F_X: return o->box.center[0];
    case GOOD_CAN_F_Y: return o->box.center[1];
    case GOOD_CAN_F_Z: return o->box.center[2];
    case GOOD_CAN_F_VX: return o->velocity_valid ? o->velocity[0] : NAN;
    case GOOD_CAN_F_VY: return o->velocity_valid ? o->velocity[1] : NAN;
    case GOOD_CAN_F_LENGTH: return o->box.size_m[0];
    case GOOD_CAN_F_WIDTH: return o->box.size_m[1];
    case GOOD_CAN_F_HEIGHT: return o->box.size_m[2];
    case GOOD_CAN_F_YAW: return o->box.yaw;
    case GOOD_CAN_F_SCORE: return o->box.score;
    default: return NAN;
    }
}

/* decode every message of g_frame into per-object values; check CRCs and the header */
static void decode_frame(const good_can_config_t *cfg, const good_can_frame_t *f, float vals[][GOOD_CAN_F_COUNT],
                         size_t *n_objects, uint8_t *status)
{
    size_t i, s;
    unsigned fld;
    good_can_decoded_t d;
    for (i = 0; i < GOOD_CAN_MAX_OBJECTS; i++) {
        for (fld = 0; fld < GOOD_CAN_F_COUNT; fld++) vals[i][fld] = NAN;
    }
    assert_true(f->n_msgs >= 1);
    assert_int_equal(good_can_decode(cfg, &f->msg[0], &d), GOOD_OK);
    assert_true(d.crc_ok);
    assert_int_equal(d.kind, 0);
    *n_objects = d.object_count;
    *status = d.status;
    for (i = 1; i < f->n_msgs; i++) {
        assert_int_equal(good_can_decode(cfg, &f->msg[i], &d), GOOD_OK);
        assert_true(d.crc_ok);
        for (s = 0; s < d.n_objects; s++) {
            size_t k = (size_t)d.v[s][GOOD_CAN_F_INDEX];
            assert_true(k < *n_objects);
            for (fld = 1; fld < GOOD_CAN_F_COUNT; fld++) {
                if (cfg->layout == GOOD_CAN_LAYOUT_CLASSIC && isnan(d.v[s][fld]) &&
                    fld != GOOD_CAN_F_VX && fld != GOOD_CAN_F_VY) {
                    continue; /* not in this message */
                }
                if (cfg->layout == GOOD_CAN_LAYOUT_CLASSIC && (fld == GOOD_CAN_F_VX || fld == GOOD_CAN_F_VY) &&
                    d.kind != GOOD_CAN_ID_OBJECT_C) {
                    continue;
                }
                vals[k][fld] = d.v[s][fld];
            }
        }
    }
}

static void check_roundtrip(uint8_t layout)
{
    good_can_config_t cfg;
    static float vals[GOOD_CAN_MAX_OBJECTS][GOOD_CAN_F_COUNT];
    const float *step = layout == GOOD_CAN_LAYOUT_FD ? k_step_fd : k_step_classic;
    size_t n = 40, nd, k;
    uint8_t status;
    unsigned f;
    good_can_config_default(&cfg);
    cfg.layout = layout;
    make_objects(g_objs, n, 7);
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
    assert_int_equal(good_can_enc_step(&g_enc, 1234567890123LL, g_objs, n, &g_frame), GOOD_OK);
    assert_int_equal(g_frame.n_objects, n);
    assert_int_equal(g_frame.n_msgs, layout == GOOD_CAN_LAYOUT_FD ? 1 + (n + 2) / 3 : 1 + 3 * n);
    decode_frame(&cfg, &g_frame, vals, &nd, &status);
    assert_int_equal(nd, n);
    assert_int_equal(status, 0); /* nothing clamped, truncated or NaN (untracked velocity is "not available") */
    for (k = 0; k < n; k++) {
        for (f = GOOD_CAN_F_CLASS; f < GOOD_CAN_F_COUNT; f++) {
            float want = obj_field(&g_objs[k], f), got = vals[k][f];
            if (f == GOOD_CAN_F_CLAMPED) {
                assert_true(got == 0.0f);
                continue;
            }
            if (isnan(want)) {
                assert_true(0 != isnan(got));
                continue;
            }
            if (!(fabsf(got - want) <= 0.5f * step[f] * 1.001f + 1e-5f)) {
                fail_msg("layout %u object %zu field %u: sent %.6f decoded %.6f step %.4f", layout, k, f,
                         (double)want, (double)got, (double)step[f]);
            }
        }
    }
    {
        good_can_decoded_t d;
        assert_int_equal(good_can_decode(&cfg, &g_frame.msg[0], &d), GOOD_OK);
        assert_int_equal(d.time_ms, 1234567890u); /* ms */
        assert_int_equal(d.frame_counter, 0);
    }
}

static void test_can_roundtrip_classic_within_step(void **state)
{
    (void)state;
    check_roundtrip(GOOD_CAN_LAYOUT_CLASSIC);
}

static void test_can_roundtrip_fd_within_step(void **state)
{
    (void)state;
    check_roundtrip(GOOD_CAN_LAYOUT_FD);
}

/* AUTOSAR SWS_CRCLibrary check values of Crc_CalculateCRC8 (SAE J1850), the data id taking the first two bytes */
static void test_can_crc8_autosar_vectors(void **state)
{
    const uint8_t z[2] = {0, 0}, a[1] = {0x83}, b[2] = {0x00, 0x55}, c[7] = {'3', '4', '5', '6', '7', '8', '9'};
    (void)state;
    assert_int_equal(good_can_crc8(0x0000, z, 2), 0x59);
    assert_int_equal(good_can_crc8(0x01F2, a, 1), 0x37);
    assert_int_equal(good_can_crc8(0xAA0F, b, 2), 0x79);
    assert_int_equal(good_can_crc8(0x3231, c, 7), 0x4B); /* "123456789" */
}

static void test_can_single_bit_flip_detected(void **state)
{
    good_can_config_t cfg;
    good_can_decoded_t d;
    unsigned lay, m, bit;
    (void)state;
    for (lay = 0; lay < 2; lay++) {
        good_can_config_default(&cfg);
        cfg.layout = (uint8_t)lay;
        make_objects(g_objs, 4, 3);
        assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
        assert_int_equal(good_can_enc_step(&g_enc, 0, g_objs, 4, &g_frame), GOOD_OK);
        for (m = 0; m < g_frame.n_msgs; m++) {
            for (bit = 0; bit < 8u * g_frame.msg[m].len; bit++) {
                good_can_msg_t c = g_frame.msg[m];
                c.data[bit / 8] = (uint8_t)(c.data[bit / 8] ^ (1u << (bit % 8)));
                assert_int_equal(good_can_decode(&cfg, &c, &d), GOOD_OK);
                assert_false(d.crc_ok);
            }
        }
    }
}

static void test_can_counters_roll_per_id(void **state)
{
    good_can_config_t cfg;
    good_can_decoded_t d;
    int fr;
    size_t i;
    (void)state;
    good_can_config_default(&cfg);
    make_objects(g_objs, 2, 5);
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
    for (fr = 0; fr < 40; fr++) {
        assert_int_equal(good_can_enc_step(&g_enc, (int64_t)fr * 100000, g_objs, 2, &g_frame), GOOD_OK);
        assert_int_equal(good_can_decode(&cfg, &g_frame.msg[0], &d), GOOD_OK);
        assert_int_equal(d.counter, fr % 16);
        assert_int_equal(d.frame_counter, fr % 256);
        assert_int_equal(d.time_ms, (uint32_t)fr * 100u);
        for (i = 1; i < g_frame.n_msgs; i++) { /* two objects: each object id appears twice per frame */
            assert_int_equal(good_can_decode(&cfg, &g_frame.msg[i], &d), GOOD_OK);
            assert_int_equal(d.counter, (2 * fr + (int)((i - 1) / 3)) % 16);
        }
    }
}

static void test_can_nan_sent_as_invalid(void **state)
{
    good_can_config_t cfg;
    static float vals[GOOD_CAN_MAX_OBJECTS][GOOD_CAN_F_COUNT];
    size_t nd;
    uint8_t status, lay;
    (void)state;
    for (lay = 0; lay < 2; lay++) {
        good_can_config_default(&cfg);
        cfg.layout = lay;
        make_objects(g_objs, 3, 9);
        g_objs[1].box.center[0] = NAN;
        g_objs[1].box.yaw = NAN;
        g_objs[1].velocity[0] = NAN;
        g_objs[1].track_id = 7;
        g_objs[1].velocity_valid = 1;
        g_objs[2].box.score = NAN;
        assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
        assert_int_equal(good_can_enc_step(&g_enc, 0, g_objs, 3, &g_frame), GOOD_OK);
        decode_frame(&cfg, &g_frame, vals, &nd, &status);
        assert_true(0 != isnan(vals[1][GOOD_CAN_F_X]));
        assert_true(0 != isnan(vals[1][GOOD_CAN_F_YAW]));
        assert_true(0 != isnan(vals[1][GOOD_CAN_F_VX]));
        assert_true(0 == isnan(vals[1][GOOD_CAN_F_VY]));
        assert_true(0 != isnan(vals[2][GOOD_CAN_F_SCORE]));
        assert_true(0 == isnan(vals[0][GOOD_CAN_F_X]));
        assert_true(status & GOOD_CAN_STATUS_INVALID);
        assert_false(status & GOOD_CAN_STATUS_CLAMPED);
        assert_int_equal(g_enc.stats.values_invalid, 4);
    }
}

static void test_can_out_of_range_clamped_not_wrapped(void **state)
{
    good_can_config_t cfg;
    static float vals[GOOD_CAN_MAX_OBJECTS][GOOD_CAN_F_COUNT];
    size_t nd;
    uint8_t status;
    (void)state;
    good_can_config_default(&cfg);
    make_objects(g_objs, 3, 11);
    g_objs[0].box.center[0] = 1000.0f;    /* above +163.80 */
    g_objs[0].box.center[1] = -1000.0f;   /* below -163.84 */
    g_objs[0].box.size_m[0] = INFINITY;   /* Inf: clamped, not invalid */
    g_objs[0].box.class_id = 40;          /* beyond the 4-bit class: "other" */
    g_objs[1].track_id = 3;
    g_objs[1].velocity_valid = 1;
    g_objs[1].velocity[0] = 80.0f;        /* above 51.0 m/s (classic) */
    g_objs[1].box.score = -0.5f;
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
    assert_int_equal(good_can_enc_step(&g_enc, 0, g_objs, 3, &g_frame), GOOD_OK);
    decode_frame(&cfg, &g_frame, vals, &nd, &status);
    assert_float_equal(vals[0][GOOD_CAN_F_X], 163.80f, 1e-3f);
    assert_float_equal(vals[0][GOOD_CAN_F_Y], -163.84f, 1e-3f);
    assert_float_equal(vals[0][GOOD_CAN_F_LENGTH], 20.44f, 1e-3f);
    assert_float_equal(vals[0][GOOD_CAN_F_CLASS], 15.0f, 0.0f);
    assert_float_equal(vals[0][GOOD_CAN_F_CLAMPED], 1.0f, 0.0f);
    assert_float_equal(vals[1][GOOD_CAN_F_VX], 51.0f, 1e-3f);
    assert_float_equal(vals[1][GOOD_CAN_F_SCORE], 0.0f, 1e-6f);
    assert_float_equal(vals[1][GOOD_CAN_F_CLAMPED], 1.0f, 0.0f);
    assert_float_equal(vals[2][GOOD_CAN_F_CLAMPED], 0.0f, 0.0f);
    assert_true(status & GOOD_CAN_STATUS_CLAMPED);
    assert_int_equal(g_enc.stats.values_clamped, 6);
    assert_int_equal(g_enc.stats.values_invalid, 0);
}

static void test_can_more_objects_than_fit_keeps_highest_scores(void **state)
{
    good_can_config_t cfg;
    static float vals[GOOD_CAN_MAX_OBJECTS][GOOD_CAN_F_COUNT];
    size_t n = 150, nd, k;
    uint8_t status, lay;
    (void)state;
    for (lay = 0; lay < 2; lay++) {
        good_can_config_default(&cfg);
        cfg.layout = lay;
        cfg.max_objects = 50;
        make_objects(g_objs, n, 13);
        for (k = 0; k < n; k++) g_objs[k].box.score = (float)((k * 37u) % n) / (float)n; /* distinct */
        g_objs[3].box.score = NAN;                                                     /* ranks lowest */
        assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
        assert_int_equal(good_can_enc_step(&g_enc, 0, g_objs, n, &g_frame), GOOD_NOTE_TRUNCATED);
        assert_int_equal(g_frame.n_objects, 50);
        decode_frame(&cfg, &g_frame, vals, &nd, &status);
        assert_int_equal(nd, 50);
        assert_true(status & GOOD_CAN_STATUS_TRUNCATED);
        for (k = 0; k < 50; k++) {
            const good_object_t *o = &g_objs[g_frame.src[k]];
            assert_true(o->box.score >= 99.0f / (float)n - 1e-6f); /* 50 highest of 0, 1/n, ... (111/n is NaN) */
            if (k > 0) assert_true(g_frame.src[k] > g_frame.src[k - 1]); /* input order */
            assert_float_equal(vals[k][GOOD_CAN_F_X], o->box.center[0], 0.011f);
        }
        assert_int_equal(g_enc.stats.objects_truncated, 100);
    }
}

static void test_can_init_rejects_bad_config(void **state)
{
    good_can_config_t cfg;
    (void)state;
    good_can_config_default(&cfg);
    cfg.max_objects = 0;
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_ERR_INVAL);
    cfg.max_objects = GOOD_CAN_MAX_OBJECTS + 1;
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_ERR_INVAL);
    good_can_config_default(&cfg);
    cfg.base_id = 0x7FC;
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_ERR_INVAL);
    good_can_config_default(&cfg);
    cfg.layout = 2;
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_ERR_INVAL);
    good_can_config_default(&cfg);
    cfg.base_id = 0x7FB;
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
}

static void test_can_period_skips_frames(void **state)
{
    good_can_config_t cfg;
    int fr, sent = 0;
    (void)state;
    good_can_config_default(&cfg);
    cfg.period_us = 200000; /* 5 Hz out of 20 Hz */
    make_objects(g_objs, 2, 1);
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
    for (fr = 0; fr < 20; fr++) {
        assert_int_equal(good_can_enc_step(&g_enc, (int64_t)fr * 50000, g_objs, 2, &g_frame), GOOD_OK);
        sent += g_frame.n_msgs > 0;
    }
    assert_int_equal(sent, 5);
    assert_int_equal(g_enc.stats.frames_skipped, 15);
}

static void test_can_log_line_candump_format(void **state)
{
    good_can_msg_t m;
    char buf[200];
    size_t len, i;
    (void)state;
    memset(&m, 0, sizeof m);
    m.id = 0x501;
    m.len = 8;
    for (i = 0; i < 8; i++) m.data[i] = (uint8_t)(0x10 * i + 0xA);
    assert_int_equal(good_can_log_line(&m, false, 1700000000123456LL, "vcan0", buf, sizeof buf, &len), GOOD_OK);
    assert_string_equal(buf, "(1700000000.123456) vcan0 501#0A1A2A3A4A5A6A7A\n");
    assert_int_equal(len, strlen(buf));
    m.len = 12;
    assert_int_equal(good_can_log_line(&m, true, 5, "can1", buf, sizeof buf, &len), GOOD_OK);
    assert_string_equal(buf, "(0000000000.000005) can1 501##10A1A2A3A4A5A6A7A00000000\n");
    assert_int_equal(good_can_log_line(&m, true, 5, "can1", buf, 20, &len), GOOD_ERR_CAPACITY);
    assert_int_equal(good_can_log_line(&m, false, 5, "can1", buf, sizeof buf, &len), GOOD_ERR_INVAL);
}

static void test_can_frame_bits_formula(void **state)
{
    good_can_config_t cfg;
    uint32_t nom, dat;
    (void)state;
    good_can_config_default(&cfg);
    good_can_frame_bits(&cfg, 10, false, &nom, &dat);
    assert_int_equal(nom, 31u * 111u); /* 47 + 64 bits per 8-byte frame, IFS included */
    assert_int_equal(dat, 0u);
    good_can_frame_bits(&cfg, 10, true, &nom, &dat);
    assert_int_equal(nom, 31u * 135u); /* + floor((34 + 64 - 1) / 4) = 24 stuff bits */
    cfg.layout = GOOD_CAN_LAYOUT_FD;
    good_can_frame_bits(&cfg, 10, false, &nom, &dat);
    assert_int_equal(nom, 5u * 30u);
    /* header: 5 + 64 + 4 + 17 + 6 = 96; objects: 5 + 512 + 4 + 21 + 7 = 549 */
    assert_int_equal(dat, 96u + 4u * 549u);
}

/* ---- the SocketCAN write / read code over a socketpair ---- */

static void pair_roundtrip(uint8_t layout)
{
    good_can_config_t cfg;
    good_can_writer_t w;
    int sv[2];
    size_t i, sent;
    bool is_fd;
    good_can_msg_t m;
    good_can_config_default(&cfg);
    cfg.layout = layout;
    assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
    assert_int_equal(good_can_writer_attach(&w, sv[0], layout == GOOD_CAN_LAYOUT_FD), GOOD_OK);
    make_objects(g_objs, 20, 21);
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
    assert_int_equal(good_can_enc_step(&g_enc, 100, g_objs, 20, &g_frame), GOOD_OK);
    assert_int_equal(good_can_writer_send(&w, &g_frame, &sent), GOOD_OK);
    assert_int_equal(sent, g_frame.n_msgs);
    for (i = 0; i < g_frame.n_msgs; i++) {
        assert_int_equal(good_can_read(sv[1], &m, &is_fd), GOOD_OK);
        assert_int_equal(is_fd, layout == GOOD_CAN_LAYOUT_FD);
        assert_int_equal(m.id, g_frame.msg[i].id);
        assert_int_equal(m.len, g_frame.msg[i].len);
        assert_memory_equal(m.data, g_frame.msg[i].data, m.len);
    }
    assert_true(good_can_read(sv[1], &m, &is_fd) != GOOD_OK); /* nothing more (blocking read would hang) */
    assert_int_equal(w.stats.msgs_sent, g_frame.n_msgs);
    assert_int_equal(w.stats.msgs_dropped, 0);
    good_can_writer_close(&w);
    close(sv[0]);
    close(sv[1]);
}

static void test_can_socketpair_classic_bit_exact(void **state)
{
    (void)state;
    pair_roundtrip(GOOD_CAN_LAYOUT_CLASSIC);
}

static void test_can_socketpair_fd_bit_exact(void **state)
{
    (void)state;
    pair_roundtrip(GOOD_CAN_LAYOUT_FD);
}

/* a reader that does not read: the queue fills, the writer drops the rest of a frame and goes on */
static void test_can_socketpair_queue_full_drops_and_counts(void **state)
{
    good_can_config_t cfg;
    good_can_writer_t w;
    good_can_decoded_t d;
    good_can_msg_t m;
    int sv[2], sz = 4096, fr, partial_at = -1;
    size_t sent, got = 0;
    good_status_t st;
    (void)state;
    good_can_config_default(&cfg);
    assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
    assert_int_equal(setsockopt(sv[0], SOL_SOCKET, SO_SNDBUF, &sz, sizeof sz), 0);
    assert_int_equal(good_can_writer_attach(&w, sv[0], false), GOOD_OK);
    make_objects(g_objs, 30, 23);
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
    for (fr = 0; fr < 50; fr++) {
        assert_true(good_can_enc_step(&g_enc, (int64_t)fr * 100000, g_objs, 30, &g_frame) >= 0);
        st = good_can_writer_send(&w, &g_frame, &sent);
        if (st == GOOD_NOTE_TRUNCATED) {
            if (partial_at < 0) partial_at = fr;
            assert_true(sent < g_frame.n_msgs);
            good_can_enc_note_dropped(&g_enc);
        } else {
            assert_int_equal(st, GOOD_OK);
        }
    }
    assert_true(partial_at >= 0);
    assert_true(w.stats.n_queue_full > 0);
    assert_true(w.stats.msgs_dropped > 0);
    assert_int_equal(w.stats.msgs_sent + w.stats.msgs_dropped, 50u * g_frame.n_msgs);
    /* drain, then a frame goes through whole and its header says an earlier frame lost messages */
    while (good_can_read(sv[1], &m, NULL) == GOOD_OK) got++;
    assert_int_equal(got, w.stats.msgs_sent);
    assert_int_equal(good_can_enc_step(&g_enc, 6000000, g_objs, 2, &g_frame), GOOD_OK);
    assert_int_equal(good_can_writer_send(&w, &g_frame, &sent), GOOD_OK);
    assert_int_equal(good_can_read(sv[1], &m, NULL), GOOD_OK);
    assert_int_equal(good_can_decode(&cfg, &m, &d), GOOD_OK);
    assert_true(d.crc_ok);
    assert_true(d.status & GOOD_CAN_STATUS_PREV_DROPPED);
    close(sv[0]);
    close(sv[1]);
}

static void test_can_socketpair_closed_peer_is_io_error(void **state)
{
    good_can_config_t cfg;
    good_can_writer_t w;
    int sv[2];
    size_t sent;
    (void)state;
    good_can_config_default(&cfg);
    assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
    assert_int_equal(good_can_writer_attach(&w, sv[0], false), GOOD_OK);
    close(sv[1]);
    make_objects(g_objs, 5, 1);
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
    assert_int_equal(good_can_enc_step(&g_enc, 0, g_objs, 5, &g_frame), GOOD_OK);
    assert_int_equal(good_can_writer_send(&w, &g_frame, &sent), GOOD_ERR_IO); /* EPIPE, no SIGPIPE */
    assert_int_equal(sent, 0);
    assert_int_equal(w.stats.n_other_error, 1);
    assert_int_equal(w.stats.last_errno, EPIPE);
    assert_int_equal(w.stats.msgs_dropped, g_frame.n_msgs);
    /* an FD frame on a classic writer is refused */
    cfg.layout = GOOD_CAN_LAYOUT_FD;
    assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
    assert_int_equal(good_can_enc_step(&g_enc, 0, g_objs, 5, &g_frame), GOOD_OK);
    assert_int_equal(good_can_writer_send(&w, &g_frame, &sent), GOOD_ERR_INVAL);
    close(sv[0]);
}

static void test_can_open_missing_interface_fails_cleanly(void **state)
{
    good_can_writer_t w;
    (void)state;
    /* no such interface (or, on this kind of host, no CAN at all): an error, no crash */
    assert_int_equal(good_can_writer_open(&w, "goodnocan0", false), GOOD_ERR_IO);
    assert_true(w.stats.last_errno != 0);
    good_can_writer_close(&w);
}

static void test_can_encode_and_write_no_heap(void **state)
{
    good_can_config_t cfg;
    good_can_writer_t w;
    good_heap_counts_t c;
    good_can_msg_t m;
    char line[200];
    int sv[2], fr;
    size_t sent, len, i;
    uint8_t lay;
    (void)state;
    for (lay = 0; lay < 2; lay++) {
        good_can_config_default(&cfg);
        cfg.layout = lay;
        cfg.max_objects = 40;
        assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
        make_objects(g_objs, 60, 31);
        good_heap_guard_begin();
        assert_int_equal(good_can_enc_init(&g_enc, &cfg), GOOD_OK);
        assert_int_equal(good_can_writer_attach(&w, sv[0], lay == GOOD_CAN_LAYOUT_FD), GOOD_OK);
        for (fr = 0; fr < 20; fr++) {
            assert_true(good_can_enc_step(&g_enc, (int64_t)fr * 100000, g_objs, 60 - (size_t)fr, &g_frame) >= 0);
            assert_int_equal(good_can_writer_send(&w, &g_frame, &sent), GOOD_OK);
            for (i = 0; i < sent; i++) {
                bool isfd;
                assert_int_equal(good_can_read(sv[1], &m, &isfd), GOOD_OK);
                assert_int_equal(good_can_log_line(&m, isfd, fr, "can0", line, sizeof line, &len), GOOD_OK);
            }
        }
        c = good_heap_guard_end();
        assert_int_equal(good_heap_calls(&c), 0);
        close(sv[0]);
        close(sv[1]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_can_crc8_autosar_vectors),
        cmocka_unit_test(test_can_roundtrip_classic_within_step),
        cmocka_unit_test(test_can_roundtrip_fd_within_step),
        cmocka_unit_test(test_can_single_bit_flip_detected),
        cmocka_unit_test(test_can_counters_roll_per_id),
        cmocka_unit_test(test_can_nan_sent_as_invalid),
        cmocka_unit_test(test_can_out_of_range_clamped_not_wrapped),
        cmocka_unit_test(test_can_more_objects_than_fit_keeps_highest_scores),
        cmocka_unit_test(test_can_init_rejects_bad_config),
        cmocka_unit_test(test_can_period_skips_frames),
        cmocka_unit_test(test_can_log_line_candump_format),
        cmocka_unit_test(test_can_frame_bits_formula),
        cmocka_unit_test(test_can_socketpair_classic_bit_exact),
        cmocka_unit_test(test_can_socketpair_fd_bit_exact),
        cmocka_unit_test(test_can_socketpair_queue_full_drops_and_counts),
        cmocka_unit_test(test_can_socketpair_closed_peer_is_io_error),
        cmocka_unit_test(test_can_open_missing_interface_fails_cleanly),
        cmocka_unit_test(test_can_encode_and_write_no_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
