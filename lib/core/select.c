/* SPDX-License-Identifier: MIT */
/* The one truncation rule (GOOD_NOTE_TRUNCATED): keep the k highest scores. */
#include <math.h>

#include "good/good_types.h"

size_t good_select_top(float *top_score, int16_t *top_idx, size_t n_kept, size_t k, float score, int16_t idx)
{
    const float s = (isnan(score) != 0) ? -INFINITY : score;
    size_t kept = (n_kept < k) ? n_kept : k;
    size_t pos;
    size_t m;
    if ((top_score == NULL) || (top_idx == NULL) || (k == 0u)) {
        kept = 0u;
    } else if ((kept < k) || (s > top_score[k - 1u])) {
        pos = kept;
        while ((pos > 0u) && (s > top_score[pos - 1u])) { /* strictly greater: ties keep the earlier offer */
            pos--;
        }
        if (kept < k) {
            kept++;
        }
        for (m = kept - 1u; m > pos; m--) { /* shift down; the last one falls off a full list */
            top_score[m] = top_score[m - 1u];
            top_idx[m] = top_idx[m - 1u];
        }
        top_score[pos] = s;
        top_idx[pos] = idx;
    } else {
        /* full, and not above the lowest kept: a later equal score does not displace it */
    }
    return kept;
}

void good_select_input_order(int16_t *idx, size_t n)
{
    if (idx != NULL) {
        size_t i;
        for (i = 1u; i < n; i++) { /* insertion sort: n is a capacity (<= a few hundred) */
            const int16_t v = idx[i];
            size_t p = i;
            while ((p > 0u) && (idx[p - 1u] > v)) {
                idx[p] = idx[p - 1u];
                p--;
            }
            idx[p] = v;
        }
    }
}
