/* walkbench — parameter sweeps (sweep.h). */
#include "sweep.h"

#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mpi.h>

#include "plot.h"
#include "pool.h"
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
    char *end = NULL;
    v->from = strtod(eq + 1, &end);
    if (*end != ':') return wb_fail(err, WB_ERR_INPUT, "%s: expected section.key=FROM:TO:STEP", text);
    v->to = strtod(end + 1, &end);
    if (*end != ':') return wb_fail(err, WB_ERR_INPUT, "%s: expected section.key=FROM:TO:STEP", text);
    const char *st = end + 1;
    v->step = strtod(st, &end);
    if (*end || end == st || !isfinite(v->from) || !isfinite(v->to) || !isfinite(v->step))
        return wb_fail(err, WB_ERR_INPUT, "%s: FROM, TO and STEP must be finite numbers", text);
    if (!(v->step > 0)) return wb_fail(err, WB_ERR_INPUT, "%s: STEP must be > 0", text);
    if (v->to < v->from) return wb_fail(err, WB_ERR_INPUT, "%s: TO must not be below FROM", text);
    /* inclusive of TO up to rounding */
    const double n = floor((v->to - v->from) / v->step + 1e-9) + 1;
    if (n > 100000) return wb_fail(err, WB_ERR_INPUT, "%s: more than 100000 values", text);
    v->n = (int)n;
    return WB_OK;
}

int wb_sweep_under_mpi(void)
{
    /* Open MPI, MPICH/Hydra and Slurm's PMI set these in every rank */
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}

void wb_sweep_mpi_begin(wb_sweep_plan *p)
{
    p->mpi_rank = 0;
    p->mpi_size = 1;
    if (!wb_sweep_under_mpi()) return;
    MPI_Init(NULL, NULL);
    MPI_Comm_rank(MPI_COMM_WORLD, &p->mpi_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &p->mpi_size);
    p->progress = 0; /* the ranks' bars would overwrite each other */
}

void wb_sweep_mpi_end(void)
{
    if (wb_sweep_under_mpi()) MPI_Finalize();
}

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

/* ---- chains on the pool ------------------------------------------------------------- */

typedef struct sweep_ctx {
    const wb_sweep_plan *p;
    int chain_len, nchains;
    wb_sweep_point *points;
} sweep_ctx;

static int chain_point(const sweep_ctx *c, int chain, int i)
{
    /* chains run along the first varied key */
    return c->p->cont ? chain * c->chain_len + i : chain;
}

/* Runs chain `chain` into out[0..len): its points in continuation order. */
static void run_chain(const sweep_ctx *c, int chain, wb_sweep_point *out)
{
    const wb_sweep_plan *p = c->p;
    const int len = p->cont ? c->chain_len : 1;
    int have = 0, got = 0;
    wb_initial last, settled;
    for (int i = 0; i < len; ++i) {
        const int idx = chain_point(c, chain, i);
        wb_sweep_point *pt = &out[i];
        memset(pt, 0, sizeof *pt);
        point_values(p, idx, pt->value);
        wb_desc d;
        wb_error err = {{0}};
        if (point_desc(p, idx, &d, &err) != WB_OK) { /* checked before running: unreachable */
            pt->diverged = 1;
            snprintf(pt->why, sizeof pt->why, "%.120s", err.msg);
            continue;
        }
        if (p->cont && have) {
            d.init = last;
            pt->continued = 1;
        }
        run_point(p, &d, pt, &settled, &got);
        /* a point that did not settle hands the next one the scenario's state */
        have = p->cont && got;
        if (have) last = settled;
    }
}

static int sweep_work(void *user, int chain, const char *path)
{
    const sweep_ctx *c = user;
    const int len = c->p->cont ? c->chain_len : 1;
    wb_sweep_point *pts = calloc((size_t)len, sizeof *pts);
    if (!pts) return -1;
    run_chain(c, chain, pts);
    FILE *f = fopen(path, "wb");
    int ok = f && fwrite(pts, sizeof *pts, (size_t)len, f) == (size_t)len;
    if (f) ok &= fclose(f) == 0;
    free(pts);
    return ok ? 0 : -1;
}

static void sweep_collect(void *user, int chain, const char *path, int ok, int sig)
{
    sweep_ctx *c = user;
    const int len = c->p->cont ? c->chain_len : 1;
    FILE *f = ok ? fopen(path, "rb") : NULL;
    for (int i = 0; i < len; ++i) {
        wb_sweep_point *pt = &c->points[chain_point(c, chain, i)];
        if (f && fread(pt, sizeof *pt, 1, f) == 1) continue;
        memset(pt, 0, sizeof *pt);
        point_values(c->p, chain_point(c, chain, i), pt->value);
        pt->diverged = 1;
        snprintf(pt->why, sizeof pt->why, sig ? "the run crashed (signal %d)" : "the worker failed", sig);
    }
    if (f) fclose(f);
}

int wb_sweep_gather_layout(int nchains, int len, int size, int counts[], int displs[], wb_error *err)
{
    long long total = 0;
    for (int r = 0; r < size; ++r) {
        const long long mine = r < nchains ? (nchains - r + (long long)size - 1) / size : 0, n = mine * len;
        if (n > INT_MAX || total + n > INT_MAX)
            return wb_fail(err, WB_ERR_INPUT, "the sweep's %lld points exceed what one MPI gather takes (%d)",
                           (long long)nchains * len, INT_MAX);
        counts[r] = (int)n;
        displs[r] = (int)total;
        total += n;
    }
    return WB_OK;
}

/* Under MPI: rank r runs chains r, r + size, ... in its own process and
 * rank 0 gathers every chain's points.  The chains are the same as in a
 * serial run and each is computed the same way, so the gathered result is
 * identical to it (test_mpi_sweep). */
static int run_mpi(sweep_ctx *c, wb_error *err)
{
    const wb_sweep_plan *p = c->p;
    const int len = p->cont ? c->chain_len : 1;
    int mine = 0;
    for (int ch = p->mpi_rank; ch < c->nchains; ch += p->mpi_size) mine++;
    wb_sweep_point *local = calloc((size_t)(mine * len + 1), sizeof *local);
    if (!local) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    int k = 0;
    for (int ch = p->mpi_rank; ch < c->nchains; ch += p->mpi_size, ++k) run_chain(c, ch, local + (size_t)k * len);
    /* counts in points of one datatype, not bytes: a point is 7 kB */
    MPI_Datatype point;
    MPI_Type_contiguous((int)sizeof *local, MPI_BYTE, &point);
    MPI_Type_commit(&point);
    const int npts = mine * len; /* within the CLI's 1e6 points */
    int *counts = NULL, *displs = NULL;
    wb_sweep_point *all = NULL;
    int rc = WB_OK;
    if (p->mpi_rank == 0) {
        counts = calloc((size_t)p->mpi_size, sizeof *counts);
        displs = calloc((size_t)p->mpi_size, sizeof *displs);
        rc = counts && displs ? wb_sweep_gather_layout(c->nchains, len, p->mpi_size, counts, displs, err)
                              : wb_fail(err, WB_ERR_NOMEM, "out of memory");
        if (rc == WB_OK) {
            const size_t total = (size_t)displs[p->mpi_size - 1] + (size_t)counts[p->mpi_size - 1];
            all = malloc((total + 1) * sizeof *all);
            if (!all) rc = wb_fail(err, WB_ERR_NOMEM, "out of memory");
        }
    }
    /* every rank learns whether rank 0 can take the gather (the layout is the
     * chains' split, which every rank knows: no counts to gather) */
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rc == WB_OK) {
        MPI_Gatherv(local, npts, point, all, counts, displs, point, 0, MPI_COMM_WORLD);
        if (p->mpi_rank == 0) {
            for (int r = 0; r < p->mpi_size; ++r) {
                const wb_sweep_point *from = all + displs[r];
                int j = 0;
                for (int ch = r; ch < c->nchains; ch += p->mpi_size, ++j)
                    for (int i = 0; i < len; ++i) c->points[chain_point(c, ch, i)] = from[(size_t)j * len + i];
            }
        }
    } else if (p->mpi_rank != 0) {
        wb_fail(err, rc, "rank 0 could not take the gather");
    }
    MPI_Type_free(&point);
    free(all);
    free(counts);
    free(displs);
    free(local);
    return rc;
}

int wb_sweep_run(const wb_sweep_plan *p, wb_sweep_point *points, wb_error *err)
{
    const int n = wb_sweep_size(p);
    for (int idx = 0; idx < n; ++idx) { /* every point valid before any run */
        wb_desc d;
        wb_error why = {{0}};
        if (point_desc(p, idx, &d, &why) != WB_OK) {
            double v[WB_SWEEP_MAX_VARY];
            point_values(p, idx, v);
            return wb_fail(err, WB_ERR_INPUT, "%s reaches %.6g: %.400s", p->vary[0].key, v[0], why.msg);
        }
    }
    sweep_ctx c = {p, p->vary[0].n, p->cont ? n / p->vary[0].n : n, points};
    if (p->mpi_size > 1) return run_mpi(&c, err);
    return wb_pool_run(c.nchains, p->jobs, p->workdir, p->progress, "points", sweep_work, sweep_collect, &c, err);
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
    cJSON *vary = cJSON_AddArrayToObject(o, "vary");
    for (int k = 0; k < p->nvary; ++k) {
        cJSON *v = cJSON_CreateObject();
        cJSON_AddStringToObject(v, "key", p->vary[k].key);
        cJSON_AddNumberToObject(v, "from", p->vary[k].from);
        cJSON_AddNumberToObject(v, "to", p->vary[k].to);
        cJSON_AddNumberToObject(v, "step", p->vary[k].step);
        cJSON_AddItemToArray(vary, v);
    }
    cJSON *arr = cJSON_AddArrayToObject(o, "points");
    const int n = wb_sweep_size(p);
    for (int i = 0; i < n; ++i) {
        const wb_sweep_point *pt = &points[i];
        cJSON *j = cJSON_CreateObject();
        cJSON *vals = cJSON_AddObjectToObject(j, "values");
        for (int k = 0; k < p->nvary; ++k) cJSON_AddNumberToObject(vals, p->vary[k].key, pt->value[k]);
        cJSON_AddBoolToObject(j, "fell", pt->fell);
        cJSON_AddBoolToObject(j, "diverged", pt->diverged);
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
                 "step_period_s,speed_mps,peak_normal_N,peak_friction_N,fell,why\n");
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
            fprintf(a.f, "%d,%s\n", pt->fell || pt->diverged, pt->why);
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
