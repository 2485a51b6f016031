/* walkbench — the benchmark's outputs: CSV, JSON, Markdown, HTML (harness.h). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anim.h"
#include "harness_internal.h"
#include "doc.h"
#include "stability.h"
#include "engines.h"
#include "walkbench/report.h"

static const char *verdict_name(wb_verdict v)
{
    switch (v) {
    case WB_WALKS: return "walks";
    case WB_FELL: return "fell";
    case WB_DIVERGED: return "diverged";
    case WB_ERROR: return "error";
    case WB_NO_RESULT: return "no result";
    }
    return "?";
}

static double rtf(const wb_bench_row *r)
{
    return r->wall_time > 0 ? r->sim_time / r->wall_time : NAN;
}

/* One table, every column with its unit, shared by the CSV and the JSON. */
typedef struct column {
    const char *name;
    double (*get)(const wb_bench_row *);
} column;

#define GET(field) static double get_##field(const wb_bench_row *r) { return (double)r->field; }
GET(dt) GET(fall_time) GET(strikes) GET(period) GET(step_length) GET(step_period) GET(speed)
GET(peak_normal) GET(peak_friction) GET(double_support) GET(slipped) GET(sim_time) GET(wall_time)
GET(cpu_time) GET(fidelity) GET(err_length) GET(err_period) GET(err_speed) GET(err_normal)
GET(err_friction) GET(default_dt) GET(period_tol) GET(cycle_spread) GET(spread_period) GET(friction_tv)
GET(tv_ratio) GET(calibrated) GET(energy_residual) GET(work_normal) GET(work_friction)
#undef GET

static const column COLUMNS[] = {
    {"dt_s", get_dt}, {"default_dt", get_default_dt}, {"fall_time_s", get_fall_time},
    {"heel_strikes", get_strikes}, {"gait_period", get_period}, {"period_tol", get_period_tol},
    {"cycle_spread", get_cycle_spread}, {"spread_period", get_spread_period}, {"step_length_m", get_step_length},
    {"step_period_s", get_step_period}, {"speed_mps", get_speed}, {"peak_normal_N", get_peak_normal},
    {"peak_friction_N", get_peak_friction}, {"double_support_s", get_double_support},
    {"slipped", get_slipped}, {"friction_tv_N", get_friction_tv}, {"friction_tv_ratio", get_tv_ratio},
    {"rel_err_step_length", get_err_length},
    {"rel_err_step_period", get_err_period}, {"rel_err_speed", get_err_speed},
    {"rel_err_peak_normal", get_err_normal}, {"rel_err_peak_friction", get_err_friction},
    {"energy_residual", get_energy_residual}, {"work_normal_rel", get_work_normal},
    {"work_friction_rel", get_work_friction}, {"law_fidelity_rms", get_fidelity}, {"sim_s", get_sim_time}, {"wall_s", get_wall_time},
    {"cpu_s", get_cpu_time}, {"real_time_factor", rtf}, {"calibrated", get_calibrated},
};
enum { NCOLUMNS = sizeof COLUMNS / sizeof COLUMNS[0] };

static int write_csv(const char *path, const wb_bench_row *rows, int n, wb_error *err)
{
    wb_atomic a;
    if (wb_atomic_open(&a, path, err) != WB_OK) return WB_ERR_IO;
    fprintf(a.f, "scenario,engine,verdict,why,settings");
    for (int c = 0; c < NCOLUMNS; ++c) fprintf(a.f, ",%s", COLUMNS[c].name);
    fputc('\n', a.f);
    for (int k = 0; k < n; ++k) {
        const wb_bench_row *r = &rows[k];
        char why[256];
        snprintf(why, sizeof why, "%s", r->why);
        for (char *p = why; *p; ++p)
            if (*p == ',' || *p == '"' || *p == '\n') *p = ';';
        char settings[sizeof r->settings];
        snprintf(settings, sizeof settings, "%s", r->settings);
        for (char *p = settings; *p; ++p)
            if (*p == ',') *p = ';';
        fprintf(a.f, "%s,%s,%s,%s,%s", r->scenario, r->engine, verdict_name(r->verdict), why, settings);
        for (int c = 0; c < NCOLUMNS; ++c) {
            const double v = COLUMNS[c].get(r);
            if (isfinite(v)) fprintf(a.f, ",%.17g", v);
            else fprintf(a.f, ",");
        }
        fputc('\n', a.f);
    }
    return wb_atomic_commit(&a, err);
}

/* ---- derived figures ---------------------------------------------------------- */

/* Worst gait error of (engine, dt) over every scenario; NaN if any did
 * not walk; *cost = CPU time per simulated second over all of them. */
static double combo_error(const wb_bench_row *rows, int n, const char *engine, double dt, double *cost)
{
    double worst = 0, cpu = 0, sim = 0;
    int seen = 0;
    for (int k = 0; k < n; ++k) {
        const wb_bench_row *r = &rows[k];
        if (strcmp(r->engine, engine) || r->dt != dt || r->calibrated) continue;
        seen++;
        cpu += r->cpu_time;
        sim += r->sim_time;
        if (r->verdict != WB_WALKS || !isfinite(r->err_length) || !isfinite(r->err_period)) worst = NAN;
        else worst = fmax(worst, fmax(fabs(r->err_length), fabs(r->err_period)));
    }
    if (cost) *cost = sim > 0 ? cpu / sim : NAN;
    return seen ? worst : NAN;
}

int wb_bench_candidates(const wb_bench_row *rows, int n, wb_pick_candidate **out)
{
    *out = malloc(((size_t)n + 1) * sizeof **out);
    if (!*out) return -1;
    int m = 0;
    for (int k = 0; k < n; ++k) {
        const wb_bench_row *r = &rows[k];
        if (!strcmp(r->engine, "reference") || r->calibrated) continue;
        /* a mode built from its model file is its in-code twin's walker
         * (the conformance suite's "same as in code"): the twin stands */
        const wb_engine_ops *e = wb_engine_find(r->engine);
        if (e && e->from_file) continue;
        int seen = 0; /* the combination's first row */
        for (int i = 0; i < k && !seen; ++i)
            seen = !rows[i].calibrated && rows[i].dt == r->dt && !strcmp(rows[i].engine, r->engine);
        if (seen) continue;
        wb_pick_candidate *c = &(*out)[m++];
        memset(c, 0, sizeof *c);
        snprintf(c->engine, sizeof c->engine, "%s", r->engine);
        c->dt = r->dt;
        c->accuracy = combo_error(rows, n, r->engine, r->dt, &c->pool_cost);
        c->cost = c->cost_median = c->cost_lo = c->cost_hi = c->pool_cost;
        c->rtf_median = c->rtf_lo = c->rtf_hi = NAN;
    }
    return m;
}

static int walks_everywhere(const wb_bench_row *rows, int n, const char *engine, double dt)
{
    int seen = 0;
    for (int k = 0; k < n; ++k)
        if (!strcmp(rows[k].engine, engine) && rows[k].dt == dt) {
            seen++;
            if (rows[k].verdict != WB_WALKS) return 0;
        }
    return seen > 0;
}

/* ---- the observed order of convergence ------------------------------------------- */

static int qualifies(double dt, double err, double floor, int usable)
{
    return usable && dt > 0 && isfinite(err) && fabs(err) > 0 && !(fabs(err) <= floor);
}

wb_order_fit wb_bench_order(int n, const double *dt, const double *err, const double *floor,
                            const int *usable)
{
    wb_order_fit fit = {NAN, 0, NAN, NAN};
    int *ix = n > 0 ? malloc((size_t)n * sizeof *ix) : NULL;
    if (!ix) return fit;
    for (int i = 0; i < n; ++i) { /* the ladder by dt, ascending */
        int j = i;
        while (j > 0 && dt[ix[j - 1]] > dt[i]) {
            ix[j] = ix[j - 1];
            --j;
        }
        ix[j] = i;
    }
    int best = 0, best_len = 0;
    for (int a = 0; a < n;) {
        const int i = ix[a];
        if (!qualifies(dt[i], err[i], floor ? floor[i] : NAN, usable[i])) {
            ++a;
            continue;
        }
        int b = a + 1; /* [a, b): the run from a */
        while (b < n) {
            const int p = ix[b - 1], q = ix[b];
            if (!qualifies(dt[q], err[q], floor ? floor[q] : NAN, usable[q]) || !(dt[q] > dt[p])) break;
            const double slope = log(fabs(err[q]) / fabs(err[p])) / log(dt[q] / dt[p]);
            if (!(slope >= WB_ORDER_MIN_SLOPE)) break;
            ++b;
        }
        if (b - a > best_len) {
            best = a;
            best_len = b - a;
        }
        a = b;
    }
    fit.points = best_len;
    if (best_len > 0) {
        fit.dt_lo = dt[ix[best]];
        fit.dt_hi = dt[ix[best + best_len - 1]];
    }
    if (best_len >= WB_ORDER_MIN_POINTS) {
        double mx = 0, my = 0;
        for (int k = best; k < best + best_len; ++k) {
            mx += log(dt[ix[k]]);
            my += log(fabs(err[ix[k]]));
        }
        mx /= best_len;
        my /= best_len;
        double sxy = 0, sxx = 0;
        for (int k = best; k < best + best_len; ++k) {
            const double x = log(dt[ix[k]]) - mx;
            sxy += x * (log(fabs(err[ix[k]])) - my);
            sxx += x * x;
        }
        fit.order = sxy / sxx;
    }
    free(ix);
    return fit;
}

/* The measures whose order is fitted, in the per-engine summary. */
enum { ORDER_L, ORDER_T, NORDER };
static const char *const ORDER_KEY[NORDER] = {"step_length", "step_period"};

/* The order of engine's error in measure m on scenario, from its
 * uncalibrated fixed-step rows (the ladder, or --dt): a row is usable
 * when it walks the reference's gait, i.e. walks and is not periodic with
 * another period than a periodic reference; its floor is the run's own
 * cycle spread (an error smaller than the gait's step-to-step spread is
 * not measured).  An aperiodic run is the same gait measured less sharply,
 * not another one: at the engines' 1e-3 tolerance a heel strike's chatter
 * makes a run aperiodic (ode-forced on Table I at 1e-4 s: spread 1.1e-3,
 * its error 5.5e-3 on the first-order line of its neighbours), and the
 * floor is what says how sharply. */
static wb_order_fit engine_order(const wb_bench_row *rows, int n, const char *engine, const char *scenario,
                                 int m)
{
    const wb_bench_row *ref = NULL;
    for (int k = 0; k < n && !ref; ++k)
        if (!strcmp(rows[k].engine, "reference") && !strcmp(rows[k].scenario, scenario)) ref = &rows[k];
    wb_order_fit fit = {NAN, 0, NAN, NAN};
    if (!ref || ref->verdict != WB_WALKS || n <= 0) return fit;
    double *dt = malloc((size_t)n * 3 * sizeof *dt);
    int *usable = malloc((size_t)n * sizeof *usable);
    if (!dt || !usable) {
        free(dt);
        free(usable);
        return fit;
    }
    double *err = dt + n, *floor = dt + 2 * n;
    int np = 0;
    for (int k = 0; k < n; ++k) {
        const wb_bench_row *r = &rows[k];
        if (strcmp(r->engine, engine) || strcmp(r->scenario, scenario) || r->calibrated || !(r->dt > 0)) continue;
        dt[np] = r->dt;
        err[np] = m == ORDER_L ? r->err_length : r->err_period;
        floor[np] = r->cycle_spread;
        usable[np] = r->verdict == WB_WALKS && !(r->period && ref->period && r->period != ref->period);
        np++;
    }
    fit = wb_bench_order(np, dt, err, floor, usable);
    free(dt);
    free(usable);
    return fit;
}

typedef struct engine_summary {
    char engine[32];
    double default_dt, largest_walking, largest_1pct;
    double fidelity; /* mean over scenarios at the documented dt */
    wb_order_fit *order; /* [scenario * NORDER + measure] (owned; NULL for
                            an engine with no run at a fixed dt) */
} engine_summary;

static int summarize(const wb_bench_plan *plan, const wb_bench_row *rows, int n, engine_summary *out, int max)
{
    int ne = 0;
    for (int k = 0; k < n; ++k) {
        int e = 0;
        while (e < ne && strcmp(out[e].engine, rows[k].engine)) ++e;
        if (e == ne) {
            if (ne == max) continue;
            memset(&out[ne], 0, sizeof out[ne]);
            snprintf(out[ne].engine, sizeof out[ne].engine, "%s", rows[k].engine);
            out[ne].largest_walking = out[ne].largest_1pct = out[ne].fidelity = NAN;
            ne++;
        }
        engine_summary *s = &out[e];
        const wb_bench_row *r = &rows[k];
        if (r->default_dt) s->default_dt = r->dt;
        if (walks_everywhere(rows, n, r->engine, r->dt) && !(r->dt <= s->largest_walking))
            s->largest_walking = r->dt;
        if (combo_error(rows, n, r->engine, r->dt, NULL) <= 0.01 && !(r->dt <= s->largest_1pct))
            s->largest_1pct = r->dt;
    }
    for (int e = 0; e < ne; ++e) {
        double sum = 0;
        int m = 0;
        for (int k = 0; k < n; ++k)
            if (!strcmp(rows[k].engine, out[e].engine) && rows[k].default_dt && isfinite(rows[k].fidelity)) {
                sum += rows[k].fidelity;
                m++;
            }
        if (m) out[e].fidelity = sum / m;
        int fixed_step = 0; /* rows at a dt (the documented one may not be in --dt) */
        for (int k = 0; k < n && !fixed_step; ++k) fixed_step = !strcmp(rows[k].engine, out[e].engine) && rows[k].dt > 0;
        if (fixed_step && (out[e].order = malloc((size_t)plan->nscenarios * NORDER * sizeof *out[e].order)))
            for (int s = 0; s < plan->nscenarios; ++s)
                for (int q = 0; q < NORDER; ++q)
                    out[e].order[s * NORDER + q] = engine_order(rows, n, out[e].engine, plan->scenarios[s], q);
    }
    return ne;
}

static void free_summaries(engine_summary *es, int ne)
{
    for (int e = 0; e < ne; ++e) free(es[e].order);
}

/* A law fidelity as text: "4.9 % RMS", or for a native contact that is
 * the law to rounding (simbody-native's) "1.4e-15 RMS"; "–" if none. */
static void fidelity_text(char *buf, size_t len, double fidelity)
{
    if (!isfinite(fidelity)) snprintf(buf, len, "–");
    else if (fidelity < 1e-4) snprintf(buf, len, "%.1e RMS", fidelity);
    else snprintf(buf, len, "%.1f %% RMS", 100 * fidelity);
}

/* ---- JSON ----------------------------------------------------------------------- */

static cJSON *rows_json(const wb_bench_plan *plan, const wb_bench_row *rows, int n, const engine_summary *es,
                        int ne)
{
    cJSON *o = cJSON_CreateObject();
    cJSON *arr = cJSON_AddArrayToObject(o, "runs");
    for (int k = 0; k < n; ++k) {
        const wb_bench_row *r = &rows[k];
        cJSON *j = cJSON_CreateObject();
        cJSON_AddStringToObject(j, "scenario", r->scenario);
        cJSON_AddStringToObject(j, "engine", r->engine);
        cJSON_AddStringToObject(j, "verdict", verdict_name(r->verdict));
        cJSON_AddStringToObject(j, "why", r->why);
        cJSON_AddStringToObject(j, "settings", r->settings);
        for (int c = 0; c < NCOLUMNS; ++c) {
            const double v = COLUMNS[c].get(r);
            if (isfinite(v)) cJSON_AddNumberToObject(j, COLUMNS[c].name, v);
            else cJSON_AddNullToObject(j, COLUMNS[c].name);
        }
        cJSON_AddItemToArray(arr, j);
    }
    cJSON *eng = cJSON_AddArrayToObject(o, "engines");
    for (int e = 0; e < ne; ++e) {
        cJSON *j = cJSON_CreateObject();
        cJSON_AddStringToObject(j, "engine", es[e].engine);
        const double v[4] = {es[e].default_dt, es[e].largest_walking, es[e].largest_1pct, es[e].fidelity};
        const char *k[4] = {"default_dt_s", "largest_walking_dt_s", "largest_dt_within_1pct_s", "law_fidelity_rms"};
        for (int i = 0; i < 4; ++i) {
            if (isfinite(v[i])) cJSON_AddNumberToObject(j, k[i], v[i]);
            else cJSON_AddNullToObject(j, k[i]);
        }
        /* the observed order of convergence, per scenario and measure */
        cJSON *ord = es[e].order ? cJSON_AddArrayToObject(j, "observed_order") : NULL;
        for (int sc = 0; ord && sc < plan->nscenarios; ++sc) {
            cJSON *so = cJSON_CreateObject();
            cJSON_AddStringToObject(so, "scenario", plan->scenarios[sc]);
            for (int q = 0; q < NORDER; ++q) {
                const wb_order_fit *f = &es[e].order[sc * NORDER + q];
                cJSON *m = cJSON_AddObjectToObject(so, ORDER_KEY[q]);
                const double fv[3] = {f->order, f->dt_lo, f->dt_hi};
                const char *fk[3] = {"order", "dt_min_s", "dt_max_s"};
                for (int i = 0; i < 3; ++i) {
                    if (isfinite(fv[i])) cJSON_AddNumberToObject(m, fk[i], fv[i]);
                    else cJSON_AddNullToObject(m, fk[i]);
                }
                cJSON_AddNumberToObject(m, "points", f->points);
            }
            cJSON_AddItemToArray(ord, so);
        }
        cJSON_AddItemToArray(eng, j);
    }
    return o;
}

/* ---- the report, as Markdown and HTML (support/doc.h) ------------------------------- */

static void pct(char *buf, size_t n, double v)
{
    if (isfinite(v)) snprintf(buf, n, "%+.2f %%", 100 * v);
    else snprintf(buf, n, "–");
}

static void num(char *buf, size_t n, const char *fmt, double v)
{
    if (isfinite(v)) snprintf(buf, n, fmt, v);
    else snprintf(buf, n, "–");
}

/* The comparison table of one scenario (documented dt rows), the
 * reference on top. */
static void table(wb_doc *d, const wb_bench_row *rows, int n, const char *scenario)
{
    static const char *const head[] = {"engine", "dt [s]", "verdict", "gait", "step length [m]",
                                       "step period [s]", "speed [m/s]", "peak N [N]", "peak |f| [N]",
                                       "err L", "err T", "err N", "err f", "f TV / ref", "law fidelity",
                                       "RTF"};
    enum { NH = sizeof head / sizeof head[0] };
    wb_doc_table(d, NH, head);
    for (int pass = 0; pass < 2; ++pass) /* the reference on top */
        for (int k = 0; k < n; ++k) {
            const wb_bench_row *r = &rows[k];
            if (strcmp(r->scenario, scenario) || !r->default_dt) continue;
            if ((pass == 0) != (strcmp(r->engine, "reference") == 0)) continue;
            char c[NH][64];
            snprintf(c[0], 64, "%s", r->engine);
            if (r->dt > 0) snprintf(c[1], 64, "%g", r->dt);
            else snprintf(c[1], 64, "adaptive");
            if (r->verdict == WB_WALKS) snprintf(c[2], 64, "walks");
            else if (r->verdict == WB_NO_RESULT) snprintf(c[2], 64, "no result (above)");
            else snprintf(c[2], 64, "%s: %.40s", verdict_name(r->verdict), r->why);
            /* the class with its cycle spread (aperiodic: the smallest, at
             * the period it was measured at) */
            if (r->verdict == WB_NO_RESULT) snprintf(c[3], 64, "–");
            else if (r->period) snprintf(c[3], 64, "period-%d (%.1e)", r->period, r->cycle_spread);
            else if (isfinite(r->cycle_spread))
                snprintf(c[3], 64, "aperiodic (%.1e at %d)", r->cycle_spread, r->spread_period);
            else snprintf(c[3], 64, "aperiodic");
            num(c[4], 64, "%.6f", r->step_length);
            num(c[5], 64, "%.6f", r->step_period);
            num(c[6], 64, "%.6f", r->speed);
            num(c[7], 64, "%.2f", r->peak_normal);
            num(c[8], 64, "%.2f", r->peak_friction);
            pct(c[9], 64, r->err_length);
            pct(c[10], 64, r->err_period);
            pct(c[11], 64, r->err_normal);
            pct(c[12], 64, r->err_friction);
            num(c[13], 64, "%.2f", r->tv_ratio);
            fidelity_text(c[14], 64, r->fidelity);
            num(c[15], 64, "%.0f×", rtf(r));
            const char *cell[NH];
            for (int i = 0; i < NH; ++i) cell[i] = c[i];
            wb_doc_row(d, pass == 0 ? "ref" : NULL, cell);
        }
    wb_doc_table_end(d);
}

/* One measure's observed orders, one per scenario in the plan's order:
 * "1.02 [4] / – [2]" (the order, and the ladder points of its converged
 * part). */
static void order_cell(char *buf, size_t len, const wb_bench_plan *plan, const engine_summary *s, int q)
{
    size_t at = 0;
    buf[0] = '\0';
    if (!s->order) {
        snprintf(buf, len, "–");
        return;
    }
    for (int sc = 0; sc < plan->nscenarios && at < len; ++sc) {
        const wb_order_fit *f = &s->order[sc * NORDER + q];
        if (isfinite(f->order))
            at += (size_t)snprintf(buf + at, len - at, "%s%.2f [%d]", sc ? " / " : "", f->order, f->points);
        else at += (size_t)snprintf(buf + at, len - at, "%s– [%d]", sc ? " / " : "", f->points);
    }
}

static const wb_bench_row *documented(const wb_bench_row *rows, int n, const char *engine, const char *scenario);

/* The energy residual of engine's documented-dt runs, one per scenario in
 * the plan's order: "-1.2 % / +0.0021 %" (– where it has none). */
static void residual_cell(char *buf, size_t len, const wb_bench_plan *plan, const wb_bench_row *rows, int n,
                          const char *engine)
{
    size_t at = 0;
    buf[0] = '\0';
    for (int sc = 0; sc < plan->nscenarios && at < len; ++sc) {
        const wb_bench_row *r = documented(rows, n, engine, plan->scenarios[sc]);
        char v[32];
        if (r && isfinite(r->energy_residual)) snprintf(v, sizeof v, "%+.2g %%", 100 * r->energy_residual);
        else snprintf(v, sizeof v, "–");
        at += (size_t)snprintf(buf + at, len - at, "%s%s", sc ? " / " : "", v);
    }
}

/* Whether a run's energy residual dominates its error: the energy it made
 * or lost per step that no force accounts for, relative to the slope's
 * work, is at least its relative step-length error and of its sign, and
 * above the books' own precision, the reference's residual on the same
 * scenario (ref).  Why that measure: per step the slope's work
 * m g L sin(gamma) is what the contact dissipates, so a residual of e per
 * step is as if the slope gave (1 + e) times its work -- a steeper slope
 * (e > 0) or a shallower one, and the step grows with the slope (Table
 * I's 0.193 m at gamma = 0.02, Table II's 0.341 m at 0.11): an unaccounted
 * energy as large, relatively, as the step-length error and of its sign
 * can account for all of it.  A residual of the other sign cannot
 * (dart-rigid's -3.4 % beside a step 2.2 % long), and one within the
 * books' precision measures nothing (simbody-forced's 4e-6 beside an
 * error of 4e-6). */
static int residual_dominates(const wb_bench_row *r, const wb_bench_row *ref)
{
    return r && ref && r->verdict == WB_WALKS && isfinite(r->energy_residual) && isfinite(r->err_length) &&
           isfinite(ref->energy_residual) && fabs(r->energy_residual) >= fabs(r->err_length) &&
           r->energy_residual * r->err_length >= 0.0 && fabs(r->energy_residual) > fabs(ref->energy_residual);
}

/* The sentence for each engine whose residual dominates its error on some
 * scenario at its documented dt. */
static void residual_sentences(wb_doc *d, const wb_bench_plan *plan, const wb_bench_row *rows, int n,
                               const engine_summary *es, int ne)
{
    for (int e = 0; e < ne; ++e) {
        if (!strcmp(es[e].engine, "reference")) continue;
        char list[1024];
        size_t at = 0;
        list[0] = '\0';
        for (int sc = 0; sc < plan->nscenarios && at < sizeof list; ++sc) {
            const wb_bench_row *r = documented(rows, n, es[e].engine, plan->scenarios[sc]);
            if (!residual_dominates(r, documented(rows, n, "reference", plan->scenarios[sc]))) continue;
            char a[32], b[32];
            snprintf(a, sizeof a, "%+.2g %%", 100 * r->energy_residual);
            snprintf(b, sizeof b, "%+.2g %%", 100 * r->err_length);
            at += (size_t)snprintf(list + at, sizeof list - at, "%s%s (residual %s per step, step-length error %s)",
                                   at ? "; " : "", plan->scenarios[sc], a, b);
        }
        if (at)
            wb_doc_para(d, "**%s**'s energy residual dominates its error at its documented dt on %s: the "
                        "energy it makes (+) or loses (–) per step that no force accounts for is, relative to "
                        "the slope's work, at least its step-length error and of its sign (energy lost acts "
                        "as a shallower slope, which shortens the step), and above the books' precision, the "
                        "reference's residual: enough to account for all of it.",
                        es[e].engine, list);
    }
}

static void engines_table(wb_doc *d, const wb_bench_plan *plan, const engine_summary *es, int ne,
                          const wb_bench_row *rows, int n)
{
    static const char *const head[] = {"engine", "documented dt [s]", "largest dt that walks [s]",
                                       "largest dt within 1 % [s]", "observed order of L [points]",
                                       "observed order of T [points]", "law fidelity at the documented dt",
                                       "energy residual per step"};
    enum { NH = sizeof head / sizeof head[0] };
    char scen[1024];
    size_t at = 0;
    scen[0] = '\0';
    for (int s = 0; s < plan->nscenarios && at < sizeof scen; ++s)
        at += (size_t)snprintf(scen + at, sizeof scen - at, "%s%s", s ? " / " : "", plan->scenarios[s]);
    wb_doc_para(d, "Observed order: the slope of log |error| against log dt on the dt ladder, fitted by least "
                "squares over its converged part, one per scenario (%s): the longest run of consecutive "
                "ladder points where the run walks the reference's gait (not periodic with another period "
                "than a periodic reference), its |error| is above the run's own cycle spread (the gait's "
                "step-to-step scatter), and it falls from each dt to the next smaller one at a local "
                "slope of at least %g; in brackets the points of that run. Fewer than %d points: no order "
                "(–). A native contact that is not the paper's law converges to its own gait, not to the "
                "reference's: its error stops falling at that difference, which the fit leaves out.",
                scen, WB_ORDER_MIN_SLOPE, WB_ORDER_MIN_POINTS);
    wb_doc_para(d, "Energy residual: the energy books of the documented-dt run over its last gait cycle "
                "(docs/model.md §7), one per scenario (%s): the change of the walker's mechanical energy over "
                "a step less the work the contact forces the engine reports did, relative to the slope's "
                "work m g L sin γ, the largest of the cycle's steps with its sign (+: energy made, –: "
                "lost). The reference's measures the books' own precision at its tolerance; an engine's, "
                "the energy its integration makes or loses that no force accounts for.", scen);
    wb_doc_table(d, NH, head);
    for (int e = 0; e < ne; ++e) {
        char a[32], b[32], c[32], f[32], ol[256], ot[256], er[256];
        if (es[e].default_dt > 0) snprintf(a, sizeof a, "%g", es[e].default_dt);
        else snprintf(a, sizeof a, "adaptive");
        num(b, sizeof b, "%g", es[e].largest_walking);
        num(c, sizeof c, "%g", es[e].largest_1pct);
        if (es[e].default_dt <= 0) snprintf(b, sizeof b, "–"), snprintf(c, sizeof c, "–");
        order_cell(ol, sizeof ol, plan, &es[e], ORDER_L);
        order_cell(ot, sizeof ot, plan, &es[e], ORDER_T);
        fidelity_text(f, sizeof f, es[e].fidelity);
        residual_cell(er, sizeof er, plan, rows, n, es[e].engine);
        const char *cell[NH] = {es[e].engine, a, b, c, ol, ot, f, er};
        wb_doc_row(d, NULL, cell);
    }
    wb_doc_table_end(d);
}

/* What the default bench calls its accuracy figure. */
#define PICK_ACCURACY "worst error"

/* "st", "nd", "rd" or "th" after n. */
static const char *ordinal(int n)
{
    if (n % 100 >= 11 && n % 100 <= 13) return "th";
    return n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
}

/* The finalists of every target, re-timed, with the choice: one table. */
static void finalists_table(wb_doc *d, const wb_bench_pick *p)
{
    static const char *const head[] = {"target", "engine", "dt [s]", "worst error", "pool: CPU s / sim s",
                                       "re-timed: CPU s / sim s, lower quartile", "median", "its 90 % interval",
                                       "RTF, median", "its 90 % interval", "timings", "tied with the cheapest",
                                       "pick"};
    enum { NH = sizeof head / sizeof head[0] };
    wb_doc_table(d, NH, head);
    for (int t = 0; t < WB_PICK_NTARGETS; ++t)
        for (int i = 0; i < p->nfinal[t]; ++i) {
            const wb_pick_candidate *f = &p->final[t][i];
            const wb_pick_choice *ch = &p->choice[t];
            char c[NH][64];
            snprintf(c[0], 64, "%.0f %%", 100 * wb_pick_targets[t]);
            snprintf(c[1], 64, "%s", f->engine);
            if (f->dt > 0) snprintf(c[2], 64, "%g", f->dt);
            else snprintf(c[2], 64, "adaptive");
            snprintf(c[3], 64, "%.2f %%", 100 * f->accuracy);
            num(c[4], 64, "%.4f", f->pool_cost);
            num(c[5], 64, "%.4f", f->samples ? f->cost : NAN);
            num(c[6], 64, "%.4f", f->samples ? f->cost_median : NAN);
            if (f->samples) snprintf(c[7], 64, "%.4f–%.4f", f->cost_lo, f->cost_hi);
            else snprintf(c[7], 64, "–");
            num(c[8], 64, "%.0f×", f->rtf_median);
            if (f->samples) snprintf(c[9], 64, "%.0f–%.0f×", f->rtf_lo, f->rtf_hi);
            else snprintf(c[9], 64, "–");
            snprintf(c[10], 64, "%d of %d", f->samples, p->retime);
            snprintf(c[11], 64, "%s", i == ch->cheapest ? "(the cheapest)"
                                      : ch->cheapest >= 0 && wb_pick_tied(f, &p->final[t][ch->cheapest]) ? "yes"
                                                                                                         : "no");
            snprintf(c[12], 64, "%s", i == ch->chosen ? "**chosen**" : "");
            const char *cell[NH];
            for (int k = 0; k < NH; ++k) cell[k] = c[k];
            wb_doc_row(d, NULL, cell);
        }
    wb_doc_table_end(d);
}

static void recommendation(wb_doc *d, const wb_bench_row *rows, int n, const engine_summary *es, int ne,
                           const wb_bench_pick *p)
{
    for (int t = 0; t < WB_PICK_NTARGETS; ++t) {
        char what[1024];
        wb_pick_sentence(what, sizeof what, p->final[t], p->nfinal[t], &p->choice[t], PICK_ACCURACY);
        if (what[0])
            wb_doc_para(d, "For a %.0f %% accuracy target (step length and period, on every scenario), of the "
                        "engines: %s.", 100 * wb_pick_targets[t], what);
        else
            wb_doc_para(d, "For a %.0f %% accuracy target no 3-D engine and dt of this run qualifies.",
                        100 * wb_pick_targets[t]);
    }
    int any = 0;
    for (int t = 0; t < WB_PICK_NTARGETS; ++t) any |= p->nfinal[t] > 0;
    if (any) {
        if (p->retime > 0)
            wb_doc_para(d, "How: for each target the finalists are the %d cheapest that meet it by the bench's "
                        "own timing (two runs at a time, so only a rough ranking); each was timed again %d "
                        "times on every scenario, one run at a time (`--retime`). Cost is CPU seconds per "
                        "simulated second (the run's thread CPU time: free of the time a shared host takes the "
                        "core away, not of a neighbour slowing the core), compared by the lower quartile of the "
                        "timings (the %d%s quickest): such noise only ever slows a run, so a quick timing is the "
                        "run's own cost. Beside it the median with its %.0f %% interval (distribution-free: of %d "
                        "timings sorted, the %d%s to the %d%s) and the real-time factor of the same timings. A "
                        "finalist within %g times the cheapest's cost is tied with it within timing noise (on a "
                        "shared host a ratio of two costs moves that much with the host's state), and among the "
                        "tied the most accurate is chosen (then the cheaper).",
                        WB_PICK_FINALISTS, p->retime, wb_pick_quartile(p->retime), ordinal(wb_pick_quartile(p->retime)),
                        100 * WB_PICK_CONFIDENCE, p->retime, wb_pick_order_stat(p->retime),
                        ordinal(wb_pick_order_stat(p->retime)), p->retime + 1 - wb_pick_order_stat(p->retime),
                        ordinal(p->retime + 1 - wb_pick_order_stat(p->retime)), WB_PICK_TIE_RATIO);
        else
            wb_doc_para(d, "How: for each target the finalists are the %d cheapest that meet it by the bench's "
                        "own timing (two runs at a time), not timed again (`--retime 0`): the cheapest by "
                        "CPU seconds per simulated second, unless a finalist within %g times its cost is more "
                        "accurate; a re-run may choose another.",
                        WB_PICK_FINALISTS, WB_PICK_TIE_RATIO);
        finalists_table(d, p);
    }
    /* among the native contacts that walk every scenario at their dt */
    int best = -1;
    for (int e = 0; e < ne; ++e)
        if (isfinite(es[e].fidelity) && walks_everywhere(rows, n, es[e].engine, es[e].default_dt) &&
            (best < 0 || es[e].fidelity < es[best].fidelity))
            best = e;
    if (best >= 0) {
        char f[32];
        fidelity_text(f, sizeof f, es[best].fidelity);
        wb_doc_para(d, "The native contact closest to the paper's law, of those that walk every scenario at "
                    "their documented dt: **%s**, its normal force within "
                    "%s of the law at its own penetration and rate.",
                    es[best].engine, f);
    }
    wb_doc_para(d, "The reference core, which integrates the paper's own equations, is both exact and the "
                "fastest here, but it exists only for this walker; the recommendation is among the "
                "engines that build any robot.");
}

/* The engine's documented-dt row on scenario (not calibrated), or NULL. */
static const wb_bench_row *documented(const wb_bench_row *rows, int n, const char *engine, const char *scenario)
{
    for (int k = 0; k < n; ++k)
        if (!rows[k].calibrated && rows[k].default_dt && !strcmp(rows[k].engine, engine) &&
            !strcmp(rows[k].scenario, scenario))
            return &rows[k];
    return NULL;
}

static void verdict_cell(char *buf, size_t len, const wb_bench_row *r)
{
    if (!r) snprintf(buf, len, "–");
    else if (r->verdict == WB_WALKS) snprintf(buf, len, "walks");
    else snprintf(buf, len, "%s", verdict_name(r->verdict));
}

/* "Settings that reproduce the law": each calibration's run against the
 * same mode at its defaults (the static penetration's settings). */
static void calibrated_section(wb_doc *d, const wb_bench_plan *plan, const wb_bench_row *rows, int n)
{
    int nc = 0;
    for (int k = 0; k < n; ++k) nc += rows[k].calibrated;
    wb_doc_heading(d, 2, "Settings that reproduce the law");
    if (!nc) {
        wb_doc_para(d, "No calibration was given (`--calibrated FILE`, or the installed `calibrated/` "
                    "files): run `walkbench calibrate --engine E` for a native-fixed mode and pass its "
                    "calibrate.json.");
        return;
    }
    wb_doc_para(d, "A native-fixed mode is the engine's own contact with one spring and damper set once, "
                "as a user of a stock simulator (Gazebo's SDF, an MJCF, a Bullet or ODE program) sets it. "
                "*default*: the mode's static-penetration settings (the law linearized at the walker's "
                "weight); *calibrated*: the settings `walkbench calibrate` fitted to the reference at the "
                "engine's default dt (NLopt, the objective and its fit scenarios in each calibration's "
                "calibrate.md; the snippets to paste there too), run here on every scenario of this "
                "bench. Errors against the reference, as in the tables above: the last gait cycle's "
                "figures, where the calibration's objective averages the last 20 steps, which counts a "
                "heel-strike bounce (a step of almost no length) that the last cycle may not hold, so "
                "the two can differ by percents.");
    static const char *const head[] = {"scenario", "engine", "settings", "default: verdict", "err L", "err T",
                                       "err N", "err f", "calibrated: verdict", "err L", "err T", "err N",
                                       "err f"};
    enum { NH = sizeof head / sizeof head[0] };
    wb_doc_table(d, NH, head);
    for (int s = 0; s < plan->nscenarios; ++s)
        for (int k = 0; k < n; ++k) {
            const wb_bench_row *r = &rows[k];
            if (!r->calibrated || strcmp(r->scenario, plan->scenarios[s])) continue;
            const wb_bench_row *b = documented(rows, n, r->engine, r->scenario);
            char c[NH][200];
            snprintf(c[0], sizeof c[0], "%s", r->scenario);
            snprintf(c[1], sizeof c[1], "%s", r->engine);
            snprintf(c[2], sizeof c[2], "%s", r->settings);
            verdict_cell(c[3], sizeof c[3], b);
            pct(c[4], 64, b ? b->err_length : NAN);
            pct(c[5], 64, b ? b->err_period : NAN);
            pct(c[6], 64, b ? b->err_normal : NAN);
            pct(c[7], 64, b ? b->err_friction : NAN);
            verdict_cell(c[8], sizeof c[8], r);
            pct(c[9], 64, r->err_length);
            pct(c[10], 64, r->err_period);
            pct(c[11], 64, r->err_normal);
            pct(c[12], 64, r->err_friction);
            const char *cell[NH];
            for (int i = 0; i < NH; ++i) cell[i] = c[i];
            wb_doc_row(d, NULL, cell);
        }
    wb_doc_table_end(d);
}

/* " Scenario by scenario: S1 M1 (...), S2 M2 (...)." -- on each scenario the
 * calibrated mode with the smallest worst of the step-length and period
 * errors among those that walk it; "" when there is one scenario or none
 * walks.  A static buffer, valid until the next call. */
static const char *per_scenario_picks(const wb_bench_row *rows, int n, int nmain)
{
    static char out[1024];
    int at = snprintf(out, sizeof out, " Scenario by scenario, the closest calibrated mode:");
    int nscen = 0, npicked = 0;
    for (int k = nmain; k < n; ++k) {
        if (!rows[k].calibrated) continue;
        int seen = 0; /* the scenario's first calibrated row */
        for (int m = nmain; m < k && !seen; ++m)
            seen = rows[m].calibrated && !strcmp(rows[m].scenario, rows[k].scenario);
        if (seen) continue;
        ++nscen;
        const wb_bench_row *pick = NULL;
        double pick_err = INFINITY;
        for (int m = k; m < n; ++m) {
            const wb_bench_row *r = &rows[m];
            if (!r->calibrated || strcmp(r->scenario, rows[k].scenario) || r->verdict != WB_WALKS) continue;
            const double e = fmax(fabs(r->err_length), fabs(r->err_period));
            if (e < pick_err) {
                pick = r;
                pick_err = e;
            }
        }
        if (!pick || at >= (int)sizeof out) continue;
        at += snprintf(out + at, sizeof out - (size_t)at, "%s %s **%s** (worst L or T error %.2f %%, peak N %+.1f %%)",
                       npicked ? ";" : "", pick->scenario, pick->engine, 100 * pick_err,
                       100 * pick->err_normal);
        ++npicked;
    }
    if (nscen < 2 || !npicked || at >= (int)sizeof out - 1) return "";
    snprintf(out + at, sizeof out - (size_t)at, ".");
    return out;
}

/* The recommendation's line on fixed settings: the calibrated mode with the
 * smallest worst gait error that walks every scenario, beside the per-step
 * native modes' best at their documented dt. */
static void calibrated_recommendation(wb_doc *d, const wb_bench_row *rows, int n, int nmain)
{
    const char *best = NULL;
    double best_err = INFINITY, best_n = NAN;
    for (int k = nmain; k < n; ++k) {
        if (!rows[k].calibrated) continue;
        double worst = 0, worst_n = 0;
        for (int m = nmain; m < n; ++m) {
            const wb_bench_row *r = &rows[m];
            if (!r->calibrated || strcmp(r->engine, rows[k].engine)) continue;
            if (r->verdict != WB_WALKS || !isfinite(r->err_length) || !isfinite(r->err_period)) worst = NAN;
            else {
                worst = fmax(worst, fmax(fabs(r->err_length), fabs(r->err_period)));
                worst_n = fmax(worst_n, fabs(r->err_normal));
            }
        }
        if (worst < best_err) {
            best = rows[k].engine;
            best_err = worst;
            best_n = worst_n;
        }
    }
    if (!best) {
        int any = 0;
        for (int k = nmain; k < n; ++k) any |= rows[k].calibrated;
        if (any)
            wb_doc_para(d, "With fixed contact settings (what a stock simulator's user sets): no calibrated "
                        "native-fixed mode walks every scenario of this bench; the per-step native modes "
                        "remain the option.%s",
                        per_scenario_picks(rows, n, nmain));
        return;
    }
    wb_doc_para(d, "With fixed contact settings (what a stock simulator's user sets): the best calibrated "
                "mode is **%s**, worst step-length or period error %.2f %% on every scenario and peak N "
                "within %.1f %% (section \"Settings that reproduce the law\"); a per-step native mode "
                "or the implicit law above does better where the engine allows it.%s",
                best, 100 * best_err, 100 * best_n, per_scenario_picks(rows, n, nmain));
}

static double engine_tol(const wb_bench_plan *plan)
{
    return plan->period_tol > 0 ? plan->period_tol : WB_BENCH_PERIOD_TOL;
}

/* The reference's tolerances, as text ("1e-4", or one per scenario when
 * they differ). */
static const char *ref_tols(const wb_bench_plan *plan, const wb_bench_row *rows, int n)
{
    static char buf[256];
    buf[0] = '\0';
    double seen[16];
    int ns = 0;
    for (int k = 0; k < n; ++k) {
        if (strcmp(rows[k].engine, "reference") || !(rows[k].period_tol > 0)) continue;
        int dup = 0;
        for (int i = 0; i < ns; ++i) dup |= seen[i] == rows[k].period_tol;
        if (dup || ns == 16) continue;
        seen[ns++] = rows[k].period_tol;
        const size_t l = strlen(buf);
        snprintf(buf + l, sizeof buf - l, "%s%g", l ? ", " : "", rows[k].period_tol);
    }
    (void)plan;
    if (!buf[0]) snprintf(buf, sizeof buf, "–");
    return buf;
}

/* Scenario s's walker animated: the reference and each engine at its
 * documented dt, side by side, from the runs' kept trajectories. */
static void animation(wb_doc *d, const wb_bench_plan *plan, const wb_bench_row *rows, int n, int s)
{
    wb_anim_track *tracks = calloc((size_t)n, sizeof *tracks);
    if (!tracks) return;
    int nt = 0;
    for (int pass = 0; pass < 2; ++pass) /* the reference first */
        for (int k = 0; k < n; ++k) {
            const wb_bench_row *r = &rows[k];
            if (strcmp(r->scenario, plan->scenarios[s]) || !wb_bench_drawn(r)) continue;
            if ((pass == 0) != (strcmp(r->engine, "reference") == 0)) continue;
            wb_anim_track *t = &tracks[nt++];
            wb_anim_track_init(t, r->engine, 0);
            for (int i = 0; i < r->ntraj; ++i) {
                const double *v = r->traj + (size_t)i * WB_TRAJ_COLS;
                const double frame[WB_ANIM_COLS] = {v[WB_TRAJ_T],   v[WB_TRAJ_X0], v[WB_TRAJ_Y0], v[WB_TRAJ_TH1],
                                                    v[WB_TRAJ_TH2], v[WB_TRAJ_N1], v[WB_TRAJ_F1], v[WB_TRAJ_N2],
                                                    v[WB_TRAJ_F2]};
                wb_anim_track_add(t, frame);
            }
        }
    if (nt) {
        wb_text html = {0};
        wb_anim_html(&html, &plan->descs[s], tracks, nt, 0);
        char md[200];
        snprintf(md, sizeof md, "The walker animated, each engine at its documented dt beside the reference "
                                "over the last %g s of its run: in report.html.", WB_BENCH_TRAJ_SPAN);
        wb_doc_heading(d, 3, "The walker, animated");
        wb_doc_raw(d, md, html.s);
        free(html.s);
    }
    for (int i = 0; i < nt; ++i) wb_anim_track_free(&tracks[i]);
    free(tracks);
}

/* Every run without figures, and why: those the tool lost (a worker
 * killed, failed or timed out), then those whose engine could not be set
 * up; nothing when every run has its result. */
static void missing_section(wb_doc *d, const wb_bench_row *rows, int n)
{
    int lost = 0, errors = 0;
    for (int k = 0; k < n; ++k) {
        lost += rows[k].verdict == WB_NO_RESULT;
        errors += rows[k].verdict == WB_ERROR;
    }
    if (!lost && !errors) return;
    wb_doc_heading(d, 2, "Runs without a result");
    if (lost)
        wb_doc_para(d, "%d of %d runs have no result: walkbench lost them (a worker killed, failed or stopped "
                    "at the time limit, --unit-timeout), which says nothing of the engine. The same command "
                    "with `--resume` computes them; until then the tables and the recommendation are made "
                    "without them.", lost, n);
    if (errors)
        wb_doc_para(d, "%d of %d runs ended in an error: the engine could not be set up for the scenario.",
                    errors, n);
    static const char *const head[] = {"scenario", "engine", "dt [s]", "verdict", "why"};
    wb_doc_table(d, 5, head);
    for (int pass = 0; pass < 2; ++pass)
        for (int k = 0; k < n; ++k) {
            const wb_bench_row *r = &rows[k];
            if (r->verdict != (pass == 0 ? WB_NO_RESULT : WB_ERROR)) continue;
            char dt[32];
            if (r->dt > 0) snprintf(dt, sizeof dt, "%g", r->dt);
            else snprintf(dt, sizeof dt, "adaptive");
            const char *cell[5] = {r->scenario, r->engine, dt, verdict_name(r->verdict), r->why};
            wb_doc_row(d, NULL, cell);
        }
    wb_doc_table_end(d);
}

/* The model files `--export DIR` wrote, or how to have them. */
static void exports_section(wb_doc *d, const wb_bench_plan *plan)
{
    wb_doc_heading(d, 2, "Model files");
    if (!plan->exported) {
        wb_doc_para(d, "`walkbench bench --export DIR` writes each scenario's walker in each mode that has a "
                    "model file (MuJoCo's MJCF, URDF, SDF), with the settings of its rows here -- a native-fixed "
                    "mode's calibrated ones too -- ready to load in the engine's own loader; `walkbench export` "
                    "writes one (docs/export.md).");
        return;
    }
    wb_doc_para(d, "The walker of each scenario as model files, with the settings of the rows above, written into "
                "`%s` (`--export`): each loads in the library's own loader, and the modes built from them "
                "(`*-mjcf-*`, `*-urdf-*`, `*-sdf-*` in `walkbench engines`) reproduce their in-code twins' rows. "
                "What no file carries -- the stance/swing rule, and a forced mode's law -- is code beside the "
                "file (examples/mujoco_walk.c; docs/export.md).", plan->export_dir);
    static const char *const head[] = {"scenario", "engine", "settings", "format", "file"};
    wb_doc_table(d, 5, head);
    for (int k = 0; k < plan->exported->n; ++k) {
        const wb_bench_export *x = &plan->exported->file[k];
        const char *cells[5] = {x->scenario, x->engine, x->calibrated ? "calibrated" : "documented", x->format,
                                x->path};
        wb_doc_row(d, NULL, cells);
    }
    wb_doc_table_end(d);
}

int wb_bench_write(const wb_bench_plan *plan, wb_bench_row *rows, int nrows, const wb_bench_pick *pick,
                   wb_error *err)
{
    /* the calibrated runs come last (wb_bench_run): the engine tables,
     * plots and recommendation are the other rows' */
    const int nall = nrows;
    while (nrows > 0 && rows[nrows - 1].calibrated) nrows--;
    char path[4200];
    snprintf(path, sizeof path, "%s/results.csv", plan->out);
    if (write_csv(path, rows, nall, err) != WB_OK) return WB_ERR_IO;
    wb_bench_pick made;
    if (!pick) { /* from the rows as they are, not re-timed */
        if (wb_bench_pick_make(plan, rows, nrows, 0, &made, err) != WB_OK) return WB_ERR_NOMEM;
        pick = &made;
    }
    engine_summary es[32];
    const int ne = summarize(plan, rows, nrows, es, 32);
    cJSON *j = rows_json(plan, rows, nall, es, ne);
    cJSON *pj = cJSON_AddObjectToObject(j, "pick");
    cJSON_AddNumberToObject(pj, "retime", pick->retime);
    cJSON_AddNumberToObject(pj, "finalists_per_target", WB_PICK_FINALISTS);
    cJSON_AddStringToObject(pj, "accuracy", "worst relative error of step length and period over the scenarios");
    cJSON_AddStringToObject(pj, "cost", "CPU s per simulated s (thread CPU time): the lower quartile of the "
                                        "timings (wb_pick_quartile), with their median and its interval");
    cJSON_AddNumberToObject(pj, "interval_confidence", WB_PICK_CONFIDENCE);
    cJSON_AddNumberToObject(pj, "tie_ratio", WB_PICK_TIE_RATIO);
    cJSON_AddStringToObject(pj, "interval", "of the median, distribution-free: x(j) to x(k+1-j) of the k timings "
                                            "sorted (wb_pick_order_stat; k = 5: the least and the greatest)");
    cJSON *pt = cJSON_AddArrayToObject(pj, "targets");
    for (int t = 0; t < WB_PICK_NTARGETS; ++t)
        cJSON_AddItemToArray(pt, wb_pick_json(wb_pick_targets[t], pick->final[t], pick->nfinal[t], &pick->choice[t]));
    snprintf(path, sizeof path, "%s/results.json", plan->out);
    const int jrc = wb_write_json(path, j, err);
    cJSON_Delete(j);
    if (jrc != WB_OK) {
        free_summaries(es, ne);
        return WB_ERR_IO;
    }

    wb_doc d;
    wb_doc_begin(&d, "walkbench report",
                 "td,th{text-align:right}td:first-child{text-align:left}tr.ref{background:#f4f4d0}");
    wb_doc_heading(&d, 1, "walkbench: the engines against the reference");
    wb_doc_para(&d, "%d runs, %.1f simulated seconds each, every engine at its documented dt and on a "
                "ladder of dt around it. Errors are relative to the reference core on the same "
                "scenario; law fidelity is the RMS relative difference between a native contact's "
                "normal force and the paper's law at the engine's own penetration and rate; RTF is "
                "the real-time factor on one core.", nall, plan->time);
    wb_doc_para(&d, "Gaits: an engine's run is classified at a relative tolerance of %g, the reference at "
                "its scenario's own (%s); beside each class its cycle spread, the largest relative "
                "difference of step length or period between steps one period apart over the test's "
                "window (for an aperiodic run the smallest over periods 1-8, and that period). "
                "f TV / ref is the friction's total variation per step over the reference's: "
                "chatter inflates it.", engine_tol(plan), ref_tols(plan, rows, nrows));
    missing_section(&d, rows, nall);
    static const char *const caption[] = {
        "Leg angles over two strides (reference black, thick; leg 2 dashed)",
        "Phase portrait of leg 1 over two strides (reference black)",
        "Normal (solid) and friction (dashed) force of foot 1 over one step (reference black): the paper's Figs. 5-6",
        "Gait error against dt (dotted: 1 % and 5 %)", "Gait error against cost"};
    for (int s = 0; s < plan->nscenarios; ++s) {
        wb_doc_heading(&d, 2, "%s", plan->scenarios[s]);
        table(&d, rows, nrows, plan->scenarios[s]);
        animation(&d, plan, rows, nrows, s);
        char names[8][64];
        int nn = 0;
        if (wb_bench_plots(plan, rows, nrows, s, names, &nn, err) != WB_OK) {
            wb_doc_free(&d);
            free_summaries(es, ne);
            return WB_ERR_IO;
        }
        for (int p = 0; p < nn; ++p) wb_doc_figure(&d, plan->out, names[p], caption[p % 5]);
    }
    wb_doc_heading(&d, 2, "Per engine");
    engines_table(&d, plan, es, ne, rows, nrows);
    residual_sentences(&d, plan, rows, nrows, es, ne);
    calibrated_section(&d, plan, rows, nall);
    wb_doc_heading(&d, 2, "Recommendation");
    recommendation(&d, rows, nrows, es, ne, pick);
    calibrated_recommendation(&d, rows, nall, nrows);
    if (plan->nstability) wb_stability_section(&d, 2, plan->stability, plan->nstability, "from --stability");
    exports_section(&d, plan);
    free_summaries(es, ne);
    return wb_doc_write(&d, plan->out, "report", err);
}

/* ---- for the population bench (harness_internal.h) -------------------------------- */

int wb_bench_write_csv(const char *path, const wb_bench_row *rows, int n, wb_error *err)
{
    return write_csv(path, rows, n, err);
}

const char *wb_bench_verdict_name(wb_verdict v) { return verdict_name(v); }

int wb_bench_drawn(const wb_bench_row *r)
{
    const wb_engine_ops *e = wb_engine_find(r->engine);
    return r->default_dt && !(e && e->from_file);
}
