/* walkbench — the population bench's statistics, pick and outputs
 * (population_internal.h).
 *
 * Every statistic is over the walkers whose gait the engines ran from
 * (a stable gait on the reference) and on which the reference's own run
 * from that gait walks.  Percentiles are nearest-rank order statistics
 * (the p-th percentile of n values is the ceil(p n)-th smallest): they
 * need no interpolation, so a run that fell -- counted as an infinite
 * error where falls count -- is an honest "falls" rather than a number.
 */
#include <cjson/cJSON.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doc.h"
#include "harness_internal.h"
#include "plot.h"
#include "population_internal.h"
#include "journal.h"
#include "walkbench/fields.h"
#include "walkbench/report.h"


/* Fewest walking walkers a rank correlation is reported on. */
#define MIN_CORR 6

enum { Q_L, Q_T, Q_N, Q_F, NQ };
static const char *const Q_NAME[NQ] = {"step_length", "step_period", "peak_normal", "peak_friction"};

/* One run (engine, dt) over the population. */
typedef struct pop_stats {
    const wb_pop_run *run;
    int considered;      /* walkers it is judged on */
    int walks;           /* ... on which it walks */
    double fall_fraction;
    double med[NQ], p90[NQ], worst[NQ]; /* |relative error| among those it walks */
    double bias, p10s, p90s;            /* step length's signed error: median, 10th and 90th percentile */
    double gait_p90;     /* p90 of max(|err L|, |err T|), a fall infinite */
    double energy_med, energy_p90; /* the energy residual per step (harness.h): signed median, p90 of |.| */
    double cost;         /* median CPU s per simulated s */
    double rtf;          /* median real-time factor */
    double rho[WB_POP_NDIMS]; /* Spearman rank correlation of |err L| with each key (NaN: too few) */
} pop_stats;

static double row_err(const wb_bench_row *r, int q)
{
    const double e[NQ] = {r->err_length, r->err_period, r->err_normal, r->err_friction};
    return fabs(e[q]);
}

/* The nearest-rank p-quantile of n sorted values (NaN for none). */
static double rank_q(const double *sorted, int n, double p)
{
    if (n <= 0) return NAN;
    int k = (int)ceil(p * n) - 1;
    if (k < 0) k = 0;
    if (k > n - 1) k = n - 1;
    return sorted[k];
}

/* The walkers run r is judged on: the gait ran and the reference walked. */
static const wb_bench_row *judged(const wb_pop_result *res, int k, int r)
{
    const wb_pop_member *w = &res->walkers[k];
    if (!w->ran) return NULL;
    const wb_bench_row *rows = &res->rows[(size_t)k * res->nruns];
    for (int q = 0; q < res->nruns; ++q)
        if (res->runs[q].engine->mode == WB_MODE_REFERENCE && rows[q].verdict != WB_WALKS) return NULL;
    return &rows[r];
}

static void stats_of(const wb_pop_result *res, int r, pop_stats *st)
{
    memset(st, 0, sizeof *st);
    st->run = &res->runs[r];
    const int n = res->n;
    double *v = malloc((size_t)(n + 1) * sizeof *v), *g = malloc((size_t)(n + 1) * sizeof *g);
    double *cost = malloc((size_t)(n + 1) * sizeof *cost), *rtf = malloc((size_t)(n + 1) * sizeof *rtf);
    double *x = malloc((size_t)(n + 1) * sizeof *x), *work = malloc((size_t)(2 * n + 2) * sizeof *work);
    int nc = 0, nw = 0;
    for (int k = 0; k < n; ++k) {
        const wb_bench_row *row = judged(res, k, r);
        if (!row || row->verdict == WB_NO_RESULT) continue;
        const int walks = row->verdict == WB_WALKS && isfinite(row->err_length) && isfinite(row->err_period);
        g[nc] = walks ? fmax(row_err(row, Q_L), row_err(row, Q_T)) : INFINITY;
        if (row->sim_time > 0 && isfinite(row->cpu_time)) {
            cost[nc] = row->cpu_time / row->sim_time;
            rtf[nc] = row->wall_time > 0 ? row->sim_time / row->wall_time : NAN;
        } else {
            cost[nc] = rtf[nc] = NAN;
        }
        nc++;
        nw += walks;
    }
    st->considered = nc;
    st->walks = nw;
    st->fall_fraction = nc ? (double)(nc - nw) / nc : NAN;
    gsl_sort(g, 1, (size_t)nc);
    st->gait_p90 = nc ? rank_q(g, nc, 0.9) : NAN;
    gsl_sort(cost, 1, (size_t)nc);
    gsl_sort(rtf, 1, (size_t)nc);
    st->cost = rank_q(cost, nc, 0.5);
    st->rtf = rank_q(rtf, nc, 0.5);
    for (int q = 0; q < NQ; ++q) {
        int m = 0;
        for (int k = 0; k < n; ++k) {
            const wb_bench_row *row = judged(res, k, r);
            if (row && row->verdict == WB_WALKS && isfinite(row_err(row, q))) v[m++] = row_err(row, q);
        }
        gsl_sort(v, 1, (size_t)m);
        st->med[q] = rank_q(v, m, 0.5);
        st->p90[q] = rank_q(v, m, 0.9);
        st->worst[q] = m ? v[m - 1] : NAN;
    }
    int m = 0;
    for (int k = 0; k < n; ++k) {
        const wb_bench_row *row = judged(res, k, r);
        if (row && row->verdict == WB_WALKS && isfinite(row->err_length)) v[m++] = row->err_length;
    }
    gsl_sort(v, 1, (size_t)m);
    st->bias = rank_q(v, m, 0.5);
    int me = 0;
    for (int k = 0; k < n; ++k) {
        const wb_bench_row *row = judged(res, k, r);
        if (row && row->verdict == WB_WALKS && isfinite(row->energy_residual)) x[me++] = row->energy_residual;
    }
    gsl_sort(x, 1, (size_t)me);
    st->energy_med = rank_q(x, me, 0.5);
    for (int i = 0; i < me; ++i) x[i] = fabs(x[i]);
    gsl_sort(x, 1, (size_t)me);
    st->energy_p90 = rank_q(x, me, 0.9);
    st->p10s = rank_q(v, m, 0.1);
    st->p90s = rank_q(v, m, 0.9);
    for (int j = 0; j < WB_POP_NDIMS; ++j) {
        m = 0;
        for (int k = 0; k < n; ++k) {
            const wb_bench_row *row = judged(res, k, r);
            if (row && row->verdict == WB_WALKS && isfinite(row->err_length)) {
                v[m] = fabs(row->err_length);
                x[m++] = res->walkers[k].values[j];
            }
        }
        st->rho[j] = m >= MIN_CORR ? gsl_stats_spearman(v, 1, x, 1, (size_t)m, work) : NAN;
    }
    free(v);
    free(g);
    free(cost);
    free(rtf);
    free(x);
    free(work);
}

/* The key that drives run st's error most: the largest |rho| (-1: none). */
static int driver(const pop_stats *st, int skip)
{
    int best = -1;
    for (int j = 0; j < WB_POP_NDIMS; ++j)
        if (j != skip && isfinite(st->rho[j]) && (best < 0 || fabs(st->rho[j]) > fabs(st->rho[best]))) best = j;
    return best;
}

/* ---- the pick ------------------------------------------------------------------- */

/* What the population's pick judges accuracy by (wb_pick_sentence). */
#define PICK_ACCURACY "90th percentile error over the walkers (a fall a miss)"

/* The pick (pick.c) among the 3-D runs: accuracy the 90th percentile of
 * max(|err L|, |err T|) over the walkers, a fall infinite (so a run that
 * falls on more than a tenth of them never meets a target); the pool's
 * cost the median CPU s per simulated s over the walkers; the finalists
 * re-timed on the first walker with a stable gait, from its fixed point
 * (a run's cost per simulated second is the engine's and its dt's, near
 * alike on every walker: one walker times it). */
static int make_pick(const wb_pop_result *res, const pop_stats *st, int ns, wb_bench_pick *pick, wb_error *err)
{
    wb_pick_candidate *cand = calloc((size_t)ns + 1, sizeof *cand);
    if (!cand) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    int nc = 0;
    for (int i = 0; i < ns; ++i) {
        if (st[i].run->engine->mode == WB_MODE_REFERENCE) continue;
        wb_pick_candidate *c = &cand[nc++];
        snprintf(c->engine, sizeof c->engine, "%s", st[i].run->engine->name);
        c->dt = st[i].run->dt;
        c->accuracy = st[i].gait_p90;
        c->pool_cost = st[i].cost;
    }
    wb_desc d;
    int nd = 0;
    for (int k = 0; k < res->n && !nd; ++k)
        if (res->walkers[k].ran) {
            d = res->walkers[k].desc;
            d.init = wb_fp_initial_of(res->walkers[k].fp.s);
            nd = 1;
        }
    const int rc = wb_pick_make(res->plan, cand, nc, &d, nd, res->plan->retime, pick, err);
    free(cand);
    return rc;
}

/* ---- CSV and JSON ------------------------------------------------------------------ */

static int write_walkers(const wb_pop_result *res, wb_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/walkers.csv", res->plan->out);
    wb_atomic a;
    if (wb_atomic_open(&a, path, err) != WB_OK) return WB_ERR_IO;
    fprintf(a.f, "walker,base");
    for (int j = 0; j < WB_POP_NDIMS; ++j) fprintf(a.f, ",%s", wb_pop_dims[j].key);
    fprintf(a.f, ",gait_found,stable,period,step_length_m,step_period_s,max_multiplier,homotopy_stages,ran,why\n");
    for (int k = 0; k < res->n; ++k) {
        const wb_pop_member *w = &res->walkers[k];
        fprintf(a.f, "%d,%s", k + 1, res->plan->scenarios[w->base]);
        for (int j = 0; j < WB_POP_NDIMS; ++j) fprintf(a.f, ",%s", wb_number_text(w->values[j]));
        char why[sizeof w->fp.why];
        snprintf(why, sizeof why, "%s", w->fp.why);
        for (char *p = why; *p; ++p)
            if (*p == ',' || *p == '"' || *p == '\n') *p = ';';
        fprintf(a.f, ",%d,%d,%d,%.17g,%.17g,%.17g,%d,%d,%s\n", w->fp.converged, w->fp.stable, w->fp.period,
                w->fp.step_length, w->fp.step_period, w->fp.max_mult, w->gait.stages, w->ran, why);
    }
    return wb_atomic_commit(&a, err);
}

static void put_q(cJSON *o, const char *name, const double *q)
{
    cJSON *x = cJSON_AddObjectToObject(o, name);
    for (int i = 0; i < NQ; ++i) wb_json_put(x, Q_NAME[i], q[i]);
}

static cJSON *results_json(const wb_pop_result *res, const pop_stats *st, int ns, const wb_bench_pick *pick)
{
    const wb_bench_plan *p = res->plan;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "population", res->n);
    cJSON_AddNumberToObject(o, "seed", (double)p->seed);
    wb_json_put(o, "time_s", p->time);
    cJSON *dims = cJSON_AddArrayToObject(o, "design_space");
    for (int j = 0; j < WB_POP_NDIMS; ++j) {
        const wb_pop_dim *d = &wb_pop_dims[j];
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "key", d->key);
        wb_json_put(x, "lo", d->lo);
        wb_json_put(x, "hi", d->hi);
        cJSON_AddStringToObject(x, "scale", d->scale == WB_POP_ABS ? "absolute" : d->scale == WB_POP_BASE ? "base" : d->of);
        cJSON_AddBoolToObject(x, "log", d->log);
        cJSON_AddItemToArray(dims, x);
    }
    cJSON *ws = cJSON_AddArrayToObject(o, "walkers");
    for (int k = 0; k < res->n; ++k) {
        const wb_pop_member *w = &res->walkers[k];
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "name", w->name);
        cJSON_AddStringToObject(x, "base", p->scenarios[w->base]);
        cJSON *v = cJSON_AddObjectToObject(x, "values");
        for (int j = 0; j < WB_POP_NDIMS; ++j) wb_json_put(v, wb_pop_dims[j].key, w->values[j]);
        cJSON_AddBoolToObject(x, "stable_gait", w->ran);
        cJSON_AddNumberToObject(x, "period", w->fp.converged ? w->fp.period : 0);
        wb_json_put(x, "step_length_m", w->fp.converged ? w->fp.step_length : NAN);
        wb_json_put(x, "step_period_s", w->fp.converged ? w->fp.step_period : NAN);
        wb_json_put(x, "max_multiplier", w->fp.converged ? w->fp.max_mult : NAN);
        cJSON_AddStringToObject(x, "why", w->fp.why);
        cJSON_AddBoolToObject(x, "no_result", w->lost);
        cJSON_AddItemToArray(ws, x);
    }
    cJSON *es = cJSON_AddArrayToObject(o, "engines");
    for (int i = 0; i < ns; ++i) {
        const pop_stats *s = &st[i];
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "engine", s->run->engine->name);
        wb_json_put(x, "dt_s", s->run->dt);
        cJSON_AddBoolToObject(x, "default_dt", s->run->default_dt);
        cJSON_AddNumberToObject(x, "walkers", s->considered);
        cJSON_AddNumberToObject(x, "walks", s->walks);
        wb_json_put(x, "fall_fraction", s->fall_fraction);
        put_q(x, "median_abs_rel_err", s->med);
        put_q(x, "p90_abs_rel_err", s->p90);
        put_q(x, "worst_abs_rel_err", s->worst);
        wb_json_put(x, "step_length_bias", s->bias);
        wb_json_put(x, "step_length_p10", s->p10s);
        wb_json_put(x, "step_length_p90", s->p90s);
        wb_json_put(x, "gait_p90_with_falls", s->gait_p90);
        wb_json_put(x, "energy_residual_median", s->energy_med);
        wb_json_put(x, "energy_residual_p90_abs", s->energy_p90);
        wb_json_put(x, "cpu_s_per_sim_s", s->cost);
        wb_json_put(x, "real_time_factor", s->rtf);
        cJSON *rho = cJSON_AddObjectToObject(x, "rank_correlation_abs_err_step_length");
        for (int j = 0; j < WB_POP_NDIMS; ++j) wb_json_put(rho, wb_pop_dims[j].key, s->rho[j]);
        cJSON_AddItemToArray(es, x);
    }
    cJSON *pk = cJSON_AddArrayToObject(o, "pick");
    for (int t = 0; t < WB_PICK_NTARGETS; ++t)
        cJSON_AddItemToArray(pk, wb_pick_json(wb_pick_targets[t], pick->final[t], pick->nfinal[t], &pick->choice[t]));
    return o;
}

/* ---- the plots ------------------------------------------------------------------------- */

typedef struct plot_ctx {
    const wb_pop_result *res;
    const pop_stats *st;
    int ns;
} plot_ctx;

static int colour(int e) { return 2 + e % (WB_PLOT_NCOLOURS - 2); }

/* log10 of an error for the plots: clamped into [-7, 0] (a zero error at the floor). */
static double lg(double e) { return e > 0 ? fmax(-7.0, fmin(0.0, log10(e))) : -7.0; }

/* Each run's |err| over the walkers, one row per run: a strip plot; a fall
 * a black cross at the right edge. */
static void draw_strip(const plot_ctx *c, int q)
{
    const int ns = c->ns;
    plcol0(1);
    plschr(0, 0.7);
    plenv(-7.5, 1.2, -0.5, ns - 0.5, 0, 10);
    pllab(q == Q_L ? "|relative error of step length| (log)" : "|relative error of step period| (log)", "",
          "error over the walkers (x, right: falls where the reference walks)");
    pllsty(3);
    for (int t = 0; t < 2; ++t) {
        const double xs[2] = {log10(wb_pick_targets[t]), log10(wb_pick_targets[t])}, ys[2] = {-0.5, ns - 0.5};
        plline(2, (PLFLT *)xs, (PLFLT *)ys);
    }
    pllsty(1);
    for (int i = 0; i < ns; ++i) {
        const double y0 = ns - 1 - i;
        plcol0(1);
        char label[64];
        if (c->st[i].run->dt > 0) snprintf(label, sizeof label, "%s %g", c->st[i].run->engine->name, c->st[i].run->dt);
        else snprintf(label, sizeof label, "%s", c->st[i].run->engine->name);
        plptex(-7.4, y0, 1, 0, 0, label);
        const int r = (int)(c->st[i].run - c->res->runs);
        for (int k = 0; k < c->res->n; ++k) {
            const wb_bench_row *row = judged(c->res, k, r);
            if (!row || row->verdict == WB_NO_RESULT) continue;
            /* a walker's jitter within its row, from its index: the same picture every run */
            const double jy = y0 + 0.6 * ((double)((k * 37) % 101) / 100.0 - 0.5);
            if (row->verdict != WB_WALKS || !isfinite(row_err(row, q))) {
                const PLFLT x = 0.8, y = jy;
                plcol0(1);
                plpoin(1, &x, &y, 5);
            } else {
                const PLFLT x = lg(row_err(row, q)), y = jy;
                plcol0(colour(i));
                plpoin(1, &x, &y, 17);
            }
        }
    }
    plschr(0, 1.0);
}

static void draw_strips(void *user)
{
    const plot_ctx *c = user;
    draw_strip(c, Q_L);
    draw_strip(c, Q_T);
}

/* |err L| of every run against each key, a panel a key; the last panel the legend. */
static void draw_params(void *user)
{
    const plot_ctx *c = user;
    plschr(0, 0.8);
    for (int j = 0; j < WB_POP_NDIMS; ++j) {
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < c->res->n; ++k) {
            lo = fmin(lo, c->res->walkers[k].values[j]);
            hi = fmax(hi, c->res->walkers[k].values[j]);
        }
        if (!(hi > lo)) {
            lo -= 0.5;
            hi += 0.5;
        }
        const double pad = 0.05 * (hi - lo);
        plcol0(1);
        plenv(lo - pad, hi + pad, -7, 0, 0, 20);
        pllab(wb_pop_dims[j].key, "|err L|", "");
        for (int i = 0; i < c->ns; ++i) {
            if (c->st[i].run->engine->mode == WB_MODE_REFERENCE) continue;
            const int r = (int)(c->st[i].run - c->res->runs);
            plcol0(colour(i));
            for (int k = 0; k < c->res->n; ++k) {
                const wb_bench_row *row = judged(c->res, k, r);
                if (!row || row->verdict != WB_WALKS || !isfinite(row->err_length)) continue;
                const PLFLT x = c->res->walkers[k].values[j], y = lg(fabs(row->err_length));
                plssym(0, 0.6);
                plpoin(1, &x, &y, 17);
                plssym(0, 1.0);
            }
        }
    }
    /* the legend, in the panels left */
    plcol0(1);
    plenv(0, 1, 0, 1, 0, -2);
    for (int i = 0, at = 0; i < c->ns; ++i) {
        if (c->st[i].run->engine->mode == WB_MODE_REFERENCE) continue;
        plcol0(colour(i));
        plschr(0, 0.6);
        plptex(0.02 + 0.5 * (at / 12), 0.95 - 0.08 * (at % 12), 1, 0, 0, c->st[i].run->engine->name);
        at++;
    }
    plschr(0, 1.0);
}

/* ---- the report ---------------------------------------------------------------------- */

static void pct(char *buf, size_t n, double v)
{
    if (isinf(v)) snprintf(buf, n, "falls");
    else if (!isfinite(v)) snprintf(buf, n, "–");
    else if (v < 1e-4) snprintf(buf, n, "%.1e", v);
    else snprintf(buf, n, "%.3g %%", 100 * v);
}

static void walkers_section(wb_doc *d, const wb_pop_result *res)
{
    int stable = 0, period[3] = {0, 0, 0}, lost = 0, unstable = 0, nogait = 0;
    for (int k = 0; k < res->n; ++k) {
        const wb_pop_member *w = &res->walkers[k];
        if (w->lost) {
            lost++;
            continue;
        }
        stable += w->ran;
        if (w->ran) period[w->fp.period == 1 ? 1 : 2]++;
        if (w->fp.converged && !w->fp.stable) unstable++;
        if (!w->fp.converged) nogait++;
    }
    const wb_bench_plan *p = res->plan;
    wb_doc_para(d, "%d walkers drawn by Latin hypercube (seed %lu) around %s. **%d (%.0f %%) have a stable "
                "periodic gait** on the reference (%d of period one, %d of period two) and are the population "
                "below; %d (%.0f %%) are dropped: %d with a periodic gait that is unstable, %d whose gait "
                "was lost on the way from their base (docs/population.md)%s.",
                res->n, p->seed, p->nscenarios == 2 ? "Tables I and II" : "the scenarios", stable,
                100.0 * stable / res->n, period[1], period[2], res->n - stable, 100.0 * (res->n - stable) / res->n,
                unstable, nogait, lost ? ", the rest have no result (their worker was lost)" : "");
    static const char *const head[] = {"key", "range", "scale", "why"};
    wb_doc_table(d, 4, head);
    for (int j = 0; j < WB_POP_NDIMS; ++j) {
        const wb_pop_dim *dim = &wb_pop_dims[j];
        char range[64], scale[64];
        snprintf(range, sizeof range, "%g to %g%s", dim->lo, dim->hi, dim->log ? " (log)" : "");
        if (dim->scale == WB_POP_ABS) snprintf(scale, sizeof scale, "value");
        else if (dim->scale == WB_POP_BASE) snprintf(scale, sizeof scale, "× the base's");
        else snprintf(scale, sizeof scale, "× %s", dim->of);
        const char *cells[] = {dim->key, range, scale, dim->why};
        wb_doc_row(d, NULL, cells);
    }
    wb_doc_table_end(d);
}

static void engines_section(wb_doc *d, const pop_stats *st, int ns)
{
    static const char *const head[] = {"engine", "dt [s]", "walkers", "falls", "L median", "L p90", "L worst",
                                       "T p90", "T worst", "N p90", "|f| p90", "L bias [p10, p90]",
                                       "energy residual [p90 of |.|]", "CPU s / sim s", "RTF", "drives |err L|"};
    wb_doc_table(d, 16, head);
    for (int i = 0; i < ns; ++i) {
        const pop_stats *s = &st[i];
        char dt[24], walkers[24], falls[24], c[8][24], bias[64], energy[64], cost[24], rtf[24], drv[96];
        if (s->run->dt > 0) snprintf(dt, sizeof dt, "%g", s->run->dt);
        else snprintf(dt, sizeof dt, "adaptive");
        snprintf(walkers, sizeof walkers, "%d", s->considered);
        snprintf(falls, sizeof falls, "%d (%.0f %%)", s->considered - s->walks,
                 s->considered ? 100 * s->fall_fraction : 0.0);
        pct(c[0], 24, s->med[Q_L]);
        pct(c[1], 24, s->p90[Q_L]);
        pct(c[2], 24, s->worst[Q_L]);
        pct(c[3], 24, s->p90[Q_T]);
        pct(c[4], 24, s->worst[Q_T]);
        pct(c[5], 24, s->p90[Q_N]);
        pct(c[6], 24, s->p90[Q_F]);
        if (isfinite(s->bias))
            snprintf(bias, sizeof bias, "%+.2g %% [%+.2g, %+.2g]", 100 * s->bias, 100 * s->p10s, 100 * s->p90s);
        else snprintf(bias, sizeof bias, "–");
        if (isfinite(s->energy_med))
            snprintf(energy, sizeof energy, "%+.2g %% [%.2g %%]", 100 * s->energy_med, 100 * s->energy_p90);
        else snprintf(energy, sizeof energy, "–");
        snprintf(cost, sizeof cost, isfinite(s->cost) ? "%.3g" : "–", s->cost);
        snprintf(rtf, sizeof rtf, isfinite(s->rtf) ? "%.0f×" : "–", s->rtf);
        const int a = s->run->engine->mode == WB_MODE_REFERENCE ? -1 : driver(s, -1);
        const int b = a >= 0 ? driver(s, a) : -1;
        if (a >= 0 && b >= 0)
            snprintf(drv, sizeof drv, "%s (%+.2f), %s (%+.2f)", wb_pop_dims[a].key, s->rho[a], wb_pop_dims[b].key,
                     s->rho[b]);
        else snprintf(drv, sizeof drv, "–");
        const char *cells[] = {s->run->engine->name, dt, walkers, falls, c[0], c[1], c[2], c[3], c[4], c[5], c[6],
                               bias, energy, cost, rtf, drv};
        wb_doc_row(d, s->run->engine->mode == WB_MODE_REFERENCE ? "ref" : NULL, cells);
    }
    wb_doc_table_end(d);
}

static void pick_section(wb_doc *d, const wb_bench_pick *p)
{
    for (int t = 0; t < WB_PICK_NTARGETS; ++t) {
        char what[1024];
        wb_pick_sentence(what, sizeof what, p->final[t], p->nfinal[t], &p->choice[t], PICK_ACCURACY);
        if (what[0])
            wb_doc_para(d, "For a %.0f %% accuracy target (step length and period within it on 90 %% of the "
                        "walkers, a fall counted as a miss), of the engines: %s.", 100 * wb_pick_targets[t], what);
        else
            wb_doc_para(d, "For a %.0f %% accuracy target no 3-D engine and dt of this population qualifies: none "
                        "walks 90 %% of the walkers within it.", 100 * wb_pick_targets[t]);
    }
    if (p->retime > 0)
        wb_doc_para(d, "The finalists (the %d cheapest per target by the population's own timing) were each timed "
                    "again %d times, one run at a time, on the first walker; finalists whose costs are within "
                    "timing noise of the cheapest's are tied, and the most accurate of them is chosen "
                    "(docs/results.md: the pick).", WB_PICK_FINALISTS, p->retime);
}

int wb_pop_write(const wb_pop_result *res, wb_error *err)
{
    const wb_bench_plan *p = res->plan;
    char path[4200];
    /* every run's row, of the walkers that ran */
    wb_bench_row *all = calloc((size_t)res->n * res->nruns + 1, sizeof *all);
    if (!all) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    int nall = 0;
    for (int k = 0; k < res->n; ++k)
        for (int r = 0; res->walkers[k].ran && r < res->nruns; ++r) {
            all[nall] = res->rows[(size_t)k * res->nruns + r];
            all[nall].ntraj = 0;
            all[nall++].traj = NULL;
        }
    snprintf(path, sizeof path, "%s/results.csv", p->out);
    int rc = wb_bench_write_csv(path, all, nall, err);
    free(all);
    if (rc == WB_OK) rc = write_walkers(res, err);
    if (rc != WB_OK) return WB_ERR_IO;

    pop_stats *st = calloc((size_t)res->nruns, sizeof *st);
    if (!st) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    for (int r = 0; r < res->nruns; ++r) stats_of(res, r, &st[r]);
    wb_bench_pick pick;
    rc = make_pick(res, st, res->nruns, &pick, err);
    if (rc != WB_OK) {
        free(st);
        return rc;
    }
    cJSON *j = results_json(res, st, res->nruns, &pick);
    snprintf(path, sizeof path, "%s/results.json", p->out);
    rc = wb_write_json(path, j, err);
    cJSON_Delete(j);

    /* the plots: the documented-dt runs */
    pop_stats *def = calloc((size_t)res->nruns, sizeof *def);
    int nd = 0;
    for (int r = 0; def && r < res->nruns; ++r)
        if (st[r].run->default_dt) def[nd++] = st[r];
    /* the strips: the engines (the reference's error is 0 by definition) */
    pop_stats *strip = calloc((size_t)res->nruns + 1, sizeof *strip);
    int nstrip = 0;
    for (int i = 0; strip && i < nd; ++i)
        if (def[i].run->engine->mode != WB_MODE_REFERENCE) strip[nstrip++] = def[i];
    plot_ctx sc = {res, strip, nstrip};
    const int strip_h = 120 + 22 * nstrip;
    if (rc == WB_OK && (!def || !strip)) rc = wb_fail(err, WB_ERR_NOMEM, "out of memory");
    if (rc == WB_OK) rc = wb_plot_page(p->out, "population_errors", 1100, 2 * strip_h, 1, 2, draw_strips, &sc, err);
    if (rc == WB_OK) rc = wb_plot_page(p->out, "population_parameters", 1200, 1000, 4, 4, draw_params, &sc, err);
    if (rc == WB_OK) {
        wb_doc d;
        wb_doc_begin(&d, "walkbench population",
                     "td,th{text-align:right}td:first-child{text-align:left}tr.ref{background:#f4f4d0}");
        wb_doc_heading(&d, 1, "walkbench: the engines over a population of walkers");
        wb_doc_para(&d, "Each walker's periodic gait is found on the reference core (fixedpoint); every engine "
                    "then starts from that gait's state -- the same for all -- and runs %.1f simulated seconds "
                    "at its documented dt%s. Errors are relative to the reference's own run from the same state; "
                    "percentiles are over the walkers on which the reference walks, among those the engine walks "
                    "(falls are counted apart); L is the step length, T the step period, N and |f| the peak "
                    "normal and friction forces; the energy residual is the energy per step that no force accounts for, over the slope's work (docs/results.md: the energy books): an engine's numerical injection (+) or dissipation (−). *drives |err L|* names the two keys whose values are most "
                    "rank-correlated (Spearman) with the engine's step length error.",
                    p->time, p->ladder ? " and on the dt ladder" : "");
        wb_doc_heading(&d, 2, "Walkers");
        walkers_section(&d, res);
        wb_doc_heading(&d, 2, "Recommendation");
        pick_section(&d, &pick);
        wb_doc_heading(&d, 2, "Per engine");
        engines_section(&d, st, res->nruns);
        wb_doc_figure(&d, p->out, "population_errors",
                      "Each engine's error over the walkers at its documented dt, a point a walker (dotted: 1 % and "
                      "5 %); top: step length, bottom: step period");
        wb_doc_figure(&d, p->out, "population_parameters",
                      "Step length error against each sampled key, each engine in its colour: which key drives "
                      "which engine's error");
        wb_doc_para(&d, "Every walker, its drawn values and its gait: walkers.csv; every run: results.csv; the "
                    "statistics: results.json.");
        rc = wb_doc_write(&d, p->out, "report", err);
    }
    free(strip);
    free(def);
    free(st);
    return rc;
}
