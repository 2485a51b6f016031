/* walkbench — calibration of a fixed native contact: the optimizer
 * (calibrate.h): NLopt's derivative-free methods over a search space, the
 * restarts, and the history of every evaluation. */
#include "calibrate.h"

#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const METHOD_NAMES[WB_CALIB_NMETHODS] = {"neldermead", "bobyqa", "cobyla", "sbplx",
                                                            "crs2"};
static const nlopt_algorithm METHOD_ALG[WB_CALIB_NMETHODS] = {NLOPT_LN_NELDERMEAD, NLOPT_LN_BOBYQA,
                                                              NLOPT_LN_COBYLA, NLOPT_LN_SBPLX,
                                                              NLOPT_GN_CRS2_LM};
static const char *const METHOD_NLOPT[WB_CALIB_NMETHODS] = {"LN_NELDERMEAD", "LN_BOBYQA", "LN_COBYLA",
                                                            "LN_SBPLX", "GN_CRS2_LM"};

const char *wb_calib_method_name(wb_calib_method m)
{
    return (unsigned)m < WB_CALIB_NMETHODS ? METHOD_NAMES[m] : "?";
}

int wb_calib_method_parse(const char *name, wb_calib_method *m, wb_error *err)
{
    for (int i = 0; i < WB_CALIB_NMETHODS; ++i)
        if (!strcmp(name, METHOD_NAMES[i])) {
            *m = (wb_calib_method)i;
            return WB_OK;
        }
    return wb_fail(err, WB_ERR_INPUT, "%s: expected neldermead, bobyqa, cobyla, sbplx or crs2", name);
}

wb_calib_opts wb_calib_opts_default(void)
{
    return (wb_calib_opts){.method = WB_CALIB_NELDERMEAD, .max_evals = 120, .xtol = 1e-3, .ftol = 1e-8,
                           .step = 0.3, .restarts = 2};
}

void wb_calib_stopping_rule(const wb_calib_space *s, const wb_calib_opts *o, char *buf, size_t len)
{
    int nlog = 0;
    for (int i = 0; i < s->n; ++i) nlog += s->log[i];
    if (o->method == WB_CALIB_CRS2) {
        snprintf(buf, len,
                 "NLopt GN_CRS2_LM%s, a global search within the bounds: a population of %d points drawn "
                 "uniformly in them (NLopt's random numbers seeded with %d, so that a calibration repeats "
                 "exactly) and the start, evolved by reflecting a point through the centroid of others and by "
                 "local mutation; it stops when a step moves every coordinate by less than %g %s (xtol_abs) or "
                 "changes the objective by less than %g (ftol_abs), or after %d evaluations (maxeval); the "
                 "result is the best point evaluated",
                 nlog == s->n ? " in log10 of every parameter" : nlog ? " (log10 where marked)" : "",
                 10 * (s->n + 1), WB_CALIB_SEED, o->xtol, nlog ? "decades" : "of the range", o->ftol,
                 o->max_evals);
        return;
    }
    snprintf(buf, len,
             "NLopt %s%s within the bounds, from the start with an initial step of %g %s; a run of it stops when "
             "a step moves every coordinate by less than %g %s (xtol_abs) or changes the objective by less than "
             "%g (ftol_abs); it is restarted from its best point with a fresh initial step, at most %d times, "
             "while the last run improved the objective by more than that and 1 %%; at most %d evaluations in all "
             "(maxeval); the result is the best point evaluated",
             METHOD_NLOPT[o->method], nlog == s->n ? " in log10 of every parameter" : nlog ? " (log10 where marked)" : "",
             o->step, nlog ? "decades" : "of the range", o->xtol, nlog ? "decades" : "of the range", o->ftol,
             o->restarts, o->max_evals);
}

#define RESTART_GAIN 0.01 /* the relative improvement that earns another restart */

typedef struct min_ctx {
    const wb_calib_space *s;
    wb_calib_fn f;
    void *user;
    wb_calib_min *m;
    int cap, failed, max_evals;
    nlopt_opt opt;
} min_ctx;

static double nlopt_objective(unsigned n, const double *x, double *grad, void *data)
{
    (void)grad; /* derivative-free methods only */
    min_ctx *c = data;
    wb_calib_min *m = c->m;
    double p[WB_CALIB_MAX_PARAMS];
    for (unsigned i = 0; i < n; ++i) p[i] = wb_calib_space_value(c->s, (int)i, x[i]);
    for (unsigned i = 0; i < n; ++i) p[i] = fmin(fmax(p[i], c->s->lo[i]), c->s->hi[i]); /* pow's round-off */
    if (m->evals == c->cap) {
        const int cap = c->cap ? 2 * c->cap : 128;
        double *f = realloc(m->f, (size_t)cap * sizeof *f);
        if (f) m->f = f;
        double *pp = f ? realloc(m->p, (size_t)cap * n * sizeof *pp) : NULL;
        if (pp) m->p = pp;
        if (!f || !pp) {
            c->failed = WB_ERR_NOMEM;
            nlopt_force_stop(c->opt);
            return HUGE_VAL;
        }
        c->cap = cap;
    }
    for (int k = m->evals - 1; k >= 0; --k) { /* a restart begins where the last run ended: known */
        int same = 1;
        for (unsigned i = 0; i < n; ++i) same &= fabs(m->p[(size_t)k * n + i] - p[i]) <= 1e-12 * fabs(p[i]);
        if (same) return m->f[k];
    }
    if (m->evals >= c->max_evals) { /* NLopt's budget is per run; ours is for all */
        nlopt_force_stop(c->opt);
        return m->fbest;
    }
    const double J = c->f(c->user, p, m->evals + 1);
    if (isnan(J)) {
        c->failed = WB_ERR_SOLVER;
        nlopt_force_stop(c->opt);
        return HUGE_VAL;
    }
    m->f[m->evals] = J;
    memcpy(m->p + (size_t)m->evals * n, p, n * sizeof *p);
    m->evals++;
    if (m->evals == 1 || J < m->fbest) {
        m->fbest = J;
        m->best_eval = m->evals;
        memcpy(m->best, p, n * sizeof *p);
    }
    return J;
}

int wb_calib_minimize(const wb_calib_space *s, const wb_calib_opts *o, const double start[], wb_calib_fn f,
                      void *user, wb_calib_min *m, wb_error *err)
{
    memset(m, 0, sizeof *m);
    m->fbest = HUGE_VAL;
    const unsigned n = (unsigned)s->n;
    double lo[WB_CALIB_MAX_PARAMS], hi[WB_CALIB_MAX_PARAMS], x[WB_CALIB_MAX_PARAMS], dx[WB_CALIB_MAX_PARAMS],
        xtol[WB_CALIB_MAX_PARAMS];
    for (unsigned i = 0; i < n; ++i) {
        const double p = fmin(fmax(start[i], s->lo[i]), s->hi[i]);
        lo[i] = wb_calib_space_coord(s, (int)i, s->lo[i]);
        hi[i] = wb_calib_space_coord(s, (int)i, s->hi[i]);
        x[i] = wb_calib_space_coord(s, (int)i, p);
        const double scale = s->log[i] ? 1.0 : hi[i] - lo[i];
        dx[i] = fmin(o->step * scale, 0.5 * (hi[i] - lo[i]));
        xtol[i] = o->xtol * scale;
    }
    min_ctx c = {.s = s, .f = f, .user = user, .m = m, .max_evals = o->max_evals};
    nlopt_result res = NLOPT_SUCCESS;
    double last = HUGE_VAL;
    /* Nelder-Mead's simplex (and the others' trust regions) may collapse
     * on a ridge or at a jump of the objective: restart from the best
     * point while that pays */
    const int restarts = o->method == WB_CALIB_CRS2 ? 0 : o->restarts; /* a global search: one run */
    for (int run = 0; run <= restarts && m->evals < o->max_evals; ++run) {
        nlopt_opt opt = nlopt_create(METHOD_ALG[o->method], n);
        if (!opt) return wb_fail(err, WB_ERR_NOMEM, "NLopt: cannot create the optimizer");
        c.opt = opt;
        nlopt_set_lower_bounds(opt, lo);
        nlopt_set_upper_bounds(opt, hi);
        nlopt_set_min_objective(opt, nlopt_objective, &c);
        nlopt_set_xtol_abs(opt, xtol);
        nlopt_set_ftol_abs(opt, o->ftol);
        nlopt_set_maxeval(opt, o->max_evals - m->evals + 1); /* the restart's first point is known */
        nlopt_set_initial_step(opt, dx);
        if (o->method == WB_CALIB_CRS2) {
            nlopt_srand(WB_CALIB_SEED);
            nlopt_set_population(opt, 10 * (n + 1)); /* NLopt's own default, made explicit */
        }
        if (run > 0)
            for (unsigned i = 0; i < n; ++i) x[i] = wb_calib_space_coord(s, (int)i, m->best[i]);
        double fx = 0;
        res = nlopt_optimize(opt, x, &fx);
        nlopt_destroy(opt);
        m->runs++;
        /* another run only after one that paid: by more than ftol and 1 % (the
         * objective of a fixed-step run is noisy at that level) */
        if (c.failed || res < 0 || !(m->fbest < last - o->ftol && m->fbest < (1 - RESTART_GAIN) * last)) break;
        last = m->fbest;
    }
    if (m->evals >= o->max_evals && !c.failed) res = NLOPT_MAXEVAL_REACHED; /* our budget, across the runs */
    m->result = (int)res;
    snprintf(m->stop, sizeof m->stop, "%s", nlopt_result_to_string(res));
    if (c.failed == WB_ERR_NOMEM) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    if (c.failed) return WB_ERR_SOLVER; /* the objective's caller has the message */
    if (m->evals == 0)
        return wb_fail(err, WB_ERR_SOLVER, "NLopt %s refused the problem: %s", METHOD_NLOPT[o->method], m->stop);
    return WB_OK;
}

void wb_calib_min_free(wb_calib_min *m)
{
    free(m->f);
    free(m->p);
    m->f = m->p = NULL;
}
