/* walkbench — the pick: which engine at which dt, by a cost measured to be
 * stable (harness.h).
 *
 * The bench's pool runs two runs at a time on a shared host, so its
 * timings rank the cheapest few only roughly: the pick takes the cheapest
 * few that meet each target (the finalists), times each again one run at
 * a time, k times, and compares their lower quartiles (timing noise only
 * slows a run); finalists within WB_PICK_TIE_RATIO of the cheapest are
 * tied within timing noise, and among them accuracy decides.  The choice
 * is a pure function of its inputs (wb_pick_choose), the timing another
 * (wb_pick_retime), so that a bench with other candidates and other
 * scenarios to time on (a population) uses both as they are.
 */
#include "harness_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "pool.h"
#include "walkbench/report.h"

const double wb_pick_targets[WB_PICK_NTARGETS] = {0.01, 0.05};

/* ---- the finalists ----------------------------------------------------------------- */

/* Ascending by the key, NaN last. */
static int cmp_key(double a, double b)
{
    if (isnan(a) || isnan(b)) return isnan(a) - isnan(b);
    return (a > b) - (a < b);
}

/* The order of last resort: engine name, then dt. */
static int cmp_name(const wb_pick_candidate *a, const wb_pick_candidate *b)
{
    const int s = strcmp(a->engine, b->engine);
    return s ? s : cmp_key(a->dt, b->dt);
}

int wb_pick_finalists(int n, const wb_pick_candidate *c, double target, int max, int *out)
{
    int m = 0;
    for (int i = 0; i < n; ++i) {
        if (!(c[i].accuracy <= target) || !isfinite(c[i].pool_cost)) continue;
        /* insert i among the cheapest so far, kept sorted; past max it drops out */
        int at = m;
        while (at > 0) {
            const wb_pick_candidate *p = &c[out[at - 1]];
            const int k = cmp_key(c[i].pool_cost, p->pool_cost);
            if (k > 0 || (k == 0 && cmp_name(&c[i], p) >= 0)) break;
            --at;
        }
        if (at >= max) continue;
        const int last = m < max ? m : max - 1;
        for (int j = last; j > at; --j) out[j] = out[j - 1];
        out[at] = i;
        if (m < max) ++m;
    }
    return m;
}

/* ---- the choice -------------------------------------------------------------------- */

int wb_pick_tied(const wb_pick_candidate *a, const wb_pick_candidate *b)
{
    return fmax(a->cost, b->cost) <= WB_PICK_TIE_RATIO * fmin(a->cost, b->cost);
}

static int has_cost(const wb_pick_candidate *f) { return isfinite(f->cost); }

/* a before b as the cheapest: cost, then accuracy, name, dt. */
static int cheaper(const wb_pick_candidate *a, const wb_pick_candidate *b)
{
    int k = cmp_key(a->cost, b->cost);
    if (!k) k = cmp_key(a->accuracy, b->accuracy);
    if (!k) k = cmp_name(a, b);
    return k < 0;
}

/* a before b among the tied: accuracy, then cost, name, dt. */
static int better(const wb_pick_candidate *a, const wb_pick_candidate *b)
{
    int k = cmp_key(a->accuracy, b->accuracy);
    if (!k) k = cmp_key(a->cost, b->cost);
    if (!k) k = cmp_name(a, b);
    return k < 0;
}

wb_pick_choice wb_pick_choose(int n, const wb_pick_candidate *f)
{
    wb_pick_choice ch = {-1, -1, 0, 0};
    for (int i = 0; i < n; ++i)
        if (has_cost(&f[i]) && (ch.cheapest < 0 || cheaper(&f[i], &f[ch.cheapest]))) ch.cheapest = i;
    if (ch.cheapest < 0) return ch;
    ch.chosen = ch.cheapest;
    for (int i = 0; i < n; ++i) {
        if (i == ch.cheapest || !has_cost(&f[i]) || !wb_pick_tied(&f[i], &f[ch.cheapest])) continue;
        ch.ntied++;
        if (better(&f[i], &f[ch.chosen])) ch.chosen = i;
    }
    ch.by_accuracy = ch.chosen != ch.cheapest;
    return ch;
}

/* ---- in words, and as JSON --------------------------------------------------------- */

static void at_dt(char *buf, size_t len, double dt)
{
    if (dt > 0) snprintf(buf, len, "at dt = %g s", dt);
    else snprintf(buf, len, "at its default tolerance"); /* an adaptive engine */
}

/* "0.0081 CPU s per simulated s (the lower quartile of 11 timings; median
 * 0.0085, 0.0080–0.0093 its 90 % interval)", or the pool's cost when f was
 * not re-timed. */
static void cost_text(char *buf, size_t len, const wb_pick_candidate *f)
{
    if (f->samples > 0)
        snprintf(buf, len,
                 "%.3g CPU s per simulated s (the lower quartile of %d timing%s; median %.3g, %.3g–%.3g its "
                 "%.0f %% interval)",
                 f->cost, f->samples, f->samples > 1 ? "s" : "", f->cost_median, f->cost_lo, f->cost_hi,
                 100 * WB_PICK_CONFIDENCE);
    else snprintf(buf, len, "%.3g CPU s per simulated s (the bench's pool, not re-timed)", f->cost);
}

void wb_pick_sentence(char *buf, size_t len, const wb_pick_candidate *f, int n, const wb_pick_choice *ch,
                      const char *what)
{
    (void)n;
    buf[0] = '\0';
    if (ch->chosen < 0) return;
    const wb_pick_candidate *c = &f[ch->chosen];
    char at[48], cost[200], rtf[64] = "";
    at_dt(at, sizeof at, c->dt);
    cost_text(cost, sizeof cost, c);
    if (c->samples > 0) snprintf(rtf, sizeof rtf, ", %.0f× real time (%.0f–%.0f×)", c->rtf_median, c->rtf_lo, c->rtf_hi);
    int w = snprintf(buf, len, "**%s** %s, %s %.2f %%, %s%s", c->engine, at, what, 100 * c->accuracy, cost, rtf);
    if (!ch->by_accuracy || w < 0 || (size_t)w >= len) return;
    const wb_pick_candidate *q = &f[ch->cheapest];
    at_dt(at, sizeof at, q->dt);
    snprintf(buf + w, len - (size_t)w,
             "; tied within timing noise with %s %s (%.3g CPU s per simulated s, within %g times; %s %.2f %%), "
             "the cheaper; chosen by accuracy",
             q->engine, at, q->cost, WB_PICK_TIE_RATIO, what, 100 * q->accuracy);
}

static void put(cJSON *o, const char *key, double v)
{
    if (isfinite(v)) cJSON_AddNumberToObject(o, key, v);
    else cJSON_AddNullToObject(o, key);
}

static void put_which(cJSON *o, const char *key, const wb_pick_candidate *f, int i)
{
    if (i < 0) {
        cJSON_AddNullToObject(o, key);
        return;
    }
    cJSON *w = cJSON_AddObjectToObject(o, key);
    cJSON_AddStringToObject(w, "engine", f[i].engine);
    put(w, "dt_s", f[i].dt);
}

cJSON *wb_pick_json(double target, const wb_pick_candidate *f, int n, const wb_pick_choice *ch)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "target", target);
    cJSON *arr = cJSON_AddArrayToObject(o, "finalists");
    for (int i = 0; i < n; ++i) {
        cJSON *j = cJSON_CreateObject();
        cJSON_AddStringToObject(j, "engine", f[i].engine);
        put(j, "dt_s", f[i].dt);
        put(j, "accuracy", f[i].accuracy);
        put(j, "pool_cpu_s_per_sim_s", f[i].pool_cost);
        cJSON_AddNumberToObject(j, "timings", f[i].samples);
        put(j, "cpu_s_per_sim_s", f[i].cost);
        put(j, "cpu_s_per_sim_s_median", f[i].cost_median);
        put(j, "cpu_s_per_sim_s_lo", f[i].cost_lo);
        put(j, "cpu_s_per_sim_s_hi", f[i].cost_hi);
        put(j, "real_time_factor_median", f[i].rtf_median);
        put(j, "real_time_factor_lo", f[i].rtf_lo);
        put(j, "real_time_factor_hi", f[i].rtf_hi);
        cJSON_AddBoolToObject(j, "tied_with_cheapest",
                              ch->cheapest >= 0 && i != ch->cheapest && has_cost(&f[i]) &&
                                  wb_pick_tied(&f[i], &f[ch->cheapest]));
        cJSON_AddItemToArray(arr, j);
    }
    put_which(o, "chosen", f, ch->chosen);
    put_which(o, "cheapest", f, ch->cheapest);
    cJSON_AddBoolToObject(o, "tie", ch->ntied > 0);
    cJSON_AddBoolToObject(o, "by_accuracy", ch->by_accuracy);
    return o;
}

/* ---- the timing -------------------------------------------------------------------- */

/* One timing: every desc run once, its sums. */
typedef struct timing {
    double cpu, wall, sim; /* [s] */
} timing;

typedef struct retime_ctx {
    const wb_bench_plan *plan;
    const wb_desc *descs;
    int ndescs;
    const wb_engine_ops **ops; /* per candidate */
    const wb_pick_candidate *c;
    int n;
    timing *got; /* [job]: job j is timing j / n of candidate j % n */
    int *ok;
} retime_ctx;

static int retime_work(void *user, int j, const char *path)
{
    const retime_ctx *x = user;
    const int i = j % x->n;
    timing t = {0, 0, 0};
    wb_run_opts ro = wb_run_opts_default();
    ro.time = x->plan->time;
    for (int s = 0; s < x->ndescs; ++s) {
        wb_result r;
        wb_error err = {{0}};
        if (wb_bench_run_at(&x->descs[s], x->ops[i], x->c[i].dt, &ro, &r, &err) != WB_OK) {
            fprintf(stderr, "walkbench bench: re-timing %s: %s\n", x->c[i].engine, err.msg);
            return -1;
        }
        t.cpu += r.cpu_time;
        t.wall += r.wall_time;
        t.sim += r.sim_time;
        wb_result_free(&r);
    }
    wb_error err = {{0}};
    if (wb_write_data(path, &t, sizeof t, &err) != WB_OK) {
        fprintf(stderr, "walkbench bench: %s\n", err.msg);
        return -1;
    }
    return 0;
}

static void retime_collect(void *user, int j, const char *path, const wb_pool_end *end)
{
    retime_ctx *x = user;
    if (!end->ok) return; /* a timing lost: the others decide */
    size_t len = 0;
    char *data = wb_read_file(path, &len);
    if (data && len == sizeof(timing)) {
        memcpy(&x->got[j], data, sizeof(timing));
        x->ok[j] = x->got[j].sim > 0 && x->got[j].wall > 0;
    }
    free(data);
}

int wb_pick_quartile(int k)
{
    if (k < 1) return 0;
    return (k + 1) / 4 > 1 ? (k + 1) / 4 : 1;
}

int wb_pick_order_stat(int k)
{
    if (k < 1) return 0;
    /* P(Binomial(k, 1/2) < j), summed as j grows: the interval x(j) ..
     * x(k + 1 - j) misses the median with twice that */
    double below = 0, term = ldexp(1.0, -k); /* C(k, 0) / 2^k */
    int j = 1;
    for (int i = 0; i + 1 <= (k + 1) / 2; ++i) {
        below += term; /* P(X <= i) */
        term *= (double)(k - i) / (i + 1);
        if (1 - 2 * below >= WB_PICK_CONFIDENCE) j = i + 1; /* x(i + 1) .. x(k - i) holds it */
        else break;
    }
    return j < (k + 1) / 2 ? j : (k + 1) / 2;
}

static int cmp_double(const void *a, const void *b)
{
    return cmp_key(*(const double *)a, *(const double *)b);
}

static double median_sorted(const double *v, int m)
{
    return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

int wb_pick_retime(const wb_bench_plan *plan, const wb_desc *descs, int ndescs, int k, wb_pick_candidate *c,
                   int n, wb_error *err)
{
    for (int i = 0; i < n; ++i) {
        c[i].samples = 0;
        c[i].cost = c[i].cost_median = c[i].cost_lo = c[i].cost_hi = c[i].pool_cost;
        c[i].rtf_median = c[i].rtf_lo = c[i].rtf_hi = NAN;
    }
    if (k <= 0 || n <= 0 || ndescs <= 0) return WB_OK;
    retime_ctx x = {plan, descs, ndescs, calloc((size_t)n, sizeof *x.ops), c, n,
                    calloc((size_t)n * (size_t)k, sizeof(timing)), calloc((size_t)n * (size_t)k, sizeof(int))};
    double *v = malloc((size_t)k * 2 * sizeof *v);
    int rc = x.ops && x.got && x.ok && v ? WB_OK : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    for (int i = 0; rc == WB_OK && i < n; ++i) {
        for (int e = 0; e < plan->nengines && !x.ops[i]; ++e)
            if (!strcmp(plan->engines[e]->name, c[i].engine)) x.ops[i] = plan->engines[e];
        if (!x.ops[i]) rc = wb_fail(err, WB_ERR_INPUT, "re-timing %s: not an engine of this bench", c[i].engine);
    }
    const wb_pool_spec spec = {.n = n * k, .workers = 1, .tmpdir_parent = plan->out, .progress = plan->progress,
                               .what = "re-timings", .work = retime_work, .collect = retime_collect, .user = &x,
                               .timeout = plan->unit_timeout};
    if (rc == WB_OK) rc = wb_pool_run(&spec, err);
    for (int i = 0; rc == WB_OK && i < n; ++i) {
        double *cost = v, *rtf = v + k;
        int m = 0;
        for (int s = 0; s < k; ++s) {
            const int j = s * n + i;
            if (!x.ok[j]) continue;
            cost[m] = x.got[j].cpu / x.got[j].sim;
            rtf[m++] = x.got[j].sim / x.got[j].wall;
        }
        if (!m) continue; /* no timing: the pool's cost stands */
        qsort(cost, (size_t)m, sizeof *cost, cmp_double);
        qsort(rtf, (size_t)m, sizeof *rtf, cmp_double);
        const int o = wb_pick_order_stat(m) - 1; /* the median's interval */
        c[i].samples = m;
        c[i].cost = cost[wb_pick_quartile(m) - 1];
        c[i].cost_median = median_sorted(cost, m);
        c[i].cost_lo = cost[o];
        c[i].cost_hi = cost[m - 1 - o];
        c[i].rtf_median = median_sorted(rtf, m);
        c[i].rtf_lo = rtf[o];
        c[i].rtf_hi = rtf[m - 1 - o];
    }
    free(x.ops);
    free(x.got);
    free(x.ok);
    free(v);
    return rc;
}

/* ---- the default bench's pick ------------------------------------------------------- */

int wb_pick_make(const wb_bench_plan *plan, const wb_pick_candidate *cand, int nc, const wb_desc *descs, int ndescs,
                 int k, wb_bench_pick *pick, wb_error *err)
{
    memset(pick, 0, sizeof *pick);
    pick->retime = k;
    /* the finalists of every target, each timed once (a finalist of both
     * targets has one timing, the same in both choices) */
    wb_pick_candidate timed[WB_PICK_NTARGETS * WB_PICK_FINALISTS];
    int nt = 0;
    for (int t = 0; t < WB_PICK_NTARGETS; ++t) {
        int idx[WB_PICK_FINALISTS];
        pick->nfinal[t] = wb_pick_finalists(nc, cand, wb_pick_targets[t], WB_PICK_FINALISTS, idx);
        for (int i = 0; i < pick->nfinal[t]; ++i) {
            const wb_pick_candidate *f = &cand[idx[i]];
            pick->final[t][i] = *f;
            int seen = 0;
            for (int m = 0; m < nt && !seen; ++m) seen = !cmp_name(&timed[m], f);
            if (!seen) timed[nt++] = *f;
        }
    }
    const int rc = wb_pick_retime(plan, descs, ndescs, k, timed, nt, err);
    if (rc != WB_OK) return rc;
    for (int t = 0; t < WB_PICK_NTARGETS; ++t) {
        for (int i = 0; i < pick->nfinal[t]; ++i)
            for (int m = 0; m < nt; ++m)
                if (!cmp_name(&timed[m], &pick->final[t][i])) pick->final[t][i] = timed[m];
        pick->choice[t] = wb_pick_choose(pick->nfinal[t], pick->final[t]);
    }
    return WB_OK;
}

int wb_bench_pick_make(const wb_bench_plan *plan, const wb_bench_row *rows, int n, int k, wb_bench_pick *pick,
                       wb_error *err)
{
    memset(pick, 0, sizeof *pick);
    wb_pick_candidate *cand = NULL;
    const int nc = wb_bench_candidates(rows, n, &cand);
    if (nc < 0) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    const int rc = wb_pick_make(plan, cand, nc, plan->descs, plan->nscenarios, k, pick, err);
    free(cand);
    return rc;
}
