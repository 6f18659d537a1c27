/* SPDX-License-Identifier: MIT */
/*
 * The tracker's life cycle (docs/stages/track.md): deaths after max_age missed frames, births from the
 * unmatched detections (the weakest unmatched track evicted when the tracks are full). Plain C99, no heap.
 */
#include <string.h>

#include "track_internal.h"

/* true when track a is weaker than track b: tentative before confirmed, then more missed frames,
 * then a lower last score, then the younger id (deterministic) */
static bool weaker(const good_track_t *a, const good_track_t *b)
{
    if (a->confirmed != b->confirmed) {
        return !a->confirmed;
    }
    if (a->misses != b->misses) {
        return a->misses > b->misses;
    }
    if (a->last.box.score < b->last.box.score || a->last.box.score > b->last.box.score) {
        return a->last.box.score < b->last.box.score;
    }
    return a->id > b->id;
}

void good_track_deaths(good_track_state_t *st, good_track_stats_t *s)
{
    const good_track_config_t *cfg = st->cfg;
    int i, w;
    for (i = 0, w = 0; i < st->n_tracks; i++) {
        const good_track_t *t = &st->tracks[i];
        if (t->misses >= cfg->cls[t->class_id].max_age) {
            s->n_deaths++;
            continue;
        }
        if (w != i) {
            st->tracks[w] = *t;
        }
        st->trk_det[w] = st->trk_det[i];
        if (st->trk_det[w] >= 0) {
            st->det_trk[st->trk_det[w]] = (int16_t)w;
        }
        w++;
    }
    st->n_tracks = (uint16_t)w;
}

void good_track_births(good_track_state_t *st, const good_object_t *in, int n_det, good_track_stats_t *s)
{
    const good_track_config_t *cfg = st->cfg;
    int i, j;
    for (;;) {
        int bd = -1, slot = -1;
        good_track_t *t;
        for (j = 0; j < n_det; j++) {
            if (st->det_trk[j] == -1 && (bd < 0 || st->det[j].score > st->det[bd].score)) {
                bd = j;
            }
        }
        if (bd < 0) {
            break;
        }
        if (st->n_tracks < cfg->max_tracks) {
            slot = st->n_tracks++;
        } else {
            for (i = 0; i < st->n_tracks; i++) {
                const good_track_t *c = &st->tracks[i];
                if (c->misses > 0 && (slot < 0 || weaker(c, &st->tracks[slot]))) {
                    slot = i; /* only tracks without a detection this frame may go */
                }
            }
            if (slot < 0) {
                st->det_trk[bd] = -2;
                s->n_birth_refused++;
                continue;
            }
            s->n_evicted++;
        }
        t = &st->tracks[slot];
        (void)memset(t, 0, sizeof *t);
        good_track_kf_init(cfg, t, &st->det[bd]);
        t->id = st->next_id;
        st->next_id = st->next_id == UINT32_MAX ? 1u : st->next_id + 1u;
        t->class_id = st->det[bd].class_id;
        t->hits = 1;
        good_track_note_hit(t, &st->det[bd], st->t_last_us);
        t->confirmed = cfg->cls[t->class_id].min_hits <= 1 || st->det[bd].score >= cfg->cls[t->class_id].confirm_score;
        t->last = in[st->det_src[bd]];
        st->trk_det[slot] = (int16_t)bd;
        st->det_trk[bd] = (int16_t)slot;
        s->n_births++;
    }
}
