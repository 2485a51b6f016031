/* walkbench — calibration of a fixed native contact (calibrate.h): the
 * objective's runs on the pool, the held-out scenarios, the validation and
 * the calibration that joins them to the search space
 * (calibrate_space.c) and the optimizer (calibrate_search.c). */
#include "calibrate.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "pool.h"
#include "walkbench/reference.h"
#include "walkbench/adapter.h"
#include "walkbench/fields.h"
#include "walkbench/report.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

const char *const wb_calib_default_heldout[4] = {"model.gamma=0.01", "model.gamma=0.04", "contact.k=0.5e6",
                                                 "contact.k=1.5e6"};

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- weights -------------------------------------------------------------------- */

wb_calib_weights wb_calib_weights_default(void)
{
    return (wb_calib_weights){.length = 1, .period = 1, .normal = 1, .friction = 1, .fall = 10};
}

/* ---- runs ------------------------------------------------------------------------------- */

wb_calib_errors wb_calib_score(const wb_calib_figures *ref, const wb_calib_figures *x, const wb_calib_weights *w)
{
    wb_calib_errors e = {NAN, NAN, NAN, NAN, w->fall};
    if (ref->verdict != WB_CAL_WALKS || x->verdict != WB_CAL_WALKS) return e;
    e.L = (x->L - ref->L) / ref->L;
    e.T = (x->T - ref->T) / ref->T;
    e.N = (x->N - ref->N) / ref->N;
    e.F = (x->F - ref->F) / ref->F;
    const double sum = w->length * e.L * e.L + w->period * e.T * e.T + w->normal * e.N * e.N +
                       w->friction * e.F * e.F;
    const double score = sum / (w->length + w->period + w->normal + w->friction);
    /* a walk without a figure (no complete step) is no gait */
    e.score = isfinite(score) ? score : w->fall;
    return e;
}

/* One whole run of d on e (for time [s], <= 0: d's) into *f. */
static void run_figures(const wb_desc *d, const wb_engine_ops *e, double time, wb_calib_figures *f)
{
    memset(f, 0, sizeof *f);
    f->fall_time = f->L = f->T = f->N = f->F = NAN;
    wb_run_opts ro = wb_run_opts_default();
    if (time > 0) ro.time = time;
    wb_result r;
    wb_error err = {{0}};
    if (wb_run(d, e, &ro, &r, &err) != WB_OK) {
        f->verdict = WB_CAL_ERROR;
        snprintf(f->why, sizeof f->why, "%.95s", err.msg);
        return;
    }
    f->verdict = r.diverged ? WB_CAL_DIVERGED : r.fell ? WB_CAL_FELL : WB_CAL_WALKS;
    if (r.diverged) snprintf(f->why, sizeof f->why, "%.95s", r.diverge_reason);
    else if (r.fell) snprintf(f->why, sizeof f->why, "%s", r.fall_reason);
    f->fall_time = r.fall_time;
    f->strikes = r.strikes;
    f->period = r.summary.period;
    /* the steady steps: the last WB_CALIB_STEPS, or the last half of fewer */
    const int n = r.gait.nsteps < 2 * WB_CALIB_STEPS ? r.gait.nsteps / 2 : WB_CALIB_STEPS;
    double L = 0, T = 0, N = 0, F = 0;
    for (int k = r.gait.nsteps - n; k < r.gait.nsteps; ++k) {
        const wb_step *st = &r.gait.steps[k];
        L += st->length;
        T += st->period;
        N += fmax(st->peak_normal[0], st->peak_normal[1]);
        F += fmax(st->peak_friction[0], st->peak_friction[1]);
    }
    f->steps = n;
    if (n > 0) f->L = L / n, f->T = T / n, f->N = N / n, f->F = F / n;
    if (f->verdict == WB_CAL_WALKS && !(isfinite(f->L) && isfinite(f->T) && isfinite(f->N) && isfinite(f->F))) {
        f->verdict = WB_CAL_FELL; /* walked no complete step: no gait to compare */
        snprintf(f->why, sizeof f->why, "fewer than 2 complete steps");
    }
    wb_result_free(&r);
}

/* A batch of runs on the pool: descs[k] on engines[k]. */
typedef struct batch {
    const wb_desc *descs;
    const wb_engine_ops *const *engines;
    double time;
    wb_calib_figures *out;
    int lost;      /* the first run the tool lost, -1: none */
    char why[200]; /* ... and why */
} batch;

static int batch_work(void *user, int k, const char *path)
{
    const batch *b = user;
    wb_calib_figures f;
    run_figures(&b->descs[k], b->engines[k], b->time, &f);
    wb_error err = {{0}};
    if (wb_write_data(path, &f, sizeof f, &err) == WB_OK) return 0;
    fprintf(stderr, "walkbench calibrate: %s\n", err.msg);
    return -1;
}

static void batch_collect(void *user, int k, const char *path, const wb_pool_end *end)
{
    batch *b = user;
    wb_calib_figures *f = &b->out[k];
    char *file = NULL;
    size_t len = 0;
    if (end->ok && wb_read_input(path, WB_OUTPUT_MAX, "a worker's result", &file, &len, NULL) == WB_OK &&
        len == sizeof *f) {
        memcpy(f, file, sizeof *f);
        free(file);
        return;
    }
    free(file);
    /* lost by the tool (its worker killed, failed or timed out): not a
     * verdict on the settings; the calibration stops (run_batch) */
    if (b->lost < 0) {
        b->lost = k;
        wb_pool_why(end, b->why, sizeof b->why);
    }
}

static int run_batch(const wb_calib_plan *p, const wb_desc *descs, const wb_engine_ops *const *engines, int n,
                     wb_calib_figures *out, wb_error *err)
{
    batch b = {descs, engines, p->time, out, -1, ""};
    const int workers = p->jobs < n ? p->jobs : n;
    const wb_pool_spec spec = {.n = n, .workers = workers, .tmpdir_parent = p->workdir, .progress = 0,
                               .what = "runs", .work = batch_work, .collect = batch_collect, .user = &b,
                               .timeout = p->unit_timeout};
    const int rc = wb_pool_run(&spec, err);
    if (rc != WB_OK || b.lost < 0) return rc;
    return wb_fail(err, WB_ERR_LOST, "the run of %.200s on %s has no result (%s): a failure of walkbench or of this "
                   "machine, not of the settings", descs[b.lost].name, engines[b.lost]->name, b.why);
}

/* d with the fitted parameters at values (the static penetration's, i.e.
 * the mode's defaults, when values is NULL): any setting of theirs in d is
 * dropped first. */
static int with_values(const wb_calib_space *s, const wb_desc *d, const double *values, wb_desc *out, wb_error *err)
{
    *out = *d;
    const wb_engine_ops *e = s->engine;
    int n = 0;
    for (int i = 0; i < d->nsettings; ++i) {
        const wb_setting *st = &d->settings[i];
        int fitted = 0;
        for (int k = 0; k < s->n; ++k)
            fitted |= !strcmp(st->engine, e->name) && !strcmp(st->key, e->params[s->index[k]].name);
        if (!fitted) out->settings[n++] = *st;
    }
    out->nsettings = n;
    for (int k = 0; values && k < s->n; ++k)
        if (wb_desc_set_param(out, e->name, e->params[s->index[k]].name, values[k], "calibrate", err) != WB_OK)
            return WB_ERR_INPUT;
    return WB_OK;
}

/* ---- held-out scenarios ---------------------------------------------------------------- */

enum { SETTLE_STRIKES = 40 };
#define SETTLE_AFTER 0.05 /* [s] after a heel strike: past the impact and the trailing leg's lift-off */
#define SETTLE_STEP 0.25  /* the largest relative change of the key between two settled states */

/* d walked SETTLE_STRIKES heel strikes on the reference, its state
 * SETTLE_AFTER after the last one (x0 back to 0) into d->init.  0, or -1
 * when it falls (why). */
static int settle(const wb_engine_ops *ref, wb_desc *d, char *why, size_t len)
{
    wb_run_opts ro = wb_run_opts_default();
    ro.steps = 0;
    ro.time = 1e9;
    ro.stop_strike = SETTLE_STRIKES;
    ro.stop_delay = SETTLE_AFTER;
    wb_result r;
    wb_error err = {{0}};
    if (wb_run(d, ref, &ro, &r, &err) != WB_OK) {
        snprintf(why, len, "%.200s", err.msg);
        return -1;
    }
    const int ok = !r.fell && !r.diverged && r.strikes >= SETTLE_STRIKES;
    if (!ok) snprintf(why, len, "the reference %s", r.diverged ? "diverged" : "falls");
    else
        d->init = (wb_initial){.theta1 = r.final_q[2], .theta2 = r.final_q[3], .x0 = 0.0, .y0 = r.final_q[1],
                               .omega1 = r.final_qd[2], .omega2 = r.final_qd[3], .vx0 = r.final_qd[0],
                               .vy0 = r.final_qd[1]};
    wb_result_free(&r);
    return ok ? 0 : -1;
}

/* Held-out variant "section.key=value": a real scenario key (its field
 * f, section, key) and the value it goes to.  0, or -1 with why. */
static int heldout_parse(const char *variant, const wb_field **f, char section[64], char key[64], double *target,
                         char *why, size_t len)
{
    const char *dot = strchr(variant, '.'), *eq = strchr(variant, '=');
    *f = NULL;
    if (dot && eq && dot < eq && (size_t)(dot - variant) < 64 && (size_t)(eq - dot - 1) < 64) {
        snprintf(section, 64, "%.*s", (int)(dot - variant), variant);
        snprintf(key, 64, "%.*s", (int)(eq - dot - 1), dot + 1);
        *f = wb_field_find(section, key);
    }
    if (!dot || !eq || dot > eq)
        snprintf(why, len, "%s: expected SECTION.KEY=NUMBER", variant);
    else if (!*f)
        snprintf(why, len, "%s: no scenario key %.*s ('walkbench keys' lists them)", variant, (int)(eq - variant),
                 variant);
    else if ((*f)->type != WB_FIELD_REAL)
        snprintf(why, len, "%s: %s.%s is not a real key (a variant is reached by continuation)", variant, section,
                 key);
    else if (wb_number_parse(eq + 1, target) != WB_NUMBER_OK)
        snprintf(why, len, "%s: '%s' is not a decimal number", variant, eq + 1);
    else
        return 0;
    return -1;
}

int wb_calib_heldout_check(const wb_desc *base, const char *variant, wb_error *err)
{
    const wb_field *f = NULL;
    char section[64], key[64], why[WB_ERROR_LEN - 64];
    double target = NAN;
    if (heldout_parse(variant, &f, section, key, &target, why, sizeof why) != 0)
        return wb_fail(err, WB_ERR_INPUT, "--heldout %s", why);
    wb_desc d = *base;
    wb_error bad = {{0}};
    if (wb_scenario_override(&d, variant, &bad) != WB_OK) {
        /* its message begins "override VARIANT: " */
        const size_t n = strlen("override ");
        const char *msg = strncmp(bad.msg, "override ", n) ? bad.msg : bad.msg + n;
        return wb_fail(err, WB_ERR_INPUT, "--heldout %s", msg);
    }
    return WB_OK;
}

/* The variant "section.key=value" of base from a settled state: the
 * reference's gait on base, continued to the value in steps of at most
 * SETTLE_STEP of the key's change relative to its base value, settled at
 * each.  0, or -1 with why (the reference falls on the way; the variant
 * itself is checked before any work, wb_calib_heldout_check). */
static int heldout_desc(const wb_engine_ops *ref, const wb_desc *base, const char *variant, wb_desc *out, char *why,
                        size_t len)
{
    char section[64], key[64];
    const wb_field *f = NULL;
    double target = NAN;
    if (heldout_parse(variant, &f, section, key, &target, why, len) != 0) return -1;
    wb_desc d = *base;
    const double from = wb_field_get(f, base);
    const double rel = from != 0 ? fabs(target - from) / fabs(from) : 1.0;
    int steps = (int)ceil(rel / SETTLE_STEP - 1e-9);
    if (steps < 1) steps = 1;
    char w[208];
    if (settle(ref, &d, w, sizeof w) != 0) {
        snprintf(why, len, "%.40s: %.180s on the base scenario", variant, w);
        return -1;
    }
    for (int i = 1; i <= steps; ++i) {
        char set[160];
        const double v = i == steps ? target : from + (target - from) * i / steps;
        snprintf(set, sizeof set, "%s.%s=%.17g", section, key, v);
        wb_error err = {{0}};
        if (wb_scenario_override(&d, set, &err) != WB_OK) {
            snprintf(why, len, "%.200s", err.msg);
            return -1;
        }
        if (settle(ref, &d, w, sizeof w) != 0) {
            snprintf(why, len, "%.40s: %.150s at %.40s = %.6g", variant, w, key, v);
            return -1;
        }
    }
    *out = d;
    return 0;
}

/* ---- the calibration ------------------------------------------------------------------------- */

typedef struct calib_ctx {
    const wb_calib_plan *p;
    wb_calib_result *r;
    const wb_engine_ops *engines[WB_CALIB_MAX_SCEN]; /* the engine, once per scenario */
    wb_desc descs[WB_CALIB_MAX_SCEN];
    wb_calib_figures ref[WB_CALIB_MAX_SCEN], got[WB_CALIB_MAX_SCEN];
    double t0;
    wb_error *err;
} calib_ctx;

static void progress(const calib_ctx *c, const double p[], int eval, double J)
{
    const wb_calib_plan *pl = c->p;
    const wb_calib_space *s = &c->r->space;
    if (!pl->progress) return;
    const double best = eval == 1 || J < c->r->min.fbest ? J : c->r->min.fbest;
    fprintf(stderr, "%scalibrate %s: eval %d/%d", pl->progress == 2 ? "\r" : "", s->engine->name, eval,
            pl->opts.max_evals);
    for (int k = 0; k < s->n; ++k) fprintf(stderr, " %s %.4g", s->engine->params[s->index[k]].name, p[k]);
    fprintf(stderr, ": J %.4g, best %.4g, %.0f s%s", J, best, now() - c->t0, pl->progress == 2 ? "   " : "\n");
    fflush(stderr);
}

static double objective(void *user, const double p[], int eval)
{
    calib_ctx *c = user;
    const wb_calib_plan *pl = c->p;
    for (int s = 0; s < pl->nfit; ++s)
        if (with_values(&c->r->space, &pl->fit[s], p, &c->descs[s], c->err) != WB_OK) return NAN;
    if (run_batch(pl, c->descs, c->engines, pl->nfit, c->got, c->err) != WB_OK) return NAN;
    c->r->evals_runs += pl->nfit;
    double J = 0;
    for (int s = 0; s < pl->nfit; ++s) J += wb_calib_score(&c->ref[s], &c->got[s], &pl->weights).score;
    J /= pl->nfit;
    progress(c, p, eval, J);
    return J;
}

static double round_digits(double x, int digits)
{
    char buf[48];
    snprintf(buf, sizeof buf, "%.*e", digits - 1, x);
    return strtod(buf, NULL);
}

static double mean_score(const wb_calib_result *r, int heldout, int after)
{
    double sum = 0;
    int n = 0;
    for (int i = 0; i < r->ncases; ++i) {
        if (r->cases[i].heldout != heldout) continue;
        sum += after ? r->cases[i].e_after.score : r->cases[i].e_before.score;
        n++;
    }
    return n ? sum / n : NAN;
}

#define NUDGE 1e-12 /* the relative change of the fitted values that shows the objective's resolution */

/* The validation: before and after on every case, the held-out cases'
 * reference, each snippet read back and run on the first scenario, and the
 * fitted values nudged by NUDGE there. */
static int validate(const wb_calib_plan *p, wb_calib_result *r, const wb_desc *held, int nheld,
                    const wb_calib_figures *ref_fit, wb_error *err)
{
    const wb_calib_space *s = &r->space;
    const int ncase = p->nfit + nheld;
    const int n = 3 * ncase + r->nsnippets + 1; /* and the fitted values nudged by round-off */
    wb_desc *descs = calloc((size_t)n, sizeof *descs);
    const wb_engine_ops **engines = calloc((size_t)n, sizeof *engines);
    wb_calib_figures *out = calloc((size_t)n, sizeof *out);
    int rc = descs && engines && out ? WB_OK : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    const wb_engine_ops *ref = p->reference ? p->reference : &wb_engine_reference;
    for (int i = 0; rc == WB_OK && i < ncase; ++i) {
        const wb_desc *d = i < p->nfit ? &p->fit[i] : &held[i - p->nfit];
        descs[3 * i] = *d;
        engines[3 * i] = ref;
        engines[3 * i + 1] = engines[3 * i + 2] = s->engine;
        rc = with_values(s, d, NULL, &descs[3 * i + 1], err);
        if (rc == WB_OK) rc = with_values(s, d, r->fitted, &descs[3 * i + 2], err);
    }
    for (int k = 0; rc == WB_OK && k < r->nsnippets; ++k) {
        engines[3 * ncase + k] = s->engine;
        rc = with_values(s, &p->fit[0], r->snippets[k].value, &descs[3 * ncase + k], err);
    }
    double nudged[WB_CALIB_MAX_PARAMS];
    for (int k = 0; k < s->n; ++k) nudged[k] = r->fitted[k] * (1 + NUDGE);
    engines[n - 1] = s->engine;
    if (rc == WB_OK) rc = with_values(s, &p->fit[0], nudged, &descs[n - 1], err);
    if (rc == WB_OK) rc = run_batch(p, descs, engines, n, out, err);
    if (rc == WB_OK) r->nudged_score = wb_calib_score(&ref_fit[0], &out[n - 1], &p->weights).score;
    for (int i = 0; rc == WB_OK && i < ncase; ++i) {
        wb_calib_case *c = &r->cases[r->ncases++];
        snprintf(c->name, sizeof c->name, "%s", i < p->nfit ? p->fit_names[i] : held[i - p->nfit].name);
        c->heldout = i >= p->nfit;
        /* the fitted scenarios' reference ran before the search, on the same description */
        c->ref = i < p->nfit ? ref_fit[i] : out[3 * i];
        c->before = out[3 * i + 1];
        c->after = out[3 * i + 2];
        c->e_before = wb_calib_score(&c->ref, &c->before, &p->weights);
        c->e_after = wb_calib_score(&c->ref, &c->after, &p->weights);
    }
    for (int k = 0; rc == WB_OK && k < r->nsnippets; ++k) {
        wb_calib_snippet *sn = &r->snippets[k];
        sn->score = wb_calib_score(&ref_fit[0], &out[3 * ncase + k], &p->weights).score;
        /* the same parameters run the same, to the bit; parameters off by
         * round-off (ERP and CFM back to kp and kd) run within the walk's
         * sensitivity to round-off, which the report shows */
        const double fitted = r->cases[0].e_after.score;
        sn->same = sn->loaded && sn->max_rel <= 1e-12 && (sn->max_rel > 0 || sn->score == fitted);
    }
    free(descs);
    free(engines);
    free(out);
    return rc;
}

int wb_calib_run(const wb_calib_plan *p, wb_calib_result *r, wb_error *err)
{
    memset(r, 0, sizeof *r);
    const double t0 = now();
    wb_error scratch = {{0}};
    if (!err) err = &scratch;
    if (p->nfit < 1 || p->nfit > WB_CALIB_MAX_SCEN)
        return wb_fail(err, WB_ERR_INPUT, "calibrate: 1 to %d scenarios, not %d", WB_CALIB_MAX_SCEN, p->nfit);
    if (wb_calib_space_init(&r->space, p->engine, p->bounds, p->nbounds, err) != WB_OK) return WB_ERR_INPUT;
    const wb_calib_space *s = &r->space;
    const wb_engine_ops *e = p->engine, *ref = p->reference ? p->reference : &wb_engine_reference;
    wb_calib_weights w = p->weights;
    if (!(w.fall > 0) || !(w.length + w.period + w.normal + w.friction > 0) || w.length < 0 || w.period < 0 ||
        w.normal < 0 || w.friction < 0)
        return wb_fail(err, WB_ERR_INPUT, "calibrate: weights must be >= 0, not all zero, and a fall's > 0");
    if (p->opts.max_evals < 1 || !(p->opts.xtol > 0) || !(p->opts.step > 0) || !(p->opts.ftol >= 0) ||
        (unsigned)p->opts.method >= WB_CALIB_NMETHODS)
        return wb_fail(err, WB_ERR_INPUT, "calibrate: bad optimizer options");
    /* every held-out variant is one before any work */
    for (int i = 0; !p->no_heldout && i < p->nheldout; ++i)
        if (wb_calib_heldout_check(&p->fit[0], p->heldout[i], err) != WB_OK) return WB_ERR_INPUT;
    /* every scenario resolves for the engine (its settings checked); the
     * start: a setting of fit[0] where given, else the static penetration's */
    for (int i = 0; i < p->nfit; ++i) {
        wb_params prm;
        if (wb_params_resolve(e, &p->fit[i], &prm, err) != WB_OK) return WB_ERR_INPUT;
        if (i > 0) continue;
        const int idt = wb_param_index(e, "dt");
        r->dt = idt >= 0 ? prm.v[idt] : 0.0;
        for (int k = 0; k < s->n; ++k) {
            const wb_param_def *def = &e->params[s->index[k]];
            const double mid = s->log[k] ? sqrt(s->lo[k] * s->hi[k]) : 0.5 * (s->lo[k] + s->hi[k]);
            double v = wb_native_fixed_default(&p->fit[0], def->name);
            if (isnan(v)) v = def->def;
            if (isnan(v)) v = mid;
            r->before[k] = v;
            r->start_given[k] = prm.given[s->index[k]] && !isnan(prm.v[s->index[k]]);
            /* a default outside the search bounds (ODE's max_vel: a cap
             * that does not bind) starts the search at their middle: at
             * the nearest edge the objective may not yet feel the knob */
            r->start[k] = r->start_given[k] ? prm.v[s->index[k]] : v >= s->lo[k] && v <= s->hi[k] ? v : mid;
        }
    }
    calib_ctx c = {.p = p, .r = r, .t0 = t0, .err = err};
    for (int i = 0; i < p->nfit; ++i) {
        c.engines[i] = ref;
        c.descs[i] = p->fit[i];
    }
    /* the reference on every fitted scenario, once */
    int rc = run_batch(p, c.descs, c.engines, p->nfit, c.ref, err);
    for (int i = 0; rc == WB_OK && i < p->nfit; ++i)
        if (c.ref[i].verdict != WB_CAL_WALKS)
            rc = wb_fail(err, WB_ERR_INPUT, "%s: the reference (%s) does not walk it (%s): nothing to calibrate to",
                         p->fit_names[i], ref->name, c.ref[i].why);
    if (rc != WB_OK) return rc;
    for (int i = 0; i < p->nfit; ++i) c.engines[i] = e;
    /* the search */
    err->msg[0] = '\0';
    rc = wb_calib_minimize(s, &p->opts, r->start, objective, &c, &r->min, err);
    if (p->progress == 2) fputc('\n', stderr);
    if (rc != WB_OK) {
        if (!err->msg[0]) wb_fail(err, rc, "calibrate: the search stopped");
        wb_calib_min_free(&r->min);
        return rc;
    }
    for (int k = 0; k < s->n; ++k)
        r->fitted[k] = fmin(fmax(round_digits(r->min.best[k], 7), s->lo[k]), s->hi[k]);
    /* the held-out scenarios, from settled states */
    wb_desc held[WB_CALIB_MAX_SCEN];
    int nheld = 0;
    const char *const *variants = p->nheldout ? p->heldout : wb_calib_default_heldout;
    const int nvar = p->no_heldout ? 0 : p->nheldout ? p->nheldout : 4;
    for (int i = 0; i < nvar && nheld < WB_CALIB_MAX_SCEN; ++i) {
        char why[256];
        if (heldout_desc(ref, &p->fit[0], variants[i], &held[nheld], why, sizeof why) == 0) {
            snprintf(held[nheld].name, sizeof held[nheld].name, "%s, %s", p->fit_names[0], variants[i]);
            nheld++;
        } else if (r->nnotes < WB_CALIB_MAX_SCEN) {
            snprintf(r->notes[r->nnotes++], sizeof r->notes[0], "%s", why);
        }
    }
    /* the snippets, each read back */
    r->nsnippets = wb_calib_snippets(s, &p->fit[0], r->dt, r->fitted, r->snippets, WB_CALIB_MAX_SNIPPETS);
    for (int k = 0; k < r->nsnippets; ++k) {
        wb_calib_snippet *sn = &r->snippets[k];
        wb_error why = {{0}};
        if (wb_calib_snippet_load(s, &p->fit[0], sn, &why) != WB_OK) {
            snprintf(sn->note + strlen(sn->note), sizeof sn->note - strlen(sn->note), " NOT READ BACK: %s",
                     why.msg);
            memcpy(sn->value, r->fitted, sizeof sn->value);
            continue;
        }
        sn->max_rel = 0;
        for (int j = 0; j < s->n; ++j)
            sn->max_rel = fmax(sn->max_rel, fabs(sn->value[j] - r->fitted[j]) / fmax(fabs(r->fitted[j]), 1e-300));
    }
    rc = validate(p, r, held, nheld, c.ref, err);
    if (rc != WB_OK) {
        wb_calib_min_free(&r->min);
        return rc;
    }
    r->J_before = mean_score(r, 0, 0);
    r->J_after = mean_score(r, 0, 1);
    r->J_held_before = mean_score(r, 1, 0);
    r->J_held_after = mean_score(r, 1, 1);
    r->wall = now() - t0;
    return WB_OK;
}

void wb_calib_result_free(wb_calib_result *r)
{
    wb_calib_min_free(&r->min);
}
