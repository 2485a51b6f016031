/* walkbench — the benchmark harness: jobs, workers, comparison (harness.h).
 *
 * Each run goes to its own worker process (pool.h): a run that crashes an
 * engine costs its row and nothing else, and the runs are independent, so
 * the numbers are the same whatever --jobs is (timings aside).
 */
#include "harness.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "pool.h"
#include "walkbench/law.h"
#include "walkbench/report.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

const double wb_bench_ladder[WB_BENCH_NLADDER] = {0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0};

/* ---- one run, in a worker ------------------------------------------------- */

typedef struct job {
    int scenario;
    const wb_engine_ops *engine;
    double dt;
    int default_dt;
} job;

typedef struct observer {
    const wb_desc *d;
    int native;
    double t_keep; /* keep trajectory samples from here on */
    double sum_sq;
    int n;
    double *traj;
    int ntraj, cap;
    double strike_t[WB_BENCH_MAX_STRIKES];
    int strike_leg[WB_BENCH_MAX_STRIKES];
    int nstrikes;
} observer;

static void observe(void *user, const wb_sample *s)
{
    observer *o = user;
    if (o->native)
        for (int i = 0; i < 2; ++i) {
            /* the contact phases: a stance foot where the law, at the
             * engine's own penetration and rate, carries more than 1 N (a
             * swing foot passes through the ground without force) */
            const double law = wb_law_normal(&o->d->contact, s->foot[i].delta, s->foot[i].delta_dot, NULL, NULL);
            if (s->role[i] != WB_STANCE || !(law > 1.0)) continue;
            o->sum_sq += (s->foot[i].N - law) * (s->foot[i].N - law) / (law * law);
            o->n++;
        }
    if (s->event == WB_EV_HEEL_STRIKE) {
        if (o->nstrikes == WB_BENCH_MAX_STRIKES) {
            memmove(o->strike_t, o->strike_t + 1, (WB_BENCH_MAX_STRIKES - 1) * sizeof o->strike_t[0]);
            memmove(o->strike_leg, o->strike_leg + 1, (WB_BENCH_MAX_STRIKES - 1) * sizeof o->strike_leg[0]);
            o->nstrikes--;
        }
        o->strike_t[o->nstrikes] = s->t;
        o->strike_leg[o->nstrikes++] = s->event_leg;
    }
    if (s->t < o->t_keep || s->event != WB_EV_NONE) return;
    if (o->ntraj == o->cap) {
        o->cap = o->cap ? 2 * o->cap : 4096;
        double *p = realloc(o->traj, (size_t)o->cap * WB_TRAJ_COLS * sizeof *p);
        if (!p) return;
        o->traj = p;
    }
    double *r = o->traj + (size_t)o->ntraj++ * WB_TRAJ_COLS;
    r[WB_TRAJ_T] = s->t;
    r[WB_TRAJ_TH1] = s->q[2];
    r[WB_TRAJ_TH2] = s->q[3];
    r[WB_TRAJ_W1] = s->qd[2];
    r[WB_TRAJ_W2] = s->qd[3];
    r[WB_TRAJ_N1] = s->foot[0].N;
    r[WB_TRAJ_F1] = s->foot[0].f;
    r[WB_TRAJ_N2] = s->foot[1].N;
    r[WB_TRAJ_F2] = s->foot[1].f;
    r[WB_TRAJ_X0] = s->q[0];
    r[WB_TRAJ_Y0] = s->q[1];
}

static void run_job(const wb_bench_plan *plan, const wb_desc *d, const job *j, wb_bench_row *row)
{
    memset(row, 0, sizeof *row);
    snprintf(row->scenario, sizeof row->scenario, "%s", plan->scenarios[j->scenario]);
    snprintf(row->engine, sizeof row->engine, "%s", j->engine->name);
    row->dt = j->dt;
    row->default_dt = j->default_dt;
    row->fidelity = NAN;
    row->fall_time = NAN;
    observer o;
    memset(&o, 0, sizeof o);
    o.d = d;
    o.native = (j->engine->flags & WB_ENGINE_NATIVE_FORCE) != 0;
    o.t_keep = plan->time - WB_BENCH_TRAJ_SPAN;
    wb_run_opts ro = wb_run_opts_default();
    ro.time = plan->time;
    ro.on_sample = observe;
    ro.user = &o;
    wb_result r;
    wb_error err = {{0}};
    wb_desc dj = *d; /* this run's time step, as an engine setting */
    if ((j->dt > 0 && wb_desc_set_param(&dj, j->engine->name, "dt", j->dt, "--dt", &err) != WB_OK) ||
        wb_run(&dj, j->engine, &ro, &r, &err) != WB_OK) {
        row->verdict = WB_ERROR;
        snprintf(row->why, sizeof row->why, "%.250s", err.msg);
        free(o.traj);
        return;
    }
    const wb_gait_summary *s = &r.summary;
    row->verdict = r.diverged ? WB_DIVERGED : r.fell ? WB_FELL : WB_WALKS;
    if (r.diverged) snprintf(row->why, sizeof row->why, "%.250s", r.diverge_reason);
    else if (r.fell) snprintf(row->why, sizeof row->why, "%s", r.fall_reason);
    row->fall_time = r.fall_time;
    row->strikes = r.strikes;
    row->period = s->period;
    row->step_length = s->step_length;
    row->step_period = s->step_period;
    row->speed = s->speed;
    row->peak_normal = s->peak_normal;
    row->peak_friction = s->peak_friction;
    row->double_support = s->double_support;
    row->slipped = s->slipped;
    row->sim_time = r.sim_time;
    row->wall_time = r.wall_time;
    row->cpu_time = r.cpu_time;
    if (o.native && o.n > 0) row->fidelity = sqrt(o.sum_sq / o.n);
    row->fidelity_samples = o.n;
    row->nstrikes = o.nstrikes;
    memcpy(row->strike_t, o.strike_t, sizeof o.strike_t);
    memcpy(row->strike_leg, o.strike_leg, sizeof o.strike_leg);
    row->ntraj = j->default_dt ? o.ntraj : 0; /* the plots show documented dts */
    row->traj = row->ntraj ? o.traj : NULL;
    if (!row->traj) free(o.traj);
    wb_result_free(&r);
}

/* A worker's row travels through a file: the struct, then its trajectory. */
static int save_row(const char *path, const wb_bench_row *row)
{
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    int ok = fwrite(row, sizeof *row, 1, f) == 1;
    if (ok && row->ntraj)
        ok = fwrite(row->traj, sizeof(double) * WB_TRAJ_COLS, (size_t)row->ntraj, f) == (size_t)row->ntraj;
    ok &= fclose(f) == 0;
    return ok ? 0 : -1;
}

static int load_row(const char *path, wb_bench_row *row)
{
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    int ok = fread(row, sizeof *row, 1, f) == 1;
    row->traj = NULL;
    if (ok && row->ntraj > 0) {
        row->traj = malloc(sizeof(double) * WB_TRAJ_COLS * (size_t)row->ntraj);
        ok = row->traj && fread(row->traj, sizeof(double) * WB_TRAJ_COLS, (size_t)row->ntraj, f) == (size_t)row->ntraj;
    }
    if (!ok) row->ntraj = 0;
    fclose(f);
    return ok ? 0 : -1;
}

/* ---- comparison ------------------------------------------------------------ */

static double rel_err(double x, double ref)
{
    return (isfinite(x) && isfinite(ref) && ref != 0.0) ? (x - ref) / ref : NAN;
}

static void compare(wb_bench_row *rows, int n)
{
    for (int k = 0; k < n; ++k) {
        const wb_bench_row *ref = NULL;
        for (int m = 0; m < n && !ref; ++m)
            if (!strcmp(rows[m].engine, "reference") && !strcmp(rows[m].scenario, rows[k].scenario)) ref = &rows[m];
        wb_bench_row *r = &rows[k];
        r->err_length = r->err_period = r->err_speed = r->err_normal = r->err_friction = NAN;
        if (!ref || ref->verdict != WB_WALKS || r->verdict != WB_WALKS) continue;
        r->err_length = rel_err(r->step_length, ref->step_length);
        r->err_period = rel_err(r->step_period, ref->step_period);
        r->err_speed = rel_err(r->speed, ref->speed);
        r->err_normal = rel_err(r->peak_normal, ref->peak_normal);
        r->err_friction = rel_err(r->peak_friction, ref->peak_friction);
    }
}

/* ---- the pool ------------------------------------------------------------------- */

typedef struct bench_ctx {
    const wb_bench_plan *plan;
    const wb_desc *desc;
    const job *jobs;
    wb_bench_row *rows;
} bench_ctx;

static int bench_work(void *user, int k, const char *path)
{
    const bench_ctx *c = user;
    wb_bench_row row;
    run_job(c->plan, &c->desc[c->jobs[k].scenario], &c->jobs[k], &row);
    return save_row(path, &row);
}

static void bench_collect(void *user, int k, const char *path, int ok, int sig)
{
    bench_ctx *c = user;
    const job *j = &c->jobs[k];
    wb_bench_row *row = &c->rows[k];
    if (ok && load_row(path, row) == 0) return;
    /* the engine took its worker down: that is this run's verdict */
    memset(row, 0, sizeof *row);
    snprintf(row->scenario, sizeof row->scenario, "%s", c->plan->scenarios[j->scenario]);
    snprintf(row->engine, sizeof row->engine, "%s", j->engine->name);
    row->dt = j->dt;
    row->default_dt = j->default_dt;
    row->verdict = WB_ERROR;
    row->fidelity = row->fall_time = NAN;
    if (sig)
        snprintf(row->why, sizeof row->why, "the run crashed (signal %d)", sig);
    else
        snprintf(row->why, sizeof row->why, "the run's worker failed");
}

int wb_bench_run(const wb_bench_plan *plan, wb_error *err)
{
    /* every scenario loads, and the output directory exists, before any run */
    wb_desc *desc = calloc((size_t)plan->nscenarios, sizeof *desc);
    if (!desc) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    for (int s = 0; s < plan->nscenarios; ++s)
        if (plan->descs)
            desc[s] = plan->descs[s];
        else if (wb_scenario_load(plan->scenarios[s], NULL, 0, &desc[s], err) != WB_OK) {
            free(desc);
            return WB_ERR_INPUT;
        }
    if (wb_mkdirs(plan->out, err) != WB_OK) {
        free(desc);
        return WB_ERR_IO;
    }
    /* the jobs: each engine at its documented dt and the ladder (or --dt) */
    int cap = plan->nscenarios * plan->nengines * (WB_BENCH_NLADDER + plan->ndts + 1), njobs = 0;
    job *jobs = calloc((size_t)cap, sizeof *jobs);
    for (int s = 0; s < plan->nscenarios; ++s)
        for (int e = 0; e < plan->nengines; ++e) {
            const wb_engine_ops *eng = plan->engines[e];
            const double dt0 = wb_engine_default_dt(eng);
            if (dt0 <= 0) {
                jobs[njobs++] = (job){s, eng, 0.0, 1};
                continue;
            }
            if (plan->dts) {
                for (int k = 0; k < plan->ndts; ++k)
                    jobs[njobs++] = (job){s, eng, plan->dts[k], plan->dts[k] == dt0};
            } else {
                for (int k = 0; k < WB_BENCH_NLADDER; ++k)
                    jobs[njobs++] = (job){s, eng, dt0 * wb_bench_ladder[k], wb_bench_ladder[k] == 1.0};
            }
        }
    wb_bench_row *rows = calloc((size_t)njobs, sizeof *rows);
    bench_ctx ctx = {plan, desc, jobs, rows};
    int rc = wb_pool_run(njobs, plan->jobs, plan->out, plan->progress, "runs", bench_work, bench_collect,
                         &ctx, err);
    if (rc != WB_OK) {
        free(rows);
        free(jobs);
        free(desc);
        return rc;
    }
    compare(rows, njobs);
    wb_bench_plan as_run = *plan;
    as_run.descs = desc;
    rc = wb_bench_write(&as_run, rows, njobs, err);
    for (int k = 0; k < njobs; ++k) free(rows[k].traj);
    free(rows);
    free(jobs);
    free(desc);
    return rc;
}
