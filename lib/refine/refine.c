/* SPDX-License-Identifier: MIT */
/* BOBYQA refinement of matched boxes; NLopt's heap calls go to the state's arena. */
#include <math.h>
#include <string.h>

/* the library's own NLopt (cmake/GoodNLopt.cmake): its API is good_nl_nlopt_*, so that a program
 * that also links another NLopt keeps both apart; the generated #defines come before <nlopt.h> */
#include "good_nlopt_prefix.h"
#include <nlopt.h>

#include "good/good_geometry.h"
#include "good/good_refine.h"
#include "good_core_internal.h"
#include "nlopt_arena.h"

GOOD_STATIC_ASSERT(sizeof(good_nlopt_arena_t) <= sizeof(((good_refine_state_t *)0)->arena_hdr), arena_hdr);
GOOD_STATIC_ASSERT(GOOD_NLOPT_ARENA_BYTES(7) <= GOOD_REFINE_ARENA_BYTES, arena_bytes);

static good_nlopt_arena_t *arena_of(good_refine_state_t *st)
{
    return (good_nlopt_arena_t *)(void *)st->arena_hdr;
}

good_status_t good_refine_config_default_checked(good_refine_config_t *cfg, size_t config_bytes, uint32_t abi_fp)
{
    int c;
    GOOD_ABI_CHECK(config_bytes, sizeof(good_refine_config_t), abi_fp, GOOD_ABI_FP_REFINE);
    if (cfg == NULL) {
        return GOOD_ERR_INVAL;
    }
    cfg->w_iou3d = 1.0f;
    cfg->w_iou2d = 1.0f;
    cfg->w_ratio = 1.2f;
    cfg->w_ground = 2.0f;
    for (c = 0; c < GOOD_MAX_CLASSES; c++) {
        cfg->mu_lw[c] = 0.0f;
    }
    /* medians of l / w over the KITTI tracking training labels (docs/stages/refine.md) */
    cfg->mu_lw[GOOD_CLASS_CAR] = 2.40f;
    cfg->mu_lw[GOOD_CLASS_PEDESTRIAN] = 1.18f;
    cfg->mu_lw[GOOD_CLASS_CYCLIST] = 2.51f;
    cfg->bound_xy_m = 1.0f;
    cfg->bound_z_m = 0.5f;
    cfg->bound_size_rel = 0.25f;
    cfg->bound_yaw_rad = 0.3f;
    cfg->step_rel = 0.25f;
    /* BOBYQA stops at a trust radius of xtol_rel x the initial step (0.25 mm in x, y with 1 m bounds). 0.1
     * (2.5 cm) halves the fuser's instructions at the same pooled AP (docs/stages/refine.md), but with it the
     * folds of the fusion defaults (crossval.py --family joint-all-pointrcnn) no longer agree: 4 settings,
     * held out Car 90.68 -> 90.51, Pedestrian 43.04 -> 41.47. A speed option (--xtol-rel), not the default */
    cfg->xtol_rel = 1e-3f;
    cfg->maxeval = 50;
    cfg->var_mask = GOOD_REFINE_VAR_ALL;
    cfg->w_near = 0.1f;
    cfg->ratio_tol = 0.0f;
    return GOOD_OK;
}

static bool cfg_ok(const good_refine_config_t *c)
{
    int k;
    if (!(c->w_iou3d >= 0.0f) || !(c->w_iou2d >= 0.0f) || !(c->w_ratio >= 0.0f) || !(c->w_ground >= 0.0f) ||
        !isfinite(c->w_iou3d + c->w_iou2d + c->w_ratio + c->w_ground)) {
        return false;
    }
    for (k = 0; k < GOOD_MAX_CLASSES; k++) {
        if (!(c->mu_lw[k] >= 0.0f) || !isfinite(c->mu_lw[k])) {
            return false;
        }
    }
    return c->bound_xy_m > 0.0f && c->bound_xy_m <= 10.0f && c->bound_z_m > 0.0f && c->bound_z_m <= 10.0f &&
           c->bound_size_rel > 0.0f && c->bound_size_rel <= 0.9f && c->bound_yaw_rad > 0.0f &&
           c->bound_yaw_rad <= GOOD_PI_F && c->step_rel > 0.0f && c->step_rel <= 1.0f && c->xtol_rel >= 0.0f &&
           c->xtol_rel < 1.0f && c->var_mask != 0u && (c->var_mask & ~GOOD_REFINE_VAR_ALL) == 0u &&
           c->w_near > 0.0f && isfinite(c->w_near) && c->ratio_tol >= 0.0f && isfinite(c->ratio_tol);
}

/* The box for scaled variables u (each in [-1, 1]) around the detection d. */
static void box_from_u(const good_refine_state_t *st, const good_box3d_t *d, const double *u, good_box3d_t *x)
{
    const good_refine_config_t *c = st->cfg;
    double full[7] = {0, 0, 0, 0, 0, 0, 0};
    uint8_t k;
    for (k = 0; k < st->n_vars; k++) {
        full[st->var_of[k]] = u[k];
    }
    *x = *d;
    x->center[0] = d->center[0] + (float)full[0] * c->bound_xy_m;
    x->center[1] = d->center[1] + (float)full[1] * c->bound_xy_m;
    x->center[2] = d->center[2] + (float)full[2] * c->bound_z_m;
    x->size_m[0] = d->size_m[0] * (1.0f + (float)full[3] * c->bound_size_rel);
    x->size_m[1] = d->size_m[1] * (1.0f + (float)full[4] * c->bound_size_rel);
    x->size_m[2] = d->size_m[2] * (1.0f + (float)full[5] * c->bound_size_rel);
    x->yaw = good_wrap_pi(d->yaw + (float)full[6] * c->bound_yaw_rad);
}

float good_refine_cost(const good_refine_config_t *cfg, const good_refine_problem_t *p, const good_box3d_t *x)
{
    float iou3 = 0.0f, iou2 = 0.0f, cost = 0.0f;
    good_box2d_t r;
    uint32_t fl = 0;
    if (cfg->w_iou3d > 0.0f) {
        (void)good_iou_3d(x, &p->det, &iou3);
        cost += cfg->w_iou3d * (1.0f - iou3);
    }
    if (cfg->w_iou2d > 0.0f) {
        if (good_project_box3d(p->M_img_lidar, cfg->w_near, x, p->width_px, p->height_px, &r, &fl) == GOOD_OK &&
            (fl & GOOD_PROJ_IN_IMAGE)) {
            (void)good_iou_2d(&r, &p->box2d, &iou2);
        }
        cost += cfg->w_iou2d * (1.0f - iou2);
    }
    if (cfg->w_ratio > 0.0f && x->class_id >= 0 && x->class_id < GOOD_MAX_CLASSES &&
        cfg->mu_lw[x->class_id] > 0.0f) {
        const float dev = fabsf(x->size_m[0] / x->size_m[1] - cfg->mu_lw[x->class_id]) - cfg->ratio_tol;
        cost += dev > 0.0f ? cfg->w_ratio * dev : 0.0f;
    }
    if (cfg->w_ground > 0.0f && !isnan(p->z_ground)) { /* NaN: no ground known, no ground term */
        cost += cfg->w_ground * fabsf(x->center[2] - 0.5f * x->size_m[2] - p->z_ground);
    }
    return cost;
}

static double objective(unsigned n, const double *u, double *grad, void *data)
{
    good_refine_state_t *st = (good_refine_state_t *)data;
    good_box3d_t x;
    (void)n;
    (void)grad; /* BOBYQA is derivative-free */
    st->n_evals++;
    box_from_u(st, &st->prob->det, u, &x);
    return (double)good_refine_cost(st->cfg, st->prob, &x);
}

good_status_t good_refine_init_checked(good_refine_state_t *st, const good_refine_config_t *cfg,
                                       size_t state_bytes, uint32_t abi_fp)
{
    good_nlopt_arena_t *a;
    double lb[7], ub[7], dx[7];
    GOOD_ABI_CHECK(state_bytes, sizeof(good_refine_state_t), abi_fp, GOOD_ABI_FP_REFINE);
    nlopt_opt opt;
    uint8_t k, n = 0;
    nlopt_result r = NLOPT_SUCCESS;
    GOOD_ASSERT_OR_RETURN(st != NULL && cfg != NULL, GOOD_ERR_INVAL);
    memset(st, 0, sizeof *st);
    if (!cfg_ok(cfg)) {
        return GOOD_ERR_INVAL;
    }
    st->cfg = cfg;
    for (k = 0; k < 7; k++) {
        if (cfg->var_mask & (1u << k)) {
            st->var_of[n++] = k;
        }
    }
    st->n_vars = n;
    if (n < 2u || cfg->maxeval < 2u * n + 2u || cfg->maxeval > 5000u) { /* BOBYQA needs n >= 2 */
        return GOOD_ERR_INVAL;
    }
    a = arena_of(st);
    if (good_nlopt_arena_init(a, st->arena_buf, sizeof st->arena_buf) != 0) {
        return GOOD_ERR_WORKSPACE;
    }
    for (k = 0; k < n; k++) {
        lb[k] = -1.0;
        ub[k] = 1.0;
        dx[k] = (double)cfg->step_rel;
    }
    (void)good_nlopt_arena_bind(a);
    opt = nlopt_create(NLOPT_LN_BOBYQA, n);
    if (opt != NULL) {
        if (r > 0) r = nlopt_set_lower_bounds(opt, lb);
        if (r > 0) r = nlopt_set_upper_bounds(opt, ub);
        if (r > 0) r = nlopt_set_initial_step(opt, dx);
        if (r > 0) r = nlopt_set_maxeval(opt, (int)cfg->maxeval);
        if (r > 0) r = nlopt_set_xtol_rel(opt, (double)cfg->xtol_rel);
        if (r > 0) r = nlopt_set_min_objective(opt, objective, st);
    }
    good_nlopt_arena_keep(a);
    good_nlopt_arena_unbind();
    if (opt == NULL || r < 0) {
        st->cfg = NULL;
        return GOOD_ERR_WORKSPACE;
    }
    st->opt = opt;
    return GOOD_OK;
}

void good_refine_deinit(good_refine_state_t *st)
{
    if (st == NULL || st->opt == NULL) {
        return;
    }
    (void)good_nlopt_arena_bind(arena_of(st));
    nlopt_destroy((nlopt_opt)st->opt);
    good_nlopt_arena_unbind();
    st->opt = NULL;
    st->cfg = NULL;
}

good_status_t good_refine_step(good_refine_state_t *st, const good_refine_problem_t *prob,
                               good_refine_result_t *res)
{
    good_nlopt_arena_t *a;
    double u[7] = {0, 0, 0, 0, 0, 0, 0}, f = 0.0;
    nlopt_result r;
    int i;
    GOOD_ASSERT_OR_RETURN(res != NULL, GOOD_ERR_INVAL);
    memset(res, 0, sizeof *res);
    GOOD_ASSERT_OR_RETURN(st != NULL && st->opt != NULL && prob != NULL && prob->M_img_lidar != NULL,
                          GOOD_ERR_INVAL);
    res->box = prob->det;
    if (!good_box3d_valid(&prob->det) || !good_box2d_valid(&prob->box2d) || isinf(prob->z_ground) ||
        !(prob->width_px > 0.0f) || !(prob->height_px > 0.0f)) {
        return GOOD_ERR_RANGE;
    }
    for (i = 0; i < 12; i++) {
        if (!isfinite(prob->M_img_lidar[i])) {
            return GOOD_ERR_RANGE;
        }
    }
    st->prob = prob;
    st->n_evals = 0;
    res->cost_before = good_refine_cost(st->cfg, prob, &prob->det);
    a = arena_of(st);
    good_nlopt_arena_reset(a);
    (void)good_nlopt_arena_bind(a);
    r = nlopt_optimize((nlopt_opt)st->opt, u, &f);
    if (good_nlopt_arena_call_bytes(a) > st->arena_peak) {
        st->arena_peak = good_nlopt_arena_call_bytes(a);
    }
    good_nlopt_arena_unbind();
    res->n_evals = (uint16_t)(st->n_evals > 65535u ? 65535u : st->n_evals);
    res->nlopt_code = (int16_t)r;
    st->prob = NULL; /* the problem is the caller's: not kept past this call */
    if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED) {
        res->cost_after = res->cost_before;
        return GOOD_ERR_OPTIM;
    }
    box_from_u(st, &prob->det, u, &res->box);
    res->cost_after = (float)f;
    if (!(res->cost_after <= res->cost_before)) { /* BOBYQA returns its best point; keep the detection otherwise */
        res->box = prob->det;
        res->cost_after = res->cost_before;
    }
    return r == NLOPT_MAXEVAL_REACHED ? GOOD_NOTE_MAXEVAL : GOOD_OK;
}
