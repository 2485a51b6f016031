/* walkbench — parameter sweeps (sweep.h). */
#include "sweep.h"

#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jpool.h"
#include "plot.h"
#include "stop.h"
#include "walkbench/fields.h"
#include "walkbench/report.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

int wb_vary_parse(const char *text, wb_vary *v, wb_error *err)
{
    memset(v, 0, sizeof *v);
    const char *eq = strchr(text, '=');
    if (!eq || eq == text || (size_t)(eq - text) >= sizeof v->key || !strchr(text, '.'))
        return wb_fail(err, WB_ERR_INPUT, "%s: expected section.key=FROM:TO:STEP", text);
    memcpy(v->key, text, (size_t)(eq - text));
    const char *c1 = strchr(eq + 1, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c2) return wb_fail(err, WB_ERR_INPUT, "%s: expected section.key=FROM:TO:STEP", text);
    if (wb_number_parse_n(eq + 1, (size_t)(c1 - eq - 1), &v->from) ||
        wb_number_parse_n(c1 + 1, (size_t)(c2 - c1 - 1), &v->to) || wb_number_parse(c2 + 1, &v->step))
        return wb_fail(err, WB_ERR_INPUT, "%s: FROM, TO and STEP must be finite decimal numbers", text);
    if (!(v->step > 0)) return wb_fail(err, WB_ERR_INPUT, "%s: STEP must be > 0", text);
    if (v->to < v->from) return wb_fail(err, WB_ERR_INPUT, "%s: TO must not be below FROM", text);
    /* inclusive of TO up to rounding */
    const double n = floor((v->to - v->from) / v->step + 1e-9) + 1;
    if (n > 100000) return wb_fail(err, WB_ERR_INPUT, "%s: more than 100000 values", text);
    v->n = (int)n;
    return WB_OK;
}

int wb_sweep_mpi_begin(wb_sweep_plan *p, wb_error *err)
{
    if (wb_jpool_under_mpi()) p->progress = 0; /* the ranks' bars would overwrite each other */
    return wb_jpool_mpi_begin(&p->mpi_rank, &p->mpi_size, err);
}

void wb_sweep_mpi_end(void) { wb_jpool_mpi_end(); }

int wb_sweep_size(const wb_sweep_plan *p)
{
    long long n = 1; /* each factor is at most 100000: no overflow before the check */
    for (int k = 0; k < p->nvary; ++k) {
        n *= p->vary[k].n;
        if (n > INT_MAX) return INT_MAX;
    }
    return (int)n;
}

static void point_values(const wb_sweep_plan *p, int idx, double v[WB_SWEEP_MAX_VARY])
{
    for (int k = 0; k < p->nvary; ++k) {
        const int i = idx % p->vary[k].n;
        idx /= p->vary[k].n;
        v[k] = p->vary[k].from + i * p->vary[k].step;
    }
}

/* The description of grid point idx. */
static int point_desc(const wb_sweep_plan *p, int idx, wb_desc *d, wb_error *err)
{
    double v[WB_SWEEP_MAX_VARY];
    point_values(p, idx, v);
    *d = *p->base;
    for (int k = 0; k < p->nvary; ++k) {
        char set[128];
        snprintf(set, sizeof set, "%s=%.17g", p->vary[k].key, v[k]);
        if (wb_scenario_override(d, set, err) != WB_OK) return WB_ERR_INPUT;
    }
    return WB_OK;
}

/* ---- one point ----------------------------------------------------------------- */

/* Time after the last recorded heel strike at which a continuation picks
 * up the state [s]: longer than an impact and a double support (tens of ms
 * on Table I), well inside a step. */
#define WB_SETTLE_AFTER 0.05

/* Runs one point; *settled receives the state WB_SETTLE_AFTER after its
 * last heel strike (x0 reset to 0) and *have whether it got there. */
static void run_point(const wb_sweep_plan *p, const wb_desc *d, wb_sweep_point *pt, wb_initial *settled,
                      int *have)
{
    wb_run_opts ro = wb_run_opts_default();
    ro.steps = 0;
    ro.time = 1e9;
    ro.stop_strike = p->steps;
    ro.stop_delay = WB_SETTLE_AFTER;
    *have = 0;
    memset(settled, 0, sizeof *settled);
    wb_result r;
    wb_error err = {{0}};
    if (wb_run(d, p->engine, &ro, &r, &err) != WB_OK) {
        pt->diverged = 1;
        snprintf(pt->why, sizeof pt->why, "%.120s", err.msg);
        return;
    }
    pt->fell = r.fell;
    pt->diverged = r.diverged;
    if (r.fell) snprintf(pt->why, sizeof pt->why, "%s", r.fall_reason);
    if (r.diverged) snprintf(pt->why, sizeof pt->why, "%.120s", r.diverge_reason);
    pt->strikes = r.strikes;
    /* past the impact and the trailing leg's lift-off: the roles that rule 1
     * gives this state are the ones the walker has */
    *have = !r.fell && !r.diverged && r.strikes >= p->steps;
    *settled = (wb_initial){.theta1 = r.final_q[2], .theta2 = r.final_q[3], .x0 = 0.0, .y0 = r.final_q[1],
                            .omega1 = r.final_qd[2], .omega2 = r.final_qd[3], .vx0 = r.final_qd[0],
                            .vy0 = r.final_qd[1]};
    /* the recorded steps: complete steps after the transient, up to the
     * p->steps-th heel strike (step j ends at strike j + 2) */
    for (int j = 0; j < r.gait.nsteps && pt->nrec < WB_SWEEP_MAX_RECORD; ++j) {
        const int strike = j + 2;
        if (strike <= p->discard || strike > p->steps) continue;
        const wb_step *s = &r.gait.steps[j];
        pt->rec_length[pt->nrec] = s->length;
        pt->rec_angle[pt->nrec] = s->theta_stance - s->theta_trail;
        pt->rec_period[pt->nrec] = s->period;
        pt->rec_leg[pt->nrec] = s->leg + 1;
        pt->nrec++;
    }
    const wb_gait_summary s = r.summary;
    pt->period = s.period;
    pt->step_length = s.step_length;
    pt->step_period = s.step_period;
    pt->speed = s.speed;
    pt->peak_normal = s.peak_normal;
    pt->peak_friction = s.peak_friction;
    wb_result_free(&r);
}

/* ---- points as JSON, exactly (journal.h) ------------------------------------------------ */

static cJSON *initial_json(const wb_initial *s)
{
    cJSON *o = cJSON_CreateObject();
    const double v[8] = {s->theta1, s->theta2, s->x0, s->y0, s->omega1, s->omega2, s->vx0, s->vy0};
    wb_json_put_array(o, "state", v, 8);
    return o;
}

static wb_initial initial_read(const cJSON *o)
{
    double v[8] = {0};
    wb_json_get_array(o, "state", v, 8);
    return (wb_initial){v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
}

cJSON *wb_sweep_point_json(const wb_sweep_point *pt)
{
    cJSON *o = cJSON_CreateObject();
    wb_json_put_array(o, "value", pt->value, WB_SWEEP_MAX_VARY);
    const int flags[5] = {pt->fell, pt->diverged, pt->strikes, pt->period, pt->continued};
    wb_json_put_ints(o, "flags", flags, 5);
    cJSON_AddStringToObject(o, "why", pt->why);
    const double fig[5] = {pt->step_length, pt->step_period, pt->speed, pt->peak_normal, pt->peak_friction};
    wb_json_put_array(o, "figures", fig, 5);
    wb_json_put_array(o, "rec_length", pt->rec_length, pt->nrec);
    wb_json_put_array(o, "rec_angle", pt->rec_angle, pt->nrec);
    wb_json_put_array(o, "rec_period", pt->rec_period, pt->nrec);
    wb_json_put_ints(o, "rec_leg", pt->rec_leg, pt->nrec);
    return o;
}

int wb_sweep_point_read(const cJSON *o, wb_sweep_point *pt)
{
    memset(pt, 0, sizeof *pt);
    int flags[5] = {0};
    double fig[5];
    if (wb_json_get_array(o, "value", pt->value, WB_SWEEP_MAX_VARY) != WB_SWEEP_MAX_VARY ||
        wb_json_get_ints(o, "flags", flags, 5) != 5 || wb_json_get_array(o, "figures", fig, 5) != 5)
        return -1;
    pt->fell = flags[0], pt->diverged = flags[1], pt->strikes = flags[2], pt->period = flags[3];
    pt->continued = flags[4];
    wb_json_get_text(o, "why", pt->why, sizeof pt->why);
    pt->step_length = fig[0], pt->step_period = fig[1], pt->speed = fig[2];
    pt->peak_normal = fig[3], pt->peak_friction = fig[4];
    pt->nrec = wb_json_get_array(o, "rec_length", pt->rec_length, WB_SWEEP_MAX_RECORD);
    if (wb_json_get_array(o, "rec_angle", pt->rec_angle, WB_SWEEP_MAX_RECORD) != pt->nrec ||
        wb_json_get_array(o, "rec_period", pt->rec_period, WB_SWEEP_MAX_RECORD) != pt->nrec ||
        wb_json_get_ints(o, "rec_leg", pt->rec_leg, WB_SWEEP_MAX_RECORD) != pt->nrec)
        return -1;
    return 0;
}

/* o.vary: each varied key with its range; exact (journal.h) with the
 * number of values for a plan, cJSON's numbers for sweep.json. */
static void add_vary(cJSON *o, const wb_sweep_plan *p, int exact)
{
    cJSON *vary = cJSON_AddArrayToObject(o, "vary");
    for (int k = 0; k < p->nvary; ++k) {
        cJSON *v = cJSON_CreateObject();
        cJSON_AddStringToObject(v, "key", p->vary[k].key);
        const double x[3] = {p->vary[k].from, p->vary[k].to, p->vary[k].step};
        const char *name[3] = {"from", "to", "step"};
        for (int i = 0; i < 3; ++i) {
            if (exact) wb_json_put(v, name[i], x[i]);
            else cJSON_AddNumberToObject(v, name[i], x[i]);
        }
        if (exact) cJSON_AddNumberToObject(v, "values", p->vary[k].n);
        cJSON_AddItemToArray(vary, v);
    }
}

cJSON *wb_sweep_plan_json(const wb_sweep_plan *p)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "command", "sweep");
    cJSON_AddItemToObject(o, "scenario", wb_journal_scenario(p->base));
    cJSON_AddItemToObject(o, "engine", wb_journal_engine(p->engine, p->base));
    cJSON *g = cJSON_AddObjectToObject(o, "grid");
    add_vary(g, p, 1);
    cJSON_AddNumberToObject(g, "steps", p->steps);
    cJSON_AddNumberToObject(g, "discard", p->discard);
    cJSON_AddBoolToObject(g, "continue", p->cont);
    return o;
}

/* ---- chains on the journaled pool: a chain a unit, its points its parts --------------------- */

/* Where a chain resumes: the state its next point starts from (have: a
 * settled state, else the scenario's). */
typedef struct chain_start {
    int have;
    wb_initial last;
} chain_start;

/* A finished point as a worker hands it over: point i of chain `chain`,
 * and what the chain's next point starts from. */
typedef struct point_msg {
    int chain, i, have;
    wb_initial last;
    wb_sweep_point pt;
} point_msg;

typedef struct sweep_ctx {
    const wb_sweep_plan *p;
    int chain_len, nchains;
    wb_sweep_point *points;
    chain_start *start; /* per chain (the pool's unit_state) */
} sweep_ctx;

static int chain_point(const sweep_ctx *c, int chain, int i)
{
    /* chains run along the first varied key */
    return c->p->cont ? chain * c->chain_len + i : chain;
}

static int chain_length(const sweep_ctx *c) { return c->p->cont ? c->chain_len : 1; }

/* A finished point, kept in the process that holds the result; returns
 * its journal entry. */
static cJSON *record(const sweep_ctx *c, const point_msg *m)
{
    const int idx = chain_point(c, m->chain, m->i);
    c->points[idx] = m->pt;
    cJSON *u = cJSON_CreateObject();
    cJSON_AddNumberToObject(u, "point", idx);
    cJSON_AddNumberToObject(u, "chain", m->chain);
    cJSON_AddNumberToObject(u, "i", m->i);
    if (m->have) cJSON_AddItemToObject(u, "next_from", initial_json(&m->last));
    else cJSON_AddNullToObject(u, "next_from");
    cJSON_AddItemToObject(u, "result", wb_sweep_point_json(&m->pt));
    return u;
}

static int sweep_locate(void *user, const cJSON *u, int *part)
{
    (void)user;
    *part = wb_json_get_int(u, "i", -1);
    return wb_json_get_int(u, "chain", -1);
}

/* A journaled point of a resumed sweep into c, and where its chain picks
 * up. */
static int sweep_restore(void *user, int chain, int i, const cJSON *u)
{
    sweep_ctx *c = user;
    const int idx = wb_json_get_int(u, "point", -1);
    wb_sweep_point pt;
    double v[WB_SWEEP_MAX_VARY] = {0};
    if (idx < 0 || idx >= wb_sweep_size(c->p) || chain_point(c, chain, i) != idx ||
        wb_sweep_point_read(cJSON_GetObjectItem(u, "result"), &pt) != 0)
        return -1;
    point_values(c->p, idx, v);
    if (memcmp(v, pt.value, sizeof v) != 0) return -1;
    const cJSON *next = cJSON_GetObjectItem(u, "next_from");
    c->points[idx] = pt;
    memset(&c->start[chain], 0, sizeof c->start[chain]);
    c->start[chain].have = cJSON_IsObject(next);
    if (c->start[chain].have) c->start[chain].last = initial_read(next);
    return 0;
}

/* Runs chain `chain` in a worker from its point `from`, sending each point
 * to the parent as it is done; returns early on a stop request. */
static int sweep_work(void *user, int chain, int from, const char *path)
{
    (void)path; /* the points go as messages */
    const sweep_ctx *c = user;
    const wb_sweep_plan *p = c->p;
    const chain_start *st = &c->start[chain];
    int have = st->have, got = 0, sent = 0;
    wb_initial last = st->last, settled;
    point_msg *m = malloc(sizeof *m);
    if (!m) return -1; /* its points become the worker's failure */
    for (int i = from; i < chain_length(c) && !wb_stop_requested() && sent == 0; ++i) {
        const int idx = chain_point(c, chain, i);
        memset(m, 0, sizeof *m);
        m->chain = chain;
        m->i = i;
        wb_sweep_point *pt = &m->pt;
        point_values(p, idx, pt->value);
        wb_desc d;
        wb_error err = {{0}};
        if (point_desc(p, idx, &d, &err) != WB_OK) { /* checked before running: unreachable */
            pt->diverged = 1;
            snprintf(pt->why, sizeof pt->why, "%.120s", err.msg);
        } else {
            if (p->cont && have) {
                d.init = last;
                pt->continued = 1;
            }
            run_point(p, &d, pt, &settled, &got);
            /* a point that did not settle hands the next one the scenario's state */
            have = p->cont && got;
            if (have) last = settled;
        }
        m->have = have;
        if (have) m->last = last;
        sent = wb_jpool_send(m, sizeof *m);
    }
    free(m);
    return sent;
}

static cJSON *sweep_message(void *user, int chain, int i, const void *msg, size_t n)
{
    const sweep_ctx *c = user;
    point_msg m;
    if (n != sizeof m) return NULL;
    memcpy(&m, msg, sizeof m);
    return m.chain == chain && m.i == i ? record(c, &m) : NULL;
}

/* A point the tool lost: no result, and why (not journaled). */
static void sweep_lost(void *user, int chain, int i, const char *why)
{
    const sweep_ctx *c = user;
    wb_sweep_point *pt = &c->points[chain_point(c, chain, i)];
    memset(pt, 0, sizeof *pt);
    point_values(c->p, chain_point(c, chain, i), pt->value);
    pt->lost = 1;
    pt->step_length = pt->step_period = pt->speed = pt->peak_normal = pt->peak_friction = NAN;
    snprintf(pt->why, sizeof pt->why, "%s", why);
}

/* Point i of a chain named by its values: "model.gamma=0.015". */
static void sweep_name(void *user, int chain, int i, char *buf, size_t n)
{
    const sweep_ctx *c = user;
    double v[WB_SWEEP_MAX_VARY];
    point_values(c->p, chain_point(c, chain, i), v);
    char values[400];
    wb_sweep_values_text(c->p, v, values, sizeof values);
    snprintf(buf, n, "point %s", values);
}

void wb_sweep_values_text(const wb_sweep_plan *p, const double *value, char *buf, size_t n)
{
    size_t off = 0;
    buf[0] = '\0';
    for (int k = 0; k < p->nvary && off < n; ++k)
        off += (size_t)snprintf(buf + off, n - off, "%s%s=%g", k ? ", " : "", p->vary[k].key, value[k]);
}

int wb_vary_check(const wb_vary *vary, int n, const wb_engine_ops *e, wb_error *err)
{
    for (int k = 0; k < n; ++k) {
        char engine[64], other[64];
        const char *param = NULL, *param2 = NULL;
        const int eng = wb_scenario_engine_key(vary[k].key, engine, sizeof engine, &param);
        if (eng && strcmp(engine, e->name) != 0)
            return wb_fail(err, WB_ERR_INPUT, "%s: a parameter of %s, which is not the engine run (%s): "
                           "every point would be the same", vary[k].key, engine, e->name);
        for (int j = 0; j < k; ++j) {
            const int eng2 = wb_scenario_engine_key(vary[j].key, other, sizeof other, &param2);
            const int same = eng && eng2 ? !strcmp(engine, other) && !strcmp(param, param2)
                           : !eng && !eng2 && !strcmp(vary[k].key, vary[j].key);
            if (same)
                return wb_fail(err, WB_ERR_INPUT, "%s: varied twice (as %s too): one key, one range",
                               vary[k].key, vary[j].key);
        }
    }
    return WB_OK;
}

int wb_sweep_run(const wb_sweep_plan *p, wb_sweep_point *points, wb_error *err)
{
    const int n = wb_sweep_size(p);
    wb_error bad = {{0}};
    if (wb_vary_check(p->vary, p->nvary, p->engine, &bad) != WB_OK)
        return wb_fail(err, WB_ERR_INPUT, "--vary %s", bad.msg);
    for (int idx = 0; idx < n; ++idx) { /* every point valid before any run */
        wb_desc d;
        wb_error why = {{0}};
        wb_params prm;
        if (point_desc(p, idx, &d, &why) != WB_OK || wb_params_resolve(p->engine, &d, &prm, &why) != WB_OK) {
            double v[WB_SWEEP_MAX_VARY];
            point_values(p, idx, v);
            return wb_fail(err, WB_ERR_INPUT, "%s reaches %.6g: %.400s", p->vary[0].key, v[0], why.msg);
        }
    }
    sweep_ctx c = {.p = p, .chain_len = p->vary[0].n, .nchains = p->cont ? n / p->vary[0].n : n, .points = points};
    c.start = calloc((size_t)c.nchains, sizeof *c.start);
    if (!c.start) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    /* each point journaled as it is done, by rank 0 alone; under MPI the
     * chains are split across the ranks, each point sent to rank 0, and
     * each chain is computed as serially: rank 0's result is the serial
     * one (tests/test_sweep.c, mpi_equals_serial) */
    const char *out = p->mpi_rank == 0 ? p->out : NULL;
    const wb_jpool_spec spec = {.units = c.nchains, .parts = chain_length(&c), .work = sweep_work,
                                .message = sweep_message, .lost = sweep_lost, .name = sweep_name,
                                .locate = sweep_locate, .restore = sweep_restore, .user = &c,
                                .unit_state = c.start, .unit_state_size = sizeof *c.start, .workers = p->jobs,
                                .timeout = p->unit_timeout,
                                .tmpdir_parent = p->workdir, .progress = p->progress,
                                .what = p->cont ? "chains" : "points", .parts_what = "points",
                                .line_is = "a point of this sweep in its order", .rank = p->mpi_rank,
                                .ranks = p->mpi_size};
    wb_jpool jp;
    wb_jpool_open(&jp, out, out ? wb_sweep_plan_json(p) : NULL, p->resume, err);
    const int rc = wb_jpool_run(&jp, &spec, err); /* wb_jpool_open's error, if any */
    wb_jpool_close(&jp);
    free(c.start);
    return rc;
}

/* ---- outputs --------------------------------------------------------------------------- */

cJSON *wb_sweep_json(const wb_sweep_plan *p, const wb_sweep_point *points)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "scenario", p->base->name);
    cJSON_AddStringToObject(o, "engine", p->engine->name);
    cJSON_AddNumberToObject(o, "steps", p->steps);
    cJSON_AddNumberToObject(o, "discard", p->discard);
    cJSON_AddBoolToObject(o, "continue", p->cont);
    add_vary(o, p, 0);
    cJSON *arr = cJSON_AddArrayToObject(o, "points");
    const int n = wb_sweep_size(p);
    for (int i = 0; i < n; ++i) {
        const wb_sweep_point *pt = &points[i];
        cJSON *j = cJSON_CreateObject();
        cJSON *vals = cJSON_AddObjectToObject(j, "values");
        for (int k = 0; k < p->nvary; ++k) cJSON_AddNumberToObject(vals, p->vary[k].key, pt->value[k]);
        cJSON_AddBoolToObject(j, "fell", pt->fell);
        cJSON_AddBoolToObject(j, "diverged", pt->diverged);
        cJSON_AddBoolToObject(j, "no_result", pt->lost);
        cJSON_AddStringToObject(j, "why", pt->why);
        cJSON_AddBoolToObject(j, "continued", pt->continued);
        cJSON_AddNumberToObject(j, "heel_strikes", pt->strikes);
        cJSON_AddNumberToObject(j, "gait_period", pt->period);
        const double fig[5] = {pt->step_length, pt->step_period, pt->speed, pt->peak_normal, pt->peak_friction};
        const char *key[5] = {"step_length_m", "step_period_s", "speed_mps", "peak_normal_N", "peak_friction_N"};
        for (int k = 0; k < 5; ++k) {
            if (isfinite(fig[k]) && pt->nrec) cJSON_AddNumberToObject(j, key[k], fig[k]);
            else cJSON_AddNullToObject(j, key[k]);
        }
        cJSON *steps = cJSON_AddArrayToObject(j, "recorded_steps");
        for (int r = 0; r < pt->nrec; ++r) {
            cJSON *s = cJSON_CreateObject();
            cJSON_AddNumberToObject(s, "leg", pt->rec_leg[r]);
            cJSON_AddNumberToObject(s, "length_m", pt->rec_length[r]);
            cJSON_AddNumberToObject(s, "interleg_angle_rad", pt->rec_angle[r]);
            cJSON_AddNumberToObject(s, "period_s", pt->rec_period[r]);
            cJSON_AddItemToArray(steps, s);
        }
        cJSON_AddItemToArray(arr, j);
    }
    return o;
}

static int write_csv(const wb_sweep_plan *p, const wb_sweep_point *points, const char *path, wb_error *err)
{
    wb_atomic a;
    if (wb_atomic_open(&a, path, err) != WB_OK) return WB_ERR_IO;
    for (int k = 0; k < p->nvary; ++k) fprintf(a.f, "%s,", p->vary[k].key);
    fprintf(a.f, "point,step,leg,length_m,interleg_angle_rad,period_s,gait_period,step_length_m,"
                 "step_period_s,speed_mps,peak_normal_N,peak_friction_N,fell,no_result,why\n");
    const int n = wb_sweep_size(p);
    for (int i = 0; i < n; ++i) {
        const wb_sweep_point *pt = &points[i];
        for (int r = 0; r < (pt->nrec ? pt->nrec : 1); ++r) {
            for (int k = 0; k < p->nvary; ++k) fprintf(a.f, "%.17g,", pt->value[k]);
            if (pt->nrec)
                fprintf(a.f, "%d,%d,%d,%.17g,%.17g,%.17g,", i, r + 1, pt->rec_leg[r], pt->rec_length[r],
                        pt->rec_angle[r], pt->rec_period[r]);
            else
                fprintf(a.f, "%d,,,,,,", i);
            fprintf(a.f, "%d,", pt->period);
            const double fig[5] = {pt->step_length, pt->step_period, pt->speed, pt->peak_normal, pt->peak_friction};
            for (int k = 0; k < 5; ++k) {
                if (isfinite(fig[k]) && pt->nrec) fprintf(a.f, "%.17g,", fig[k]);
                else fprintf(a.f, ",");
            }
            fprintf(a.f, "%d,%d,%s\n", pt->fell || pt->diverged, pt->lost, pt->why);
        }
    }
    return wb_atomic_commit(&a, err);
}

/* The diagram: every recorded step length against the first varied key
 * (one colour per value of the second, if any). */
typedef struct diagram {
    const wb_sweep_plan *p;
    const wb_sweep_point *points;
} diagram;

static void draw_diagram(void *user)
{
    const diagram *dg = user;
    const wb_sweep_plan *p = dg->p;
    const wb_sweep_point *points = dg->points;
    const int n = wb_sweep_size(p);
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; ++i)
        for (int r = 0; r < points[i].nrec; ++r) {
            lo = fmin(lo, points[i].rec_length[r]);
            hi = fmax(hi, points[i].rec_length[r]);
        }
    if (!(hi > lo)) lo = 0, hi = 0.5;
    const double pad = 0.05 * (hi - lo);
    const wb_vary *v0 = &p->vary[0];
    plcol0(1);
    plenv(v0->from - 0.5 * v0->step, v0->to + 0.5 * v0->step, lo - pad, hi + pad, 0, 0);
    char title[200];
    snprintf(title, sizeof title, "%.120s on %s: steps %d-%d", p->base->name, p->engine->name, p->discard + 1, p->steps);
    pllab(v0->key, "step length at heel strike [m]", title);
    for (int i = 0; i < n; ++i) {
        PLFLT x[WB_SWEEP_MAX_RECORD], y[WB_SWEEP_MAX_RECORD];
        for (int r = 0; r < points[i].nrec; ++r) {
            x[r] = points[i].value[0];
            y[r] = points[i].rec_length[r];
        }
        const int series = p->nvary > 1 ? (i / v0->n) % 6 : 0;
        plcol0(2 + series);
        plssym(0, 0.7);
        plpoin(points[i].nrec, x, y, 17);
    }
}

int wb_sweep_write(const wb_sweep_plan *p, const wb_sweep_point *points, const char *dir, wb_error *err)
{
    if (wb_mkdirs(dir, err) != WB_OK) return WB_ERR_IO;
    char path[4200];
    snprintf(path, sizeof path, "%s/sweep.csv", dir);
    if (write_csv(p, points, path, err) != WB_OK) return WB_ERR_IO;
    cJSON *j = wb_sweep_json(p, points);
    snprintf(path, sizeof path, "%s/sweep.json", dir);
    const int rc = wb_write_json(path, j, err);
    cJSON_Delete(j);
    if (rc != WB_OK) return rc;
    diagram dg = {p, points};
    return wb_plot_page(dir, "sweep", 900, 600, 1, 1, draw_diagram, &dg, err);
}
