/* walkbench — the benchmark harness: jobs, workers, comparison (harness.h).
 *
 * Each run goes to its own worker process (the journaled pool, jpool.h): a
 * run that crashes an engine costs its row and nothing else, and the runs
 * are independent, so the numbers are the same whatever --jobs is
 * (timings aside), and whether the bench was stopped and resumed.
 */
#include "harness_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <stddef.h>

#include "engines.h"
#include "jpool.h"
#include "walkbench/reference.h"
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
    int calib; /* 1 + the calibration it runs (plan->calibrations), 0: none */
} job;

typedef struct observer {
    int native;
    double t_keep; /* keep trajectory samples from here on */
    wb_fidelity fid; /* native modes: the law fidelity */
    double *traj;
    int ntraj, cap;
    double strike_t[WB_BENCH_MAX_STRIKES];
    int strike_leg[WB_BENCH_MAX_STRIKES];
    int nstrikes;
} observer;

static void observe(void *user, const wb_sample *s)
{
    observer *o = user;
    if (o->native) wb_fidelity_sample(&o->fid, s);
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

/* The decimals each trajectory column is kept to (harness.h), WB_TRAJ_T
 * .. WB_TRAJ_Y0: anim.h's for t, the angles, the forces and x0, y0; the
 * rates as the angles. */
static const int TRAJ_DECIMALS[WB_TRAJ_COLS] = {6, 5, 5, 5, 5, 3, 3, 3, 3, 5, 5};

static void as_reported(double *traj, int n)
{
    double scale[WB_TRAJ_COLS];
    for (int c = 0; c < WB_TRAJ_COLS; ++c) scale[c] = pow(10.0, TRAJ_DECIMALS[c]);
    for (size_t i = 0; i < (size_t)n * WB_TRAJ_COLS; ++i) {
        const double s = scale[i % WB_TRAJ_COLS], v = round(traj[i] * s) / s;
        if (isfinite(v)) traj[i] = v; /* too large to scale: kept as it is */
    }
}

/* The engine's settings in d other than dt, as "kp = 5.2e+04, kd = 192",
 * and the file they came from. */
static void settings_text(const wb_desc *d, const wb_engine_ops *e, const char *path, char *buf, size_t len)
{
    size_t at = 0;
    buf[0] = '\0';
    for (int i = 0; i < d->nsettings && at < len; ++i) {
        const wb_setting *st = &d->settings[i];
        if (strcmp(st->engine, e->name) || !strcmp(st->key, "dt")) continue;
        at += (size_t)snprintf(buf + at, len - at, "%s%s = %s", at ? ", " : "", st->key, st->value);
    }
    const char *base = strrchr(path, '/');
    if (at < len) snprintf(buf + at, len - at, " (%s)", base ? base + 1 : path);
}

/* Job j's row before its run: which run it is, no figures yet. */
static void row_begin(const wb_bench_plan *plan, const job *j, wb_bench_row *row)
{
    memset(row, 0, sizeof *row);
    snprintf(row->scenario, sizeof row->scenario, "%s", plan->scenarios[j->scenario]);
    snprintf(row->engine, sizeof row->engine, "%s", j->engine->name);
    row->dt = j->dt;
    row->default_dt = j->default_dt;
    row->calibrated = j->calib > 0;
    row->fidelity = row->fall_time = NAN;
    row->cycle_spread = row->friction_tv = row->tv_ratio = NAN;
    row->energy_residual = row->work_normal = row->work_friction = NAN;
}

int wb_bench_run_at(const wb_desc *d, const wb_engine_ops *engine, double dt, const wb_run_opts *ro,
                    wb_result *r, wb_error *err)
{
    wb_desc dj = *d; /* this run's time step, as an engine setting */
    if (dt > 0 && wb_desc_set_param(&dj, engine->name, "dt", dt, "--dt", err) != WB_OK) return WB_ERR_INPUT;
    return wb_run(&dj, engine, ro, r, err);
}

static void run_job(const wb_bench_plan *plan, const wb_desc *d, const job *j, wb_bench_row *row)
{
    row_begin(plan, j, row);
    if (j->calib) settings_text(d, j->engine, plan->calibrations[j->calib - 1], row->settings, sizeof row->settings);
    observer o;
    memset(&o, 0, sizeof o);
    o.fid.law = &d->contact;
    o.native = (j->engine->flags & WB_ENGINE_NATIVE_FORCE) != 0;
    o.t_keep = plan->time - WB_BENCH_TRAJ_SPAN;
    wb_run_opts ro = wb_run_opts_default();
    ro.time = plan->time;
    ro.on_sample = observe;
    ro.user = &o;
    wb_result r;
    wb_error err = {{0}};
    if (wb_bench_run_at(d, j->engine, j->dt, &ro, &r, &err) != WB_OK) {
        row->verdict = WB_ERROR;
        snprintf(row->why, sizeof row->why, "%.250s", err.msg);
        free(o.traj);
        return;
    }
    /* an engine's gait is classified at the bench's tolerance, the
     * reference's at its own */
    row->period_tol = d->run.period_tol;
    if (j->engine->mode != WB_MODE_REFERENCE) {
        row->period_tol = plan->period_tol > 0 ? plan->period_tol : WB_BENCH_PERIOD_TOL;
        r.summary = wb_gait_summarize(&r.gait, row->period_tol);
    }
    const wb_gait_summary *s = &r.summary;
    row->cycle_spread = s->cycle_spread;
    row->spread_period = s->spread_period;
    row->friction_tv = s->friction_tv;
    row->energy_residual = s->energy_residual;
    row->work_normal = s->work_normal;
    row->work_friction = s->work_friction;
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
    if (o.native && o.fid.n > 0) row->fidelity = wb_fidelity_rms(&o.fid);
    row->fidelity_samples = o.fid.n;
    row->nstrikes = o.nstrikes;
    memcpy(row->strike_t, o.strike_t, sizeof o.strike_t);
    memcpy(row->strike_leg, o.strike_leg, sizeof o.strike_leg);
    /* the plots and the animation show documented dts, and not a mode
     * built from its model file (wb_bench_drawn) */
    row->ntraj = j->default_dt && !j->engine->from_file ? o.ntraj : 0;
    row->traj = row->ntraj ? o.traj : NULL;
    if (!row->traj) free(o.traj);
    else as_reported(row->traj, row->ntraj);
    wb_result_free(&r);
}

/* A worker's row travels through a file: the struct, then its trajectory.
 * A write that fails is said on stderr, with the reason. */
static int save_row(const char *path, const wb_bench_row *row)
{
    wb_atomic a;
    wb_error err = {{0}};
    int rc = wb_atomic_open(&a, path, &err);
    if (rc == WB_OK) {
        fwrite(row, sizeof *row, 1, a.f);
        if (row->ntraj) fwrite(row->traj, sizeof(double) * WB_TRAJ_COLS, (size_t)row->ntraj, a.f);
        rc = wb_atomic_commit(&a, &err);
    }
    if (rc != WB_OK) fprintf(stderr, "walkbench bench: %s\n", err.msg);
    return rc == WB_OK ? 0 : -1;
}

static int load_row(const char *path, wb_bench_row *row)
{
    char *file = NULL;
    size_t n = 0;
    if (wb_read_input(path, WB_OUTPUT_MAX, "a worker's result", &file, &n, NULL) != WB_OK) return -1;
    int ok = n >= sizeof *row;
    if (ok) memcpy(row, file, sizeof *row);
    row->traj = NULL;
    /* the file is the struct and exactly its trajectory */
    const size_t traj = ok && row->ntraj > 0 ? sizeof(double) * WB_TRAJ_COLS * (size_t)row->ntraj : 0;
    ok = ok && row->ntraj >= 0 && n - sizeof *row == traj;
    if (ok && traj) {
        row->traj = malloc(traj);
        ok = row->traj != NULL;
        if (ok) memcpy(row->traj, file + sizeof *row, traj);
    }
    if (!ok) row->ntraj = 0;
    free(file);
    return ok ? 0 : -1;
}

/* ---- a row in the journal, exactly (journal.h) -------------------------------- */

/* Every number of a row but the errors, which compare() derives. */
static const struct { const char *name; size_t off; int real; } ROW_FIELDS[] = {
#define R(f) {#f, offsetof(wb_bench_row, f), 1}
#define I(f) {#f, offsetof(wb_bench_row, f), 0}
    R(dt), I(default_dt), I(verdict), R(fall_time), I(strikes), I(period), R(step_length), R(step_period),
    R(speed), R(peak_normal), R(peak_friction), R(double_support), I(slipped), R(sim_time), R(wall_time),
    R(cpu_time), R(fidelity), I(fidelity_samples), R(period_tol), R(cycle_spread), I(spread_period),
    R(friction_tv), I(calibrated), R(energy_residual), R(work_normal), R(work_friction),
#undef R
#undef I
};

static cJSON *row_json(const wb_bench_row *r)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "scenario", r->scenario);
    cJSON_AddStringToObject(o, "engine", r->engine);
    cJSON_AddStringToObject(o, "why", r->why);
    cJSON_AddStringToObject(o, "settings", r->settings);
    for (size_t i = 0; i < sizeof ROW_FIELDS / sizeof ROW_FIELDS[0]; ++i) {
        const char *at = (const char *)r + ROW_FIELDS[i].off;
        if (ROW_FIELDS[i].real) wb_json_put(o, ROW_FIELDS[i].name, *(const double *)at);
        else cJSON_AddNumberToObject(o, ROW_FIELDS[i].name, *(const int *)at);
    }
    wb_json_put_array(o, "strike_t", r->strike_t, r->nstrikes);
    wb_json_put_ints(o, "strike_leg", r->strike_leg, r->nstrikes);
    wb_json_put_array(o, "traj", r->traj, r->ntraj * WB_TRAJ_COLS);
    return o;
}

/* The row of o into *r (its trajectory owned); -1 if o is not one. */
static int row_read(const cJSON *o, wb_bench_row *r)
{
    memset(r, 0, sizeof *r);
    wb_json_get_text(o, "scenario", r->scenario, sizeof r->scenario);
    wb_json_get_text(o, "engine", r->engine, sizeof r->engine);
    wb_json_get_text(o, "why", r->why, sizeof r->why);
    wb_json_get_text(o, "settings", r->settings, sizeof r->settings);
    for (size_t i = 0; i < sizeof ROW_FIELDS / sizeof ROW_FIELDS[0]; ++i) {
        char *at = (char *)r + ROW_FIELDS[i].off;
        if (!cJSON_GetObjectItemCaseSensitive(o, ROW_FIELDS[i].name)) return -1;
        if (ROW_FIELDS[i].real) *(double *)at = wb_json_get(o, ROW_FIELDS[i].name);
        else *(int *)at = wb_json_get_int(o, ROW_FIELDS[i].name, 0);
    }
    r->nstrikes = wb_json_get_array(o, "strike_t", r->strike_t, WB_BENCH_MAX_STRIKES);
    if (wb_json_get_ints(o, "strike_leg", r->strike_leg, WB_BENCH_MAX_STRIKES) != r->nstrikes) return -1;
    const int n = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "traj"));
    if (n % WB_TRAJ_COLS) return -1;
    if (n) {
        r->traj = malloc((size_t)n * sizeof *r->traj);
        if (!r->traj || wb_json_get_array(o, "traj", r->traj, n) != n) {
            free(r->traj);
            r->traj = NULL;
            return -1;
        }
        r->ntraj = n / WB_TRAJ_COLS;
    }
    return 0;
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
        r->tv_ratio = NAN;
        if (!ref || ref->verdict != WB_WALKS || r->verdict != WB_WALKS) continue;
        r->err_length = rel_err(r->step_length, ref->step_length);
        r->err_period = rel_err(r->step_period, ref->step_period);
        r->err_speed = rel_err(r->speed, ref->speed);
        r->err_normal = rel_err(r->peak_normal, ref->peak_normal);
        r->err_friction = rel_err(r->peak_friction, ref->peak_friction);
        if (isfinite(r->friction_tv) && ref->friction_tv > 0) r->tv_ratio = r->friction_tv / ref->friction_tv;
    }
}

/* ---- the journaled pool (jpool.h): a run a unit, its row the entry ---------------------- */

typedef struct bench_ctx {
    const wb_bench_plan *plan;
    const wb_desc *desc;
    const wb_desc *cdesc; /* calibration c on scenario s: cdesc[c * nscenarios + s] */
    const job *jobs;
    wb_bench_row *rows;
} bench_ctx;

static int bench_work(void *user, int k, int from, const char *path)
{
    (void)from;
    const bench_ctx *c = user;
    const job *j = &c->jobs[k];
    wb_bench_row row;
    const wb_desc *d = j->calib ? &c->cdesc[(j->calib - 1) * c->plan->nscenarios + j->scenario] : &c->desc[j->scenario];
    run_job(c->plan, d, j, &row);
    return save_row(path, &row);
}

/* Row k as the journal records it. */
static cJSON *row_entry(const bench_ctx *c, int k)
{
    cJSON *u = cJSON_CreateObject();
    cJSON_AddNumberToObject(u, "run", k);
    cJSON_AddItemToObject(u, "row", row_json(&c->rows[k]));
    return u;
}

static cJSON *bench_collect(void *user, int k, const char *path)
{
    bench_ctx *c = user;
    return load_row(path, &c->rows[k]) == 0 ? row_entry(c, k) : NULL;
}

/* Run k lost with its worker: no result, and why. */
static void bench_lost(void *user, int k, int part, const char *why)
{
    (void)part;
    bench_ctx *c = user;
    const job *j = &c->jobs[k];
    wb_bench_row *row = &c->rows[k];
    free(row->traj); /* a result file that held half a row */
    row_begin(c->plan, j, row);
    row->verdict = WB_NO_RESULT;
    row->step_length = row->step_period = row->speed = row->peak_normal = row->peak_friction = NAN;
    row->double_support = row->sim_time = row->wall_time = row->cpu_time = NAN;
    snprintf(row->why, sizeof row->why, "%s", why);
}

static void bench_name(void *user, int k, int part, char *buf, size_t n)
{
    (void)part;
    const bench_ctx *c = user;
    const job *j = &c->jobs[k];
    const char *scen = c->plan->scenarios[j->scenario];
    if (j->dt > 0) snprintf(buf, n, "%.60s on %s at dt %g", scen, j->engine->name, j->dt);
    else snprintf(buf, n, "%.60s on %s", scen, j->engine->name);
}

static int bench_locate(void *user, const cJSON *u, int *part)
{
    (void)user;
    *part = 0;
    return wb_json_get_int(u, "run", -1);
}

/* A journaled row: run k's, as this plan has it. */
static int bench_restore(void *user, int k, int part, const cJSON *u)
{
    (void)part;
    bench_ctx *c = user;
    const job *j = &c->jobs[k];
    wb_bench_row r;
    if (row_read(cJSON_GetObjectItem(u, "row"), &r) != 0 || strcmp(r.engine, j->engine->name) ||
        strcmp(r.scenario, c->plan->scenarios[j->scenario]) || r.dt != j->dt || r.calibrated != (j->calib > 0)) {
        free(r.traj);
        return -1;
    }
    c->rows[k] = r;
    return 0;
}

/* The plan as the journal records it: each scenario with the engines'
 * parameters on it, the simulated time, every run. */
static cJSON *plan_json(const wb_bench_plan *plan, const wb_desc *desc, const wb_desc *cdesc, const job *jobs,
                        int njobs)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "command", "bench");
    cJSON *sc = cJSON_AddArrayToObject(o, "scenarios");
    for (int s = 0; s < plan->nscenarios; ++s) {
        cJSON *x = wb_journal_scenario(&desc[s]);
        cJSON_AddStringToObject(x, "path", plan->scenarios[s]);
        cJSON *eng = cJSON_AddArrayToObject(x, "engines");
        for (int e = 0; e < plan->nengines; ++e) cJSON_AddItemToArray(eng, wb_journal_engine(plan->engines[e], &desc[s]));
        cJSON_AddItemToArray(sc, x);
    }
    wb_json_put(o, "time", plan->time);
    cJSON *runs = cJSON_AddArrayToObject(o, "runs");
    for (int k = 0; k < njobs; ++k) {
        cJSON *r = cJSON_CreateObject();
        cJSON_AddNumberToObject(r, "scenario", jobs[k].scenario);
        cJSON_AddStringToObject(r, "engine", jobs[k].engine->name);
        wb_json_put(r, "dt", jobs[k].dt);
        if (jobs[k].calib) {
            cJSON_AddStringToObject(r, "calibration", plan->calibrations[jobs[k].calib - 1]);
            /* the settings themselves: a changed file is another plan */
            cJSON *st = cJSON_AddArrayToObject(r, "settings");
            const wb_desc *cd = &cdesc[(jobs[k].calib - 1) * plan->nscenarios + jobs[k].scenario];
            for (int i = 0; i < cd->nsettings; ++i)
                if (!strcmp(cd->settings[i].engine, jobs[k].engine->name)) {
                    char kv[160];
                    snprintf(kv, sizeof kv, "%s=%s", cd->settings[i].key, cd->settings[i].value);
                    cJSON_AddItemToArray(st, cJSON_CreateString(kv));
                }
        }
        cJSON_AddItemToArray(runs, r);
    }
    return o;
}

/* Calibration c on every scenario: cdesc[c * nscenarios + s] is desc[s]
 * with the file's settings (read once, onto the first scenario, and copied
 * onto the others), *engine the one engine they name (NULL when it is not
 * in the plan: the calibration is left out), cdt[...] its dt there. */
static int load_calibration(const wb_bench_plan *plan, int c, const wb_desc *desc, wb_desc *cdesc, double *cdt,
                            const wb_engine_ops **engine, wb_error *err)
{
    const char *path = plan->calibrations[c];
    wb_desc *first = &cdesc[c * plan->nscenarios];
    *first = desc[0];
    if (wb_settings_load(path, first, err) != WB_OK) return WB_ERR_INPUT;
    const int from = desc[0].nsettings;
    const char *name = from < first->nsettings ? first->settings[from].engine : NULL;
    for (int i = from; i < first->nsettings; ++i)
        if (strcmp(first->settings[i].engine, name) != 0) name = NULL;
    if (!name)
        return wb_fail(err, WB_ERR_INPUT, "%s: a calibration's \"settings\" names one engine (calibrate.json)", path);
    *engine = NULL;
    for (int e = 0; e < plan->nengines; ++e)
        if (!strcmp(plan->engines[e]->name, name)) *engine = plan->engines[e];
    for (int s = 0; s < plan->nscenarios; ++s) {
        wb_desc *cd = &cdesc[c * plan->nscenarios + s];
        if (s > 0) {
            *cd = desc[s];
            for (int i = from; i < first->nsettings; ++i) {
                const wb_setting *st = &first->settings[i];
                if (wb_desc_add_setting(cd, st->engine, st->key, st->value, st->where, err) != WB_OK)
                    return WB_ERR_INPUT;
            }
        }
        wb_params prm;
        if (*engine && wb_params_resolve(*engine, cd, &prm, err) != WB_OK) return WB_ERR_INPUT;
        if (*engine) cdt[c * plan->nscenarios + s] = prm.v[wb_param_index(*engine, "dt")];
    }
    return WB_OK;
}

int wb_bench_default_engines(int population, const wb_engine_ops **out, int max)
{
    int n = 0;
    out[n++] = &wb_engine_reference;
    for (int i = 0; wb_engine_at(i) && n < max; ++i)
        if (wb_engine_at(i) != &wb_engine_reference && !(population && wb_engine_at(i)->from_file))
            out[n++] = wb_engine_at(i);
    return n;
}

int wb_bench_run(const wb_bench_plan *plan, wb_error *err)
{
    if (plan->population > 0) return wb_population_run(plan, err);
    /* every scenario and calibration loads, and the output directory
     * exists, before any run */
    wb_desc *desc = calloc((size_t)plan->nscenarios, sizeof *desc);
    if (!desc) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    for (int s = 0; s < plan->nscenarios; ++s)
        if (plan->descs)
            desc[s] = plan->descs[s];
        else if (wb_scenario_load(plan->scenarios[s], NULL, 0, &desc[s], err) != WB_OK) {
            free(desc);
            return WB_ERR_INPUT;
        }
    /* each calibration on every scenario: the scenario with the file's settings */
    const int ncd = plan->ncalibrations * plan->nscenarios;
    wb_desc *cdesc = calloc((size_t)ncd + 1, sizeof *cdesc);
    double *cdt = calloc((size_t)ncd + 1, sizeof *cdt);
    const wb_engine_ops **cengine = calloc((size_t)plan->ncalibrations + 1, sizeof *cengine);
    int rc0 = cdesc && cdt && cengine ? WB_OK : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    for (int c = 0; rc0 == WB_OK && c < plan->ncalibrations; ++c)
        rc0 = load_calibration(plan, c, desc, cdesc, cdt, &cengine[c], err);
    if (rc0 == WB_OK && wb_mkdirs(plan->out, err) != WB_OK) rc0 = WB_ERR_IO;
    if (rc0 != WB_OK) {
        free(cdesc);
        free(cdt);
        free(cengine);
        free(desc);
        return rc0;
    }
    /* the jobs: each engine at its documented dt and the ladder (or --dt),
     * then each calibration at its file's dt */
    int cap = plan->nscenarios * plan->nengines * (WB_BENCH_NLADDER + plan->ndts + 1) +
              plan->nscenarios * plan->ncalibrations, njobs = 0;
    job *jobs = calloc((size_t)cap, sizeof *jobs);
    for (int s = 0; s < plan->nscenarios; ++s)
        for (int e = 0; e < plan->nengines; ++e) {
            const wb_engine_ops *eng = plan->engines[e];
            const double dt0 = wb_engine_default_dt(eng);
            if (dt0 <= 0) {
                jobs[njobs++] = (job){s, eng, 0.0, 1, 0};
                continue;
            }
            if (plan->dts) {
                for (int k = 0; k < plan->ndts; ++k)
                    jobs[njobs++] = (job){s, eng, plan->dts[k], plan->dts[k] == dt0, 0};
            } else if (eng->from_file) {
                /* built from its model file: its twin's walker, whose ladder
                 * the bench runs; the row checks the file at the documented dt */
                jobs[njobs++] = (job){s, eng, dt0, 1, 0};
            } else {
                for (int k = 0; k < WB_BENCH_NLADDER; ++k)
                    jobs[njobs++] = (job){s, eng, dt0 * wb_bench_ladder[k], wb_bench_ladder[k] == 1.0, 0};
            }
        }
    for (int c = 0; c < plan->ncalibrations; ++c)
        for (int s = 0; cengine[c] && s < plan->nscenarios; ++s)
            jobs[njobs++] = (job){s, cengine[c], cdt[c * plan->nscenarios + s], 1, c + 1};
    free(cdt);
    wb_bench_row *rows = calloc((size_t)njobs + 1, sizeof *rows);
    /* each run journaled as it is done; with --resume, those done before are not run again */
    bench_ctx ctx = {plan, desc, cdesc, jobs, rows};
    const wb_jpool_spec spec = {.units = njobs, .work = bench_work, .collect = bench_collect, .lost = bench_lost,
                                .name = bench_name, .locate = bench_locate, .restore = bench_restore,
                                .user = &ctx, .workers = plan->jobs, .timeout = plan->unit_timeout,
                                .tmpdir_parent = plan->out, .progress = plan->progress, .what = "runs",
                                .line_is = "a run of this bench"};
    wb_jpool jp = {0};
    int rc = rows ? wb_jpool_open(&jp, plan->out, plan_json(plan, desc, cdesc, jobs, njobs), plan->resume, err)
                  : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    if (rc == WB_OK) rc = wb_jpool_run(&jp, &spec, err);
    wb_jpool_close(&jp);
    /* runs the tool lost: the outputs all the same, listing them */
    wb_error lost = {{0}};
    if (rc == WB_ERR_LOST) {
        lost = *err;
        rc = WB_OK;
    }
    if (rc != WB_OK) {
        for (int k = 0; rows && k < njobs; ++k) free(rows[k].traj);
        free(rows);
        free(jobs);
        free(desc);
        free(cdesc);
        free(cengine);
        return rc;
    }
    compare(rows, njobs);
    wb_bench_plan as_run = *plan;
    as_run.descs = desc;
    /* the pick: its finalists timed again, one run at a time, now that
     * nothing else of the bench runs (not journaled: a resumed bench
     * times them again) */
    int nmain = 0;
    while (nmain < njobs && !jobs[nmain].calib) nmain++;
    wb_bench_pick pick;
    rc = wb_bench_pick_make(&as_run, rows, nmain, plan->retime, &pick, err);
    if (rc == WB_ERR_STOPPED) {
        char why[sizeof err->msg];
        snprintf(why, sizeof why, "%s", err->msg);
        wb_fail(err, rc, "%s while re-timing the pick's finalists: all %d runs are kept in %s/progress", why, njobs,
                plan->out);
    }
    wb_bench_exports exported = {0};
    if (rc == WB_OK && plan->export_dir) {
        rc = wb_bench_export_files(&as_run, desc, cdesc, cengine, &exported, err);
        as_run.exported = &exported;
    }
    if (rc == WB_OK) rc = wb_bench_write(&as_run, rows, njobs, &pick, err);
    wb_bench_exports_free(&exported);
    for (int k = 0; k < njobs; ++k) free(rows[k].traj);
    free(rows);
    free(jobs);
    free(desc);
    free(cdesc);
    free(cengine);
    if (rc == WB_OK && lost.msg[0]) return wb_fail(err, WB_ERR_LOST, "%s", lost.msg);
    return rc;
}

/* ---- for the population bench (harness_internal.h) -------------------------------- */

void wb_bench_run_row(const wb_bench_plan *plan, const wb_desc *d, int s, const wb_engine_ops *e, double dt,
                      int default_dt, wb_bench_row *row)
{
    const job j = {s, e, dt, default_dt, 0};
    run_job(plan, d, &j, row);
}

void wb_bench_compare(wb_bench_row *rows, int n) { compare(rows, n); }

cJSON *wb_bench_row_json(const wb_bench_row *r) { return row_json(r); }

int wb_bench_row_read(const cJSON *o, wb_bench_row *r) { return row_read(o, r); }
