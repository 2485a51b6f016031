/* walkbench — the population bench: many walkers, one a unit (harness_internal.h).
 *
 * The walkers are drawn in every process alike (studies/population.h: the
 * same seed, the same walkers), so a unit needs only its index.  A unit
 * finds its walker's gait on the reference (wb_pop_gait) and, when the gait
 * is stable, runs every engine of the plan from the gait's fixed point --
 * the same state for all, the reference's own run included -- at its
 * documented dt (and on the ladder with plan->ladder), in the worker one
 * after another.  Its result is one file (the walker, then its rows) and
 * one journal entry; the report is population_report.c's.
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness_internal.h"
#include "engines.h"
#include "jpool.h"
#include "population.h"
#include "population_internal.h"
#include "walkbench/report.h"
#include "walkbench/scenario.h"

/* ---- the plan: walkers and the runs of each ---------------------------------- */

int wb_pop_runs(const wb_bench_plan *plan, wb_pop_run *runs)
{
    int n = 0;
    for (int e = 0; e < plan->nengines; ++e) {
        const wb_engine_ops *eng = plan->engines[e];
        const double dt0 = wb_engine_default_dt(eng);
        if (dt0 <= 0) {
            if (runs) runs[n] = (wb_pop_run){eng, 0.0, 1};
            n++;
        } else if (!plan->ladder) {
            if (runs) runs[n] = (wb_pop_run){eng, dt0, 1};
            n++;
        } else if (plan->dts) {
            for (int k = 0; k < plan->ndts; ++k, ++n)
                if (runs) runs[n] = (wb_pop_run){eng, plan->dts[k], plan->dts[k] == dt0};
        } else {
            for (int k = 0; k < WB_BENCH_NLADDER; ++k, ++n)
                if (runs) runs[n] = (wb_pop_run){eng, dt0 * wb_bench_ladder[k], wb_bench_ladder[k] == 1.0};
        }
    }
    return n;
}

int wb_pop_draw(const wb_bench_plan *plan, const wb_desc *bases, wb_pop_member *w, wb_error *err)
{
    const int n = plan->population;
    double *u = malloc((size_t)n * WB_POP_NDIMS * sizeof *u);
    if (!u) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    int rc = wb_pop_lhs(n, plan->seed, u, err);
    for (int i = 0; rc == WB_OK && i < n; ++i) {
        memset(&w[i], 0, sizeof w[i]);
        memcpy(w[i].u, u + (size_t)i * WB_POP_NDIMS, sizeof w[i].u);
        wb_error werr = {{0}};
        if (wb_pop_walker(bases, plan->nscenarios, w[i].u, &w[i].desc, w[i].values, &w[i].base, &werr) != WB_OK)
            rc = wb_fail(err, WB_ERR_INPUT, "walker %d of the population: %s", i + 1, werr.msg);
        snprintf(w[i].name, sizeof w[i].name, "walker %d", i + 1);
    }
    free(u);
    return rc;
}

/* ---- one walker, in a worker ------------------------------------------------ */

typedef struct pop_ctx {
    const wb_bench_plan *plan;   /* the bench's, its scenarios the walkers' names */
    const wb_desc *bases;
    int nbases;
    wb_pop_member *walkers;
    const wb_pop_run *runs;
    int nruns;
    wb_bench_row *rows;          /* walker k's: rows[k * nruns ...] */
} pop_ctx;

/* Walker k's gait, then its runs from the gait's fixed point. */
static void walker_work(const pop_ctx *c, int k, wb_pop_member *w, wb_bench_row *rows)
{
    const wb_engine_ops *ref = wb_engine_find("reference");
    wb_error err = {{0}};
    const int rc = wb_pop_gait(c->bases, c->nbases, &w->desc, ref, &w->fp, &w->gait, &err);
    if (rc != WB_OK) snprintf(w->fp.why, sizeof w->fp.why, "%.150s", err.msg);
    w->ran = rc == WB_OK && w->fp.converged && w->fp.stable;
    if (!w->ran) {
        if (rc == WB_OK && w->fp.converged)
            snprintf(w->fp.why, sizeof w->fp.why, "its gait is unstable (largest multiplier %.3g)", w->fp.max_mult);
        return;
    }
    wb_desc d = w->desc;
    d.init = wb_fp_initial_of(w->fp.s);
    for (int r = 0; r < c->nruns; ++r)
        wb_bench_run_row(c->plan, &d, k, c->runs[r].engine, c->runs[r].dt, c->runs[r].default_dt, &rows[r]);
    for (int r = 0; r < c->nruns; ++r) { /* the population keeps no trajectories */
        free(rows[r].traj);
        rows[r].traj = NULL;
        rows[r].ntraj = 0;
    }
}

/* The unit's file: the walker's gait, whether it ran, then its rows. */
typedef struct unit_file {
    wb_fixedpoint fp;
    wb_pop_gait_info gait;
    int ran;
} unit_file;

static int pop_work(void *user, int k, int from, const char *path)
{
    (void)from;
    const pop_ctx *c = user;
    wb_pop_member w = c->walkers[k];
    wb_bench_row *rows = calloc((size_t)c->nruns, sizeof *rows);
    if (!rows) return -1;
    walker_work(c, k, &w, rows);
    const unit_file u = {w.fp, w.gait, w.ran};
    wb_atomic a;
    wb_error err = {{0}};
    int rc = wb_atomic_open(&a, path, &err);
    if (rc == WB_OK) {
        fwrite(&u, sizeof u, 1, a.f);
        if (w.ran) fwrite(rows, sizeof *rows, (size_t)c->nruns, a.f);
        rc = wb_atomic_commit(&a, &err);
    }
    if (rc != WB_OK) fprintf(stderr, "walkbench bench: %s\n", err.msg);
    free(rows);
    return rc == WB_OK ? 0 : -1;
}

/* ---- the journal ------------------------------------------------------------- */

static cJSON *gait_json(const wb_pop_member *w)
{
    const wb_fixedpoint *fp = &w->fp;
    cJSON *g = cJSON_CreateObject();
    cJSON_AddNumberToObject(g, "converged", fp->converged);
    cJSON_AddNumberToObject(g, "stable", fp->stable);
    cJSON_AddNumberToObject(g, "period", fp->period);
    cJSON_AddNumberToObject(g, "iterations", fp->iterations);
    wb_json_put(g, "residual", fp->residual);
    wb_json_put_array(g, "s", fp->s, WB_FP_DIM);
    wb_json_put(g, "step_length", fp->step_length);
    wb_json_put(g, "step_period", fp->step_period);
    wb_json_put_array(g, "mult_re", fp->mult_re, WB_FP_DIM);
    wb_json_put_array(g, "mult_im", fp->mult_im, WB_FP_DIM);
    wb_json_put(g, "max_mult", fp->max_mult);
    cJSON_AddStringToObject(g, "why", fp->why);
    cJSON_AddNumberToObject(g, "stages", w->gait.stages);
    wb_json_put(g, "reached", w->gait.reached);
    cJSON_AddNumberToObject(g, "ran", w->ran);
    return g;
}

static int gait_read(const cJSON *g, wb_pop_member *w)
{
    if (!cJSON_IsObject(g)) return -1;
    wb_fixedpoint *fp = &w->fp;
    memset(fp, 0, sizeof *fp);
    fp->converged = wb_json_get_int(g, "converged", 0);
    fp->stable = wb_json_get_int(g, "stable", 0);
    fp->period = wb_json_get_int(g, "period", 0);
    fp->iterations = wb_json_get_int(g, "iterations", 0);
    fp->residual = wb_json_get(g, "residual");
    fp->step_length = wb_json_get(g, "step_length");
    fp->step_period = wb_json_get(g, "step_period");
    fp->max_mult = wb_json_get(g, "max_mult");
    wb_json_get_text(g, "why", fp->why, sizeof fp->why);
    w->gait.stages = wb_json_get_int(g, "stages", 0);
    w->gait.reached = wb_json_get(g, "reached");
    w->ran = wb_json_get_int(g, "ran", -1);
    if (wb_json_get_array(g, "s", fp->s, WB_FP_DIM) != WB_FP_DIM ||
        wb_json_get_array(g, "mult_re", fp->mult_re, WB_FP_DIM) != WB_FP_DIM ||
        wb_json_get_array(g, "mult_im", fp->mult_im, WB_FP_DIM) != WB_FP_DIM || w->ran < 0)
        return -1;
    return 0;
}

static cJSON *unit_entry(const pop_ctx *c, int k)
{
    const wb_pop_member *w = &c->walkers[k];
    cJSON *u = cJSON_CreateObject();
    cJSON_AddNumberToObject(u, "walker", k);
    wb_json_put_array(u, "values", w->values, WB_POP_NDIMS);
    cJSON_AddItemToObject(u, "gait", gait_json(w));
    cJSON *rows = cJSON_AddArrayToObject(u, "rows");
    for (int r = 0; w->ran && r < c->nruns; ++r)
        cJSON_AddItemToArray(rows, wb_bench_row_json(&c->rows[(size_t)k * c->nruns + r]));
    return u;
}

static cJSON *pop_collect(void *user, int k, const char *path)
{
    pop_ctx *c = user;
    char *file = NULL;
    size_t n = 0;
    if (wb_read_input(path, WB_OUTPUT_MAX, "a worker's result", &file, &n, NULL) != WB_OK) return NULL;
    wb_pop_member *w = &c->walkers[k];
    wb_bench_row *rows = &c->rows[(size_t)k * c->nruns];
    unit_file u;
    int ok = n >= sizeof u;
    if (ok) {
        memcpy(&u, file, sizeof u);
        ok = n == sizeof u + (u.ran ? sizeof *rows * (size_t)c->nruns : 0);
    }
    if (ok) {
        w->fp = u.fp;
        w->gait = u.gait;
        w->ran = u.ran;
        if (u.ran) memcpy(rows, file + sizeof u, sizeof *rows * (size_t)c->nruns);
        for (int r = 0; u.ran && r < c->nruns; ++r) rows[r].traj = NULL;
    }
    free(file);
    return ok ? unit_entry(c, k) : NULL;
}

static void pop_lost(void *user, int k, int part, const char *why)
{
    (void)part;
    pop_ctx *c = user;
    wb_pop_member *w = &c->walkers[k];
    w->lost = 1;
    w->ran = 0;
    snprintf(w->fp.why, sizeof w->fp.why, "%.150s", why);
}

static void pop_name(void *user, int k, int part, char *buf, size_t n)
{
    (void)part;
    const pop_ctx *c = user;
    snprintf(buf, n, "%s", c->walkers[k].name);
}

static int pop_locate(void *user, const cJSON *u, int *part)
{
    (void)user;
    *part = 0;
    return wb_json_get_int(u, "walker", -1);
}

/* A journaled walker: walker k's, drawn the same, with this plan's runs. */
static int pop_restore(void *user, int k, int part, const cJSON *u)
{
    (void)part;
    pop_ctx *c = user;
    wb_pop_member w = c->walkers[k];
    double values[WB_POP_NDIMS];
    if (wb_json_get_array(u, "values", values, WB_POP_NDIMS) != WB_POP_NDIMS ||
        memcmp(values, w.values, sizeof values) != 0 || gait_read(cJSON_GetObjectItem(u, "gait"), &w) != 0)
        return -1;
    const cJSON *rows = cJSON_GetObjectItem(u, "rows");
    if (cJSON_GetArraySize(rows) != (w.ran ? c->nruns : 0)) return -1;
    wb_bench_row *out = &c->rows[(size_t)k * c->nruns];
    for (int r = 0; w.ran && r < c->nruns; ++r) {
        wb_bench_row row;
        if (wb_bench_row_read(cJSON_GetArrayItem(rows, r), &row) != 0 || strcmp(row.engine, c->runs[r].engine->name) ||
            row.dt != c->runs[r].dt || strcmp(row.scenario, w.name)) {
            free(row.traj);
            for (int q = 0; q < r; ++q) free(out[q].traj);
            return -1;
        }
        out[r] = row;
    }
    c->walkers[k] = w;
    return 0;
}

/* The plan as the journal records it: the bases with the engines'
 * parameters on them, the draw, the time, every walker's runs. */
static cJSON *plan_json(const wb_bench_plan *plan, const wb_desc *bases, const wb_pop_run *runs, int nruns)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "command", "bench --population");
    cJSON *sc = cJSON_AddArrayToObject(o, "bases");
    for (int s = 0; s < plan->nscenarios; ++s) {
        cJSON *x = wb_journal_scenario(&bases[s]);
        cJSON_AddStringToObject(x, "path", plan->scenarios[s]);
        cJSON *eng = cJSON_AddArrayToObject(x, "engines");
        for (int e = 0; e < plan->nengines; ++e)
            cJSON_AddItemToArray(eng, wb_journal_engine(plan->engines[e], &bases[s]));
        cJSON_AddItemToArray(sc, x);
    }
    cJSON_AddNumberToObject(o, "population", plan->population);
    cJSON_AddNumberToObject(o, "seed", (double)plan->seed);
    wb_json_put(o, "time", plan->time);
    cJSON *rr = cJSON_AddArrayToObject(o, "runs");
    for (int r = 0; r < nruns; ++r) {
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "engine", runs[r].engine->name);
        wb_json_put(x, "dt", runs[r].dt);
        cJSON_AddItemToArray(rr, x);
    }
    return o;
}

/* ---- the bench ----------------------------------------------------------------- */

int wb_population_run(const wb_bench_plan *plan, wb_error *err)
{
    const int n = plan->population, nruns = wb_pop_runs(plan, NULL);
    wb_desc *bases = calloc((size_t)plan->nscenarios, sizeof *bases);
    wb_pop_member *walkers = calloc((size_t)n, sizeof *walkers);
    wb_pop_run *runs = calloc((size_t)nruns, sizeof *runs);
    wb_bench_row *rows = calloc((size_t)n * nruns, sizeof *rows);
    const char **names = calloc((size_t)n, sizeof *names);
    int rc = bases && walkers && runs && rows && names ? WB_OK : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    for (int s = 0; rc == WB_OK && s < plan->nscenarios; ++s)
        if (plan->descs) bases[s] = plan->descs[s];
        else rc = wb_scenario_load(plan->scenarios[s], NULL, 0, &bases[s], err);
    if (rc == WB_OK) rc = wb_pop_draw(plan, bases, walkers, err);
    const char *out = plan->rank == 0 ? plan->out : NULL;
    if (rc == WB_OK && out && wb_mkdirs(out, err) != WB_OK) rc = WB_ERR_IO;
    if (rc == WB_OK) {
        wb_pop_runs(plan, runs);
        for (int i = 0; i < n; ++i) names[i] = walkers[i].name;
        /* a run's row names its walker: the plan's scenarios are the walkers */
        wb_bench_plan wplan = *plan;
        wplan.scenarios = names;
        wplan.nscenarios = n;
        wplan.descs = NULL;
        pop_ctx ctx = {&wplan, bases, plan->nscenarios, walkers, runs, nruns, rows};
        const wb_jpool_spec spec = {.units = n, .work = pop_work, .collect = pop_collect, .lost = pop_lost,
                                    .name = pop_name, .locate = pop_locate, .restore = pop_restore,
                                    .user = &ctx, .workers = plan->jobs, .timeout = plan->unit_timeout,
                                    .tmpdir_parent = out ? out : "/tmp", .progress = plan->progress,
                                    .what = "walkers", .line_is = "a walker of this population",
                                    .rank = plan->rank, .ranks = plan->ranks > 0 ? plan->ranks : 1};
        wb_jpool jp = {0};
        wb_jpool_open(&jp, out, out ? plan_json(plan, bases, runs, nruns) : NULL, plan->resume, err);
        rc = wb_jpool_run(&jp, &spec, err);
        wb_jpool_close(&jp);
        wb_error lost = {{0}};
        if (rc == WB_ERR_LOST) {
            lost = *err;
            rc = WB_OK;
        }
        if (rc == WB_OK && plan->rank == 0) {
            for (int i = 0; i < n; ++i)
                if (walkers[i].ran) wb_bench_compare(&rows[(size_t)i * nruns], nruns);
            const wb_pop_result res = {.plan = plan, .bases = bases, .walkers = walkers, .n = n,
                                       .runs = runs, .nruns = nruns, .rows = rows};
            rc = wb_pop_write(&res, err);
        }
        if (rc == WB_OK && lost.msg[0]) rc = wb_fail(err, WB_ERR_LOST, "%s", lost.msg);
    }
    for (size_t k = 0; rows && k < (size_t)n * nruns; ++k) free(rows[k].traj);
    free(rows);
    free(runs);
    free(walkers);
    free(bases);
    free(names);
    return rc;
}
