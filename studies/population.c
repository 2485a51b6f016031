/* walkbench — a population of walkers (population.h). */
#include "population.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "walkbench/engine.h"
#include "walkbench/fields.h"

/* docs/population.md gives the same ranges and reasons, at more length. */
const wb_pop_dim wb_pop_dims[WB_POP_NDIMS] = {
    {"model.gamma", "gamma_rad", 0.01, 0.12, 0, WB_POP_ABS, NULL,
     "the paper's slope diagrams (Figs. 8-11) span 0.01 to 0.12 rad: period one, its doubling, period two"},
    {"contact.k", "k", 0.5e6, 1.5e6, 1, WB_POP_ABS, NULL, "the paper's stiffness study, k = 0.5e6 to 1.5e6"},
    {"contact.c", "c", 5e6, 2e7, 1, WB_POP_ABS, NULL, "the paper's damping study, c = 5e6 to 2e7"},
    {"contact.mus", "mus", 0.3, 0.5, 0, WB_POP_ABS, NULL, "the paper's friction study, mus = 0.3 to 0.5"},
    {"contact.mud", "mud_over_mus", 0.65, 0.8, 0, WB_POP_OF, "contact.mus",
     "the paper's pairs have mud / mus = 0.67, 0.75 and 0.8"},
    {"contact.vs", "vs_mps", 5e-5, 2e-4, 1, WB_POP_ABS, NULL,
     "Table I's 1e-4 m/s within a factor of 2 (the regularization's width, which the paper does not vary)"},
    {"contact.vd", "vd_over_vs", 5, 20, 1, WB_POP_OF, "contact.vs", "Table I's vd / vs = 10 within a factor of 2"},
    {"model.m", "m_factor", 0.75, 1.25, 0, WB_POP_BASE, NULL, "the leg's mass within 25 % of the base's"},
    {"model.l", "l_factor", 0.8, 1.2, 0, WB_POP_BASE, NULL,
     "the leg's length within 20 % (it sets the gait's scale; the foot and centre of mass stay on the leg)"},
    {"model.c", "c_factor", 0.75, 1.25, 0, WB_POP_BASE, NULL, "the hip to centre of mass distance within 25 %"},
    {"model.J", "J_factor", 0.75, 1.25, 0, WB_POP_BASE, NULL, "the leg's moment of inertia within 25 %"},
    {"model.r", "r_factor", 0.75, 1.25, 0, WB_POP_BASE, NULL, "the foot's radius within 25 %"},
};

int wb_pop_lhs(int n, unsigned long seed, double *u, wb_error *err)
{
    if (n < 1 || n > WB_POP_MAX)
        return wb_fail(err, WB_ERR_INPUT, "--population %d: expected 1 to %d walkers", n, WB_POP_MAX);
    if (seed < 1 || seed > 0xffffffffUL)
        return wb_fail(err, WB_ERR_INPUT, "--seed %lu: expected 1 to 4294967295", seed);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    size_t *perm = malloc((size_t)n * sizeof *perm);
    if (!r || !perm) {
        gsl_rng_free(r);
        free(perm);
        return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    }
    gsl_rng_set(r, seed);
    /* key by key: a permutation of the strata, then a point in each */
    for (int j = 0; j < WB_POP_NDIMS; ++j) {
        for (int i = 0; i < n; ++i) perm[i] = (size_t)i;
        gsl_ran_shuffle(r, perm, (size_t)n, sizeof *perm);
        for (int i = 0; i < n; ++i) u[(size_t)i * WB_POP_NDIMS + j] = ((double)perm[i] + gsl_rng_uniform(r)) / n;
    }
    free(perm);
    gsl_rng_free(r);
    return WB_OK;
}

/* v rounded to WB_POP_DIGITS significant digits, as its text reads back. */
static double rounded(double v)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%.*g", WB_POP_DIGITS, v);
    return strtod(buf, NULL);
}

/* The field of "section.key" (leg 2's too: *leg2, NULL if none). */
static const wb_field *field_of(const char *key, const wb_field **leg2)
{
    char section[16];
    const char *dot = strchr(key, '.');
    snprintf(section, sizeof section, "%.*s", (int)(dot - key), key);
    *leg2 = !strcmp(section, "model") ? wb_field_find("leg2", dot + 1) : NULL;
    return wb_field_find(section, dot + 1);
}

int wb_pop_walker(const wb_desc *bases, int nbase, const double u[WB_POP_NDIMS], wb_desc *out,
                  double values[WB_POP_NDIMS], int *base, wb_error *err)
{
    const wb_pop_dim *slope = &wb_pop_dims[0];
    const double gamma = slope->lo + u[0] * (slope->hi - slope->lo);
    int b = 0;
    for (int i = 1; i < nbase; ++i)
        if (fabs(bases[i].gamma - gamma) < fabs(bases[b].gamma - gamma)) b = i;
    const wb_desc *B = &bases[b];
    *out = *B;
    for (int j = 0; j < WB_POP_NDIMS; ++j) {
        const wb_pop_dim *dim = &wb_pop_dims[j];
        const double x = dim->log ? dim->lo * pow(dim->hi / dim->lo, u[j]) : dim->lo + u[j] * (dim->hi - dim->lo);
        const wb_field *l2, *f = field_of(dim->key, &l2);
        double v = x;
        if (dim->scale == WB_POP_OF) {
            const wb_field *o2, *of = field_of(dim->of, &o2);
            v = x * wb_field_get(of, out);
        }
        else if (dim->scale == WB_POP_BASE) {
            v = x * wb_field_get(f, B);
        }
        v = rounded(v);
        wb_field_put(f, out, v);
        if (l2) /* leg 2 alike, or its own value scaled for a base whose legs differ */
            wb_field_put(l2, out, dim->scale == WB_POP_BASE ? rounded(x * wb_field_get(l2, B)) : v);
        if (values) values[j] = v;
    }
    /* the base's initial state, scaled to this walker's leg 1 */
    const double l0 = B->leg[0].l, r0 = B->leg[0].r, l = out->leg[0].l, r = out->leg[0].r;
    const double ct = cos(B->init.theta1);
    const double rate = sqrt(l0 / l), speed = sqrt(l / l0);
    out->init.y0 = B->init.y0 + ((l - r) - (l0 - r0)) * ct + (r - r0);
    out->init.omega1 *= rate;
    out->init.omega2 *= rate;
    out->init.vx0 *= speed;
    out->init.vy0 *= speed;
    if (base) *base = b;
    const char *section = NULL, *key = NULL;
    if (wb_desc_validate(out, err, &section, &key) != WB_OK) return WB_ERR_INPUT;
    return WB_OK;
}

/* The walker lam of the way from base to walker: every key of the design
 * space (both legs) moved linearly, the rest the walker's. */
static void between(const wb_desc *base, const wb_desc *walker, double lam, wb_desc *out)
{
    *out = *walker;
    for (int j = 0; j < WB_POP_NDIMS; ++j) {
        const wb_field *l2, *f = field_of(wb_pop_dims[j].key, &l2);
        const wb_field *both[2] = {f, l2};
        for (int k = 0; k < 2 && both[k]; ++k) {
            const double a = wb_field_get(both[k], base), b = wb_field_get(both[k], walker);
            wb_field_put(both[k], out, lam >= 1.0 ? b : a + lam * (b - a));
        }
    }
}

/* The walk from one base; as wb_pop_gait. */
static int gait_from(const wb_desc *base, const wb_desc *walker, const wb_engine_ops *e, wb_fixedpoint *fp,
                     wb_pop_gait_info *info, wb_error *err)
{
    info->stages = 0;
    info->reached = 0.0;
    int rc = wb_fp_solve(base, e, 2, NULL, fp, err);
    if (rc != WB_OK) return rc;
    if (!fp->converged) {
        char why[sizeof fp->why];
        snprintf(why, sizeof why, "%s", fp->why);
        snprintf(fp->why, sizeof fp->why, "the base has no periodic gait: %.120s", why);
        return WB_OK;
    }
    /* walk the base's gait over to the walker */
    double lam = 0.0, h = 1.0, s[WB_FP_DIM];
    memcpy(s, fp->s, sizeof s);
    while (lam < 1.0) {
        const double to = fmin(1.0, lam + h);
        wb_desc d;
        between(base, walker, to, &d);
        double next[WB_FP_DIM];
        if (wb_fp_map(&d, e, WB_POP_WALK_STEPS, s, next, NULL, NULL) == 0) {
            lam = to;
            memcpy(s, next, sizeof s);
            info->stages++;
            info->reached = lam;
            h = fmin(2 * h, 1.0);
            continue;
        }
        if (h / 2 < WB_POP_MIN_STEP) {
            memset(fp, 0, sizeof *fp);
            snprintf(fp->why, sizeof fp->why, "it fell at %.0f %% of the way from its base's gait", 100 * to);
            return WB_OK;
        }
        h /= 2;
    }
    /* and solve for its fixed point from where the walk ended */
    return wb_fp_solve(walker, e, 2, s, fp, err);
}

int wb_pop_gait(const wb_desc *bases, int nbase, const wb_desc *walker, const wb_engine_ops *e, wb_fixedpoint *fp,
                wb_pop_gait_info *info, wb_error *err)
{
    /* the bases by their slope's distance from the walker's (the first of two as near) */
    int order[WB_POP_MAX_BASES], n = 0;
    for (int i = 0; i < nbase && i < WB_POP_MAX_BASES; ++i) {
        int at = n++;
        while (at > 0 && fabs(bases[i].gamma - walker->gamma) < fabs(bases[order[at - 1]].gamma - walker->gamma)) {
            order[at] = order[at - 1];
            at--;
        }
        order[at] = i;
    }
    char first[sizeof fp->why] = "";
    for (int k = 0; k < n; ++k) {
        const int rc = gait_from(&bases[order[k]], walker, e, fp, info, err);
        info->base = order[k];
        if (rc != WB_OK || fp->converged) return rc;
        if (k == 0) snprintf(first, sizeof first, "%s", fp->why);
    }
    if (n > 1) snprintf(fp->why, sizeof fp->why, "from its nearest base %.100s; from the others too", first);
    return WB_OK;
}
