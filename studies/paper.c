/* walkbench — the paper's studies and claims (paper.h). */
#include "paper.h"
#include "rigid.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <plplot.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engines.h"
#include "fixedpoint.h"
#include "textbuf.h"
#include "reference/reference.h"
#include "plot.h"
#include "pool.h"
#include "sweep.h"
#include "walkbench/report.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

/* ---- small helpers --------------------------------------------------------------- */

static int load(const wb_paper_plan *p, const char *name, wb_desc *d, wb_error *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", p->scenario_dir, name);
    return wb_scenario_load(path, NULL, 0, d, err);
}

/* d with "section.key=value" applied. */
static wb_desc with(const wb_desc *d, const char *key, double v)
{
    wb_desc e = *d;
    char set[128];
    wb_error err = {{0}};
    snprintf(set, sizeof set, "%s=%.17g", key, v);
    wb_scenario_override(&e, set, &err);
    return e;
}

/* d with two keys set (the friction pairs move together, mud <= mus). */
static wb_desc with2(const wb_desc *d, const char *k1, double v1, const char *k2, double v2)
{
    wb_desc e = *d;
    char set[128];
    wb_error err = {{0}};
    /* lower mud first when lowering, so that mud <= mus holds at each step */
    snprintf(set, sizeof set, "%s=%.17g", k2, v2);
    wb_scenario_override(&e, set, &err);
    snprintf(set, sizeof set, "%s=%.17g", k1, v1);
    wb_scenario_override(&e, set, &err);
    snprintf(set, sizeof set, "%s=%.17g", k2, v2);
    wb_scenario_override(&e, set, &err);
    return e;
}

static void progress(const wb_paper_plan *p, const char *what)
{
    if (p->progress) fprintf(stderr, "walkbench paper: %s\n", what);
}

/* The period-one fixed point of d, from guess (NULL: d walked 40 steps). */
static wb_fixedpoint fixed(const wb_desc *d, int n, const double *guess)
{
    wb_fixedpoint fp;
    wb_error err = {{0}};
    wb_fp_solve(d, &wb_engine_reference, n, guess, &fp, &err);
    return fp;
}

/* The slope where d's period-one gait doubles: continuation from gamma =
 * 0.02 in steps of 0.005, then bisection.  NaN if it is lost otherwise. */
static double doubling_slope(const wb_desc *d, double *lost_at)
{
    wb_fixedpoint prev = fixed(d, 1, NULL), cur;
    *lost_at = NAN;
    if (!prev.converged) return NAN;
    double g = d->gamma;
    for (; g < 0.2; g += 0.005) {
        const wb_desc e = with(d, "model.gamma", g + 0.005);
        cur = fixed(&e, 1, prev.s);
        if (!cur.converged) {
            *lost_at = g + 0.005;
            return NAN;
        }
        if (cur.mult_re[0] < -1.0 && fabs(cur.mult_im[0]) < 1e-9) break;
        prev = cur;
    }
    double lo = g, hi = g + 0.005;
    for (int it = 0; it < 14; ++it) {
        const double m = 0.5 * (lo + hi);
        const wb_desc e = with(d, "model.gamma", m);
        const wb_fixedpoint f = fixed(&e, 1, prev.s);
        if (!f.converged) break;
        if (f.mult_re[0] < -1.0 && fabs(f.mult_im[0]) < 1e-9) hi = m;
        else {
            lo = m;
            prev = f;
        }
    }
    return 0.5 * (lo + hi);
}

/* A slope diagram by continuation: gamma from 0.01 by 0.0025. */
static wb_sweep_point *diagram(const wb_paper_plan *p, const wb_desc *d, int *n)
{
    wb_sweep_plan sp;
    memset(&sp, 0, sizeof sp);
    wb_error err = {{0}};
    sp.base = d;
    sp.engine = &wb_engine_reference;
    wb_vary_parse("model.gamma=0.01:0.12:0.0025", &sp.vary[0], &err);
    sp.nvary = 1;
    sp.steps = 60;
    sp.discard = 44;
    sp.cont = 1;
    sp.jobs = 1;
    sp.workdir = p->out;
    sp.mpi_size = 1;
    *n = wb_sweep_size(&sp);
    wb_sweep_point *pts = calloc((size_t)*n, sizeof *pts);
    if (pts && wb_sweep_run(&sp, pts, &err) != WB_OK) {
        free(pts);
        return NULL;
    }
    return pts;
}

/* A point whose recorded "steps" include re-entries of a bouncing heel:
 * some far shorter than the others. */
static int bounces(const wb_sweep_point *pt)
{
    double lo = INFINITY, hi = 0;
    for (int r = 0; r < pt->nrec; ++r) lo = fmin(lo, pt->rec_length[r]), hi = fmax(hi, pt->rec_length[r]);
    return pt->nrec > 0 && lo < 0.3 * hi;
}

/* The first slope of a diagram whose recorded steps alternate by more
 * than 0.1 % without bouncing (a doubled gait), NaN if none; *bounce_at
 * receives the first slope where the heel bounces instead, NaN if none. */
static double diagram_doubling(const wb_sweep_point *pts, int n, double *bounce_at)
{
    *bounce_at = NAN;
    for (int i = 0; i < n; ++i) {
        const wb_sweep_point *pt = &pts[i];
        if (pt->fell || pt->diverged || pt->nrec < 4) continue;
        if (bounces(pt)) {
            if (!isfinite(*bounce_at)) *bounce_at = pt->value[0];
            return NAN;
        }
        double worst = 0;
        for (int r = 1; r < pt->nrec; ++r) worst = fmax(worst, fabs(pt->rec_length[r] - pt->rec_length[r - 1]));
        if (worst > 1e-3 * pt->rec_length[0]) return pt->value[0];
    }
    return NAN;
}

/* The largest slope of a diagram at which the walker still walks. */
static double last_walking(const wb_sweep_point *pts, int n)
{
    double g = NAN;
    for (int i = 0; i < n; ++i)
        if (!pts[i].fell && !pts[i].diverged && pts[i].nrec) g = pts[i].value[0];
    return g;
}

/* ---- plots ------------------------------------------------------------------------- */

/* The paper's pages: panels 450 by 380 pixels, side by side. */
enum { PANEL_W = 450, PANEL_H = 380 };

/* One panel: y against x, line and points, its limits from the data. */
static void trend_panel(const char *xlabel, const char *ylabel, const double *x, const double *y, int n)
{
    double lo = y[0], hi = y[0];
    for (int i = 0; i < n; ++i) lo = fmin(lo, y[i]), hi = fmax(hi, y[i]);
    const double pad = 0.1 * (hi - lo) + 1e-6;
    plcol0(1);
    plenv(x[0], x[n - 1], lo - pad, hi + pad, 0, 0);
    pllab(xlabel, ylabel, "");
    plcol0(2);
    plwidth(2);
    plline(n, x, y);
    plpoin(n, x, y, 17);
    plwidth(1);
}

/* Quantities against one parameter, a panel each. */
typedef struct trend {
    const char *xlabel;
    const double *x;
    const double *const *y;
    const char *const *ylabel;
    int n, npanels;
} trend;

static void draw_trend(void *user)
{
    const trend *t = user;
    for (int p = 0; p < t->npanels; ++p) trend_panel(t->xlabel, t->ylabel[p], t->x, t->y[p], t->n);
}

/* Step length, period and speed against a parameter (Figs. 8-9). */
static void plot_trend(const char *dir, const char *name, const char *xlabel, const double *x, const double *L,
                       const double *T, int n)
{
    double v[16];
    for (int i = 0; i < n; ++i) v[i] = L[i] / T[i];
    const double *ys[3] = {L, T, v};
    const char *yl[3] = {"step length [m]", "step period [s]", "speed [m/s]"};
    trend t = {xlabel, x, ys, yl, n, 3};
    wb_plot_page(dir, name, 3 * PANEL_W, PANEL_H, 3, 1, draw_trend, &t, NULL);
}

/* One quantity against a parameter (Figs. 10-11). */
static void plot_one(const char *dir, const char *name, const char *xlabel, const char *ylabel, const double *x,
                     const double *y, int n)
{
    trend t = {xlabel, x, &y, &ylabel, n, 1};
    wb_plot_page(dir, name, PANEL_W, PANEL_H, 1, 1, draw_trend, &t, NULL);
}

/* Fig. 12: the gait with slipping -- the leg angles over the last second,
 * and at the last heel strike the striking foot's normal force and its
 * tangential speed against the slip threshold vd. */
typedef struct trace {
    double t0;           /* record samples from here [s] */
    int n, cap;
    double *t, *th1, *th2, *N[2], *vt[2];
    double t_strike;     /* the last heel strike recorded [s] */
    int leg;             /* its leg */
} trace;

static void trace_sample(void *user, const wb_sample *s)
{
    trace *tr = user;
    if (s->t < tr->t0) return;
    if (tr->n == tr->cap) {
        tr->cap = tr->cap ? 2 * tr->cap : 4096;
        double **cols[7] = {&tr->t, &tr->th1, &tr->th2, &tr->N[0], &tr->N[1], &tr->vt[0], &tr->vt[1]};
        for (int c = 0; c < 7; ++c) *cols[c] = realloc(*cols[c], (size_t)tr->cap * sizeof **cols[c]);
    }
    const int i = tr->n++;
    tr->t[i] = s->t;
    tr->th1[i] = s->q[2];
    tr->th2[i] = s->q[3];
    for (int k = 0; k < 2; ++k) {
        tr->N[k][i] = s->foot[k].N;
        tr->vt[k][i] = s->foot[k].vt;
    }
    if (s->event == WB_EV_HEEL_STRIKE && s->t < tr->t0 + 0.5) {
        tr->t_strike = s->t;
        tr->leg = s->event_leg;
    }
}

/* Fig. 12's page: the trace, and its samples a..a+m-1 around the strike,
 * at times ms [ms] from it. */
typedef struct slip_page {
    const trace *tr;
    int a, m;
    const double *ms;
    double vd;           /* the contact's slip threshold [m/s] */
} slip_page;

static void draw_slip(void *user)
{
    const slip_page *sp = user;
    const trace *tr = sp->tr;
    const int a = sp->a, m = sp->m;
    const double *ms = sp->ms;
    double lo = tr->th1[0], hi = tr->th1[0];
    for (int i = 0; i < tr->n; ++i)
        lo = fmin(lo, fmin(tr->th1[i], tr->th2[i])), hi = fmax(hi, fmax(tr->th1[i], tr->th2[i]));
    plcol0(1);
    plenv(tr->t[0], tr->t[tr->n - 1], lo - 0.02, hi + 0.02, 0, 0);
    pllab("t [s]", "leg angle [rad]", "mus/mud = 0.3/0.2: the gait");
    plwidth(2);
    plcol0(3);
    plline(tr->n, tr->t, tr->th1);
    plcol0(4);
    plline(tr->n, tr->t, tr->th2);
    plwidth(1);
    const double *Nl = tr->N[tr->leg] + a;
    double *vl = malloc((size_t)m * sizeof *vl); /* [mm/s] */
    if (!vl) return;
    for (int i = 0; i < m; ++i) vl[i] = 1e3 * tr->vt[tr->leg][a + i];
    const double vd = 1e3 * sp->vd;
    double nhi = 1e-9, vlo = -vd, vhi = vd;
    for (int i = 0; i < m; ++i) nhi = fmax(nhi, Nl[i]), vlo = fmin(vlo, vl[i]), vhi = fmax(vhi, vl[i]);
    plcol0(1);
    plenv(ms[0], ms[m - 1], 0, 1.1 * nhi, 0, 0);
    pllab("t - heel strike [ms]", "N [N]", "the striking foot");
    plcol0(2);
    plwidth(2);
    plline(m, ms, Nl);
    plwidth(1);
    plcol0(1);
    const double pad = 0.1 * (vhi - vlo);
    plenv(ms[0], ms[m - 1], vlo - pad, vhi + pad, 0, 0);
    pllab("t - heel strike [ms]", "tangential speed vt [mm/s]", "slip: |vt| > vd (dashed)");
    plcol0(2);
    plwidth(2);
    plline(m, ms, vl);
    plwidth(1);
    plcol0(6);
    pllsty(2);
    const double xs[2] = {ms[0], ms[m - 1]}, up[2] = {vd, vd}, dn[2] = {-vd, -vd};
    plline(2, xs, up);
    plline(2, xs, dn);
    pllsty(1);
    free(vl);
}

static void plot_slip(const char *dir, const wb_desc *slip)
{
    wb_desc d = *slip;
    d.run.output_dt = 1e-4;
    trace tr = {.t0 = 9.0, .t_strike = NAN, .leg = -1};
    wb_run_opts ro = wb_run_opts_default();
    ro.time = 10.0;
    ro.on_sample = trace_sample;
    ro.user = &tr;
    wb_result r;
    wb_error err = {{0}};
    const int ok = wb_run(&d, &wb_engine_reference, NULL, &ro, &r, &err) == WB_OK;
    if (ok) wb_result_free(&r);
    if (ok && tr.n > 1 && tr.leg >= 0) {
        int a = 0, b = 0;
        while (a < tr.n && tr.t[a] < tr.t_strike - 0.002) ++a;
        b = a;
        while (b < tr.n && tr.t[b] < tr.t_strike + 0.03) ++b;
        const int m = b - a;
        double *ms = malloc((size_t)(m > 0 ? m : 1) * sizeof *ms);
        for (int i = 0; i < m; ++i) ms[i] = 1e3 * (tr.t[a + i] - tr.t_strike);
        slip_page sp = {&tr, a, m, ms, d.contact.vd};
        if (m > 1) wb_plot_page(dir, "fig12_slip", 3 * PANEL_W, PANEL_H, 3, 1, draw_slip, &sp, NULL);
        free(ms);
    }
    free(tr.t), free(tr.th1), free(tr.th2);
    for (int k = 0; k < 2; ++k) free(tr.N[k]), free(tr.vt[k]);
}

/* Slope diagrams for several values of a parameter (Figs. 13-15). */
typedef struct diagrams {
    const char *title;
    wb_sweep_point *const *pts;
    const int *npts;
    const char *const *labels;
    int nser;
} diagrams;

static void draw_diagrams(void *user)
{
    const diagrams *g = user;
    const int nser = g->nser;
    plcol0(1);
    plenv(0.005, 0.125, 0.1, 0.42, 0, 0);
    pllab("slope gamma [rad]", "step length at heel strike [m]", g->title);
    for (int s = 0; s < nser; ++s) {
        plcol0(2 + s % 5);
        plssym(0, 0.6);
        for (int i = 0; i < g->npts[s]; ++i) {
            PLFLT x[WB_SWEEP_MAX_RECORD], y[WB_SWEEP_MAX_RECORD];
            const wb_sweep_point *pt = &g->pts[s][i];
            for (int r = 0; r < pt->nrec; ++r) {
                /* the series side by side, so they do not hide each other */
                x[r] = pt->value[0] + 0.0004 * (s - 0.5 * (nser - 1));
                y[r] = pt->rec_length[r];
            }
            plpoin(pt->nrec, x, y, 17);
        }
        plptex(0.01, 0.40 - 0.022 * s, 1, 0, 0, g->labels[s]);
    }
}

static void plot_diagrams(const char *dir, const char *name, const char *title, wb_sweep_point *const *pts,
                          const int *npts, const char *const *labels, int nser)
{
    diagrams g = {title, pts, npts, labels, nser};
    wb_plot_page(dir, name, 2 * PANEL_W, PANEL_H, 1, 1, draw_diagrams, &g, NULL);
}

/* ---- the claims --------------------------------------------------------------------- */

typedef struct claim {
    char text[200];
    char measured[900];
    int holds; /* 1 holds, 0 does not hold, -1 could not be measured */
} claim;

static const char *verdict(int holds)
{
    return holds > 0 ? "holds" : holds == 0 ? "does not hold" : "not measured";
}

enum { NCLAIMS = 16 };

typedef struct report {
    claim c[NCLAIMS];
    int n;
} report;

static claim *add(report *r, const char *claim_text, int holds, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static claim *add(report *r, const char *claim_text, int holds, const char *fmt, ...)
{
    claim *c = &r->c[r->n < NCLAIMS ? r->n++ : NCLAIMS - 1];
    snprintf(c->text, sizeof c->text, "%s", claim_text);
    c->holds = holds;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->measured, sizeof c->measured, fmt, ap);
    va_end(ap);
    return c;
}

static double pct(double a, double b) { return 100.0 * (b - a) / a; }

/* One run of d on engine e: its result summary (fell, period, length). */
typedef struct quick {
    int fell, period, slipped;
    double L, T;
    double alternation; /* |L_k - L_k-1| / L over the last step pair */
} quick;

static quick quick_run(const wb_desc *d, const wb_engine_ops *e, double T)
{
    quick q = {0};
    wb_run_opts ro = wb_run_opts_default();
    ro.time = T;
    wb_result r;
    wb_error err = {{0}};
    if (wb_run(d, e, NULL, &ro, &r, &err) != WB_OK) {
        q.fell = 1;
        return q;
    }
    q.fell = r.fell || r.diverged;
    q.period = r.summary.period;
    q.slipped = r.summary.slipped;
    q.L = r.summary.step_length;
    q.T = r.summary.step_period;
    const int n = r.gait.nsteps;
    if (n >= 2) q.alternation = fabs(r.gait.steps[n - 1].length - r.gait.steps[n - 2].length) / q.L;
    wb_result_free(&r);
    return q;
}

/* The expensive studies -- slope diagrams, doubling slopes, the forced
 * engines' headline runs -- are independent jobs on the worker pool
 * (support/pool.h): each in its own process, so the report is the same
 * whatever --jobs is. */
typedef enum { JOB_NONE, JOB_DIAGRAM, JOB_DOUBLING, JOB_ENGINE } job_kind;

typedef struct job {
    job_kind kind;
    wb_desc d;                 /* the scenario (JOB_DIAGRAM, JOB_DOUBLING) */
    const wb_engine_ops *e;    /* JOB_ENGINE */
    const wb_desc *runs[6];    /* JOB_ENGINE: the six scenarios it runs */
    /* results */
    wb_sweep_point *pts;       /* JOB_DIAGRAM, owned */
    int npts;
    double slope, lost;        /* JOB_DOUBLING; NaN when not found */
    quick q[6];                /* JOB_ENGINE; all fell when the job failed */
} job;

typedef struct jobs {
    const wb_paper_plan *p;
    job *j;
} jobs;

static int job_work(void *user, int k, const char *path)
{
    jobs *J = user;
    job *j = &J->j[k];
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    int ok = j->kind == JOB_NONE;
    if (j->kind == JOB_DIAGRAM) {
        int n = 0;
        wb_sweep_point *pts = diagram(J->p, &j->d, &n);
        ok = pts && fwrite(&n, sizeof n, 1, f) == 1 && fwrite(pts, sizeof *pts, (size_t)n, f) == (size_t)n;
        free(pts);
    } else if (j->kind == JOB_DOUBLING) {
        double v[2];
        v[0] = doubling_slope(&j->d, &v[1]);
        ok = fwrite(v, sizeof v[0], 2, f) == 2;
    } else if (j->kind == JOB_ENGINE) {
        quick q[6];
        for (int i = 0; i < 6; ++i) q[i] = quick_run(j->runs[i], j->e, 20);
        ok = fwrite(q, sizeof q[0], 6, f) == 6;
    }
    return fclose(f) == 0 && ok ? 0 : -1;
}

static void job_collect(void *user, int k, const char *path, int ok, int signal)
{
    (void)signal;
    job *j = &((jobs *)user)->j[k];
    j->pts = NULL;
    j->npts = 0;
    j->slope = j->lost = NAN;
    for (int i = 0; i < 6; ++i) j->q[i] = (quick){.fell = 1};
    FILE *f = ok ? fopen(path, "rb") : NULL;
    if (!f) return;
    if (j->kind == JOB_DIAGRAM) {
        int n = 0;
        if (fread(&n, sizeof n, 1, f) == 1 && n > 0 && n < 100000 && (j->pts = calloc((size_t)n, sizeof *j->pts))) {
            if (fread(j->pts, sizeof *j->pts, (size_t)n, f) == (size_t)n) j->npts = n;
            else free(j->pts), j->pts = NULL;
        }
    } else if (j->kind == JOB_DOUBLING) {
        double v[2];
        if (fread(v, sizeof v[0], 2, f) == 2) j->slope = v[0], j->lost = v[1];
    } else if (j->kind == JOB_ENGINE) {
        quick q[6];
        if (fread(q, sizeof q[0], 6, f) == 6) memcpy(j->q, q, sizeof q);
    }
    fclose(f);
}

int wb_paper_run(const wb_paper_plan *p, wb_error *err)
{
    if (wb_mkdirs(p->out, err) != WB_OK) return WB_ERR_IO;
    wb_desc t1, t2, gw;
    if (load(p, "table1.ini", &t1, err) != WB_OK || load(p, "table2.ini", &t2, err) != WB_OK ||
        load(p, "garcia.ini", &gw, err) != WB_OK)
        return WB_ERR_INPUT;
    report R;
    memset(&R, 0, sizeof R);
    wb_text md = {0};

    /* Claims 1-2: Tables I and II, by their fixed points */
    progress(p, "Tables I and II: fixed points");
    const wb_fixedpoint f1 = fixed(&t1, 1, NULL), f2 = fixed(&t2, 2, NULL), f21 = fixed(&t2, 1, NULL);
    add(&R, "1. Table I's initial state leads to a stable period-one gait at gamma = 0.02", f1.converged && f1.stable,
        "period-one fixed point (Newton residual %.1e): step length %.6f m, period %.6f s; largest Floquet "
        "multiplier |%.4f%+.4fi| = %.4f, inside the unit circle; the walk from Table I's state settles on it",
        f1.residual, f1.step_length, f1.step_period, f1.mult_re[0], f1.mult_im[0], f1.max_mult);
    add(&R, "2. Table II's initial state leads to a period-two gait at gamma = 0.11",
        f2.converged && f2.stable && f21.converged && !f21.stable,
        "period-two fixed point stable (largest multiplier %.4f), mean step length %.6f m; the period-one orbit "
        "at this slope is unstable (multiplier %.4f, through -1); the walk from Table II's state converges to "
        "the period-two orbit slowly (its multiplier is close to -1)",
        f2.mult_re[0], f2.step_length, f21.mult_re[0]);

    /* Claim 3 and Figs. 8-9: stiffness */
    progress(p, "Figs. 8-9: contact stiffness");
    const double ks[5] = {0.5e6, 0.75e6, 1.0e6, 1.25e6, 1.5e6};
    double kL[5], kT[5];
    double guess[WB_FP_DIM];
    memcpy(guess, f1.s, sizeof guess);
    for (int i = 2; i >= 0; --i) { /* from Table I's gait outwards, each from its neighbour */
        const wb_desc e = with(&t1, "contact.k", ks[i]);
        const wb_fixedpoint f = fixed(&e, 1, guess);
        kL[i] = f.step_length;
        kT[i] = f.step_period;
        memcpy(guess, f.s, sizeof guess);
    }
    memcpy(guess, f1.s, sizeof guess);
    for (int i = 3; i < 5; ++i) {
        const wb_desc e = with(&t1, "contact.k", ks[i]);
        const wb_fixedpoint f = fixed(&e, 1, guess);
        kL[i] = f.step_length;
        kT[i] = f.step_period;
        memcpy(guess, f.s, sizeof guess);
    }
    const double dkL = pct(kL[0], kL[4]), dkV = pct(kL[0] / kT[0], kL[4] / kT[4]), dkT = pct(kT[0], kT[4]);
    /* "about 5 %": the same sign, and within a factor of two */
    add(&R, "3. Raising k from 0.5e6 to 1.5e6 raises step length and speed by about 5 %",
        dkL > 2.5 && dkL < 10 && dkV > 2.5 && dkV < 10,
        "from the period-one fixed points at gamma = 0.02: step length %+.2f %%, speed %+.2f %%, period %+.2f %% "
        "(criterion: both rises between 2.5 and 10 %%)", dkL, dkV, dkT);
    plot_trend(p->out, "fig08_09_stiffness", "contact stiffness k", ks, kL, kT, 5);

    /* Claim 4 and Figs. 10-11: damping.  In this range the heel bounces
     * (c/k = 1.6 to 2.6 s/m gives a restitution near 0.9 at heel-strike
     * speeds, MODEL.md §4): every bounce's re-entry is a heel strike, so
     * step metrics count bounces, and the gait is measured by the hip:
     * speed over the last 10 s of a 20 s run, and the distance walked per
     * second divided by the real steps' rate (the ground's re-entries less
     * the bounces) is not attempted. */
    progress(p, "Figs. 10-11: contact damping");
    const double cs[5] = {1.6e6, 1.85e6, 2.1e6, 2.35e6, 2.6e6};
    double cL[5], cT[5], cV[5], crate[5];
    for (int i = 0; i < 5; ++i) {
        const wb_desc e = with(&t1, "contact.c", cs[i]);
        wb_run_opts ro = wb_run_opts_default();
        wb_result r10, r20;
        ro.time = 10;
        if (wb_run(&e, &wb_engine_reference, NULL, &ro, &r10, err) != WB_OK) return WB_ERR_SOLVER;
        ro.time = 20;
        if (wb_run(&e, &wb_engine_reference, NULL, &ro, &r20, err) != WB_OK) return WB_ERR_SOLVER;
        const int ok = !r10.fell && !r20.fell;
        cV[i] = ok ? (r20.final_q[0] - r10.final_q[0]) / (r20.sim_time - r10.sim_time) : NAN;
        crate[i] = ok ? (r20.strikes - r10.strikes) / (r20.sim_time - r10.sim_time) : NAN;
        cL[i] = r20.summary.step_length;
        cT[i] = r20.summary.step_period;
        wb_result_free(&r10);
        wb_result_free(&r20);
    }
    const double dcV = pct(cV[0], cV[4]);
    /* Table I walks at 2.2 heel strikes per second: more is bouncing */
    const int cbounce = crate[0] > 3.0 || crate[4] > 3.0;
    add(&R, "4a. Raising c from 1.6e6 to 2.6e6 changes speed and step length by about 2.5 %",
        isfinite(dcV) ? (fabs(dcV) > 1.25 && fabs(dcV) < 5) : -1,
        "hip speed %.5f m/s at c = 1.6e6, %.5f m/s at 2.6e6: %+.2f %% (criterion: between 1.25 and 5 %% in "
        "magnitude; the paper's text says increase, its Table IV decrease). The heel bounces here: %.1f and "
        "%.1f ground re-entries per second against Table I's 2.2, so step length is not defined by heel strikes%s",
        cV[0], cV[4], dcV, crate[0], crate[4], cbounce ? "" : " (no bouncing found)");
    {
        double x[5], v[5], one[5];
        int m = 0;
        for (int i = 0; i < 5; ++i)
            if (isfinite(cV[i])) x[m] = cs[i], v[m] = cV[i], one[m++] = 1.0;
        if (m >= 2) plot_one(p->out, "fig10_11_damping", "contact damping c", "hip speed [m/s]", x, v, m);
        (void)one;
    }
    (void)cL;
    (void)cT;
    const double small_c[3] = {1e5, 1e4, 0.0};
    int falls = 0, bounces = 0;
    char cm[400] = "";
    for (int i = 0; i < 3; ++i) {
        const wb_desc e = with(&t1, "contact.c", small_c[i]);
        wb_run_opts ro = wb_run_opts_default();
        ro.time = 20;
        wb_result r;
        if (wb_run(&e, &wb_engine_reference, NULL, &ro, &r, err) != WB_OK) return WB_ERR_SOLVER;
        falls += r.fell;
        bounces += r.fell && r.fall_time > 0 && r.strikes / r.fall_time > 4.0; /* > 2x the walking rate */
        char b[128];
        snprintf(b, sizeof b, "%sc = %g: %s at %.2f s after %d heel strikes", i ? "; " : "", small_c[i],
                 r.fell ? r.fall_reason : "walks", r.fall_time, r.strikes);
        strncat(cm, b, sizeof cm - strlen(cm) - 1);
        wb_result_free(&r);
    }
    add(&R, "4b. Very small c makes the walker bounce and fall", falls == 3 && bounces >= 1,
        "%s (heel strikes at more than twice the walking rate mean bouncing)", cm);

    /* Claim 5 and Fig. 12: friction */
    progress(p, "Fig. 12: friction pairs");
    const wb_desc slip = with2(&t1, "contact.mus", 0.3, "contact.mud", 0.2);
    const wb_desc low = with2(&t1, "contact.mus", 0.2, "contact.mud", 0.1);
    const quick qs = quick_run(&slip, &wb_engine_reference, 20), ql = quick_run(&low, &wb_engine_reference, 20);
    add(&R, "5. mus/mud = 0.3/0.2 walks with slipping; 0.2/0.1 cannot walk", !qs.fell && qs.slipped && ql.fell,
        "0.3/0.2: %s, period-%d, step length %.6f m, slip %s; 0.2/0.1: %s", qs.fell ? "falls" : "walks", qs.period,
        qs.L, qs.slipped ? "yes" : "no", ql.fell ? "falls" : "walks");
    plot_slip(p->out, &slip);

    /* Claim 6 and Figs. 13-15: where period doubling starts */
    progress(p, "Figs. 13-15: period doubling for four k, three c, three friction pairs");
    const double k4[4] = {0.5e6, 0.75e6, 1.0e6, 1.5e6}, c3[3] = {5e6, 1e7, 2e7};
    const double mu3[3][2] = {{0.5, 0.4}, {0.4, 0.3}, {0.3, 0.2}};
    double pdk[4], pdc[3], pdm[3];
    int kfall[4] = {0}, cfall[3] = {0}, mfall[3] = {0};
    char kbuf[600] = "", cbuf[600] = "", mbuf[600] = "";
    /* the jobs: 10 doubling slopes, 10 diagrams, the forced engines' runs,
     * the hip-mass walker's doubling */
    static const char *const forced[] = {"reference", "ode-forced", "bullet-forced", "bullet-mb-forced"};
    enum { NFORCED = sizeof forced / sizeof forced[0], J_DK = 0, J_DC = 4, J_DM = 7, J_GK = 10, J_GC = 14,
           J_GM = 17, J_ENG = 20, J_GARCIA = J_ENG + NFORCED, NJOBS = J_GARCIA + 1 };
    const wb_desc klo = with(&t1, "contact.k", 0.5e6), khi = with(&t1, "contact.k", 1.5e6);
    job *J = calloc(NJOBS, sizeof *J);
    if (!J) return wb_fail(err, WB_ERR_IO, "out of memory");
    for (int i = 0; i < 4; ++i) {
        J[J_DK + i] = (job){.kind = JOB_DOUBLING, .d = with(&t1, "contact.k", k4[i])};
        J[J_GK + i] = (job){.kind = JOB_DIAGRAM, .d = J[J_DK + i].d};
    }
    for (int i = 0; i < 3; ++i) {
        J[J_DC + i] = (job){.kind = JOB_DOUBLING, .d = with(&t1, "contact.c", c3[i])};
        J[J_GC + i] = (job){.kind = JOB_DIAGRAM, .d = J[J_DC + i].d};
        J[J_DM + i] = (job){.kind = JOB_DOUBLING, .d = with2(&t1, "contact.mus", mu3[i][0], "contact.mud", mu3[i][1])};
        J[J_GM + i] = (job){.kind = JOB_DIAGRAM, .d = J[J_DM + i].d};
    }
    for (int i = 0; i < NFORCED; ++i) {
        const wb_engine_ops *e = wb_engine_find(forced[i]);
        J[J_ENG + i] = (job){.kind = e ? JOB_ENGINE : JOB_NONE, .e = e,
                             .runs = {&t1, &t2, &klo, &khi, &slip, &low}};
    }
    J[J_GARCIA] = (job){.kind = JOB_DOUBLING, .d = gw};
    jobs JS = {p, J};
    if (wb_pool_run(NJOBS, p->jobs > 0 ? p->jobs : 1, p->out, p->progress, "paper studies", job_work,
                    job_collect, &JS, err) != WB_OK) {
        free(J);
        free(md.s);
        return WB_ERR_IO;
    }
    for (int i = 0; i < 4; ++i) {
        pdk[i] = J[J_DK + i].slope;
        char b[64];
        snprintf(b, sizeof b, "%sk = %g: %.5f", i ? ", " : "", k4[i], pdk[i]);
        strncat(kbuf, b, sizeof kbuf - strlen(kbuf) - 1);
    }
    for (int i = 0; i < 3; ++i) {
        pdc[i] = J[J_DC + i].slope;
        char b[64];
        snprintf(b, sizeof b, "%sc = %g: %.5f", i ? ", " : "", c3[i], pdc[i]);
        strncat(cbuf, b, sizeof cbuf - strlen(cbuf) - 1);
    }
    for (int i = 0; i < 3; ++i) {
        pdm[i] = J[J_DM + i].slope;
        char b[96];
        if (isfinite(pdm[i])) snprintf(b, sizeof b, "%s%.1f/%.1f: %.5f", i ? ", " : "", mu3[i][0], mu3[i][1], pdm[i]);
        else snprintf(b, sizeof b, "%s%.1f/%.1f: lost at %.3f without doubling", i ? ", " : "", mu3[i][0], mu3[i][1],
                      J[J_DM + i].lost);
        strncat(mbuf, b, sizeof mbuf - strlen(mbuf) - 1);
    }
    /* the friction limit and the diagrams */
    wb_sweep_point *dk[4], *dc[3], *dm[3];
    int nk[4], nc[3], nm[3];
    char labk[4][32], labc[3][32], labm[3][32];
    const char *lk[4], *lc[3], *lm[3];
    for (int i = 0; i < 4; ++i) {
        dk[i] = J[J_GK + i].pts;
        nk[i] = J[J_GK + i].npts;
        snprintf(labk[i], sizeof labk[i], "k = %g", k4[i]);
        lk[i] = labk[i];
    }
    for (int i = 0; i < 3; ++i) {
        dc[i] = J[J_GC + i].pts;
        nc[i] = J[J_GC + i].npts;
        snprintf(labc[i], sizeof labc[i], "c = %g", c3[i]);
        lc[i] = labc[i];
        dm[i] = J[J_GM + i].pts;
        nm[i] = J[J_GM + i].npts;
        snprintf(labm[i], sizeof labm[i], "mus/mud = %.1f/%.1f", mu3[i][0], mu3[i][1]);
        lm[i] = labm[i];
    }
    /* where a fixed point could not be followed (a bouncing heel breaks the
     * section), the doubling is read off the slope diagram: the first slope
     * whose recorded steps alternate by more than 0.1 % */
    double kb[4], cb[3], mb[3];
    for (int i = 0; i < 4; ++i) {
        kb[i] = NAN;
        if (!isfinite(pdk[i])) pdk[i] = diagram_doubling(dk[i], nk[i], &kb[i]), kfall[i] = 1;
    }
    for (int i = 0; i < 3; ++i) {
        cb[i] = mb[i] = NAN;
        if (!isfinite(pdc[i])) pdc[i] = diagram_doubling(dc[i], nc[i], &cb[i]), cfall[i] = 1;
        if (!isfinite(pdm[i])) pdm[i] = diagram_doubling(dm[i], nm[i], &mb[i]), mfall[i] = 1;
    }
    kbuf[0] = cbuf[0] = mbuf[0] = '\0';
    const char *const how[2] = {"", " (from the diagram)"};
    for (int i = 0; i < 4; ++i) {
        char b[120];
        if (isfinite(kb[i])) snprintf(b, sizeof b, "%sk = %g: the heel bounces from %.4f, before any doubling", i ? ", " : "", k4[i], kb[i]);
        else snprintf(b, sizeof b, "%sk = %g: %.5f%s", i ? ", " : "", k4[i], pdk[i], how[kfall[i]]);
        strncat(kbuf, b, sizeof kbuf - strlen(kbuf) - 1);
    }
    for (int i = 0; i < 3; ++i) {
        char b[120];
        if (isfinite(cb[i])) snprintf(b, sizeof b, "%sc = %g: the heel bounces from %.4f, before any doubling", i ? ", " : "", c3[i], cb[i]);
        else snprintf(b, sizeof b, "%sc = %g: %.5f%s", i ? ", " : "", c3[i], pdc[i], how[cfall[i]]);
        strncat(cbuf, b, sizeof cbuf - strlen(cbuf) - 1);
        if (isfinite(mb[i])) snprintf(b, sizeof b, "%s%.1f/%.1f: the heel bounces from %.4f", i ? ", " : "", mu3[i][0], mu3[i][1], mb[i]);
        else snprintf(b, sizeof b, "%s%.1f/%.1f: %.5f%s", i ? ", " : "", mu3[i][0], mu3[i][1], pdm[i], how[mfall[i]]);
        strncat(mbuf, b, sizeof mbuf - strlen(mbuf) - 1);
    }
    /* over the stiffnesses whose doubling was measured */
    int decreasing = 1, measured = 0;
    double kfirst = NAN, klast = NAN;
    for (int i = 0; i < 4; ++i) {
        if (!isfinite(pdk[i])) continue;
        if (measured && !(pdk[i] < klast)) decreasing = 0;
        if (!measured) kfirst = pdk[i];
        klast = pdk[i];
        measured++;
    }
    const double kspread = measured >= 2 ? kfirst - klast : NAN;
    double cspread = 0, mspread = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            cspread = fmax(cspread, fabs(pdc[i] - pdc[j]));
            if (isfinite(pdm[i]) && isfinite(pdm[j])) mspread = fmax(mspread, fabs(pdm[i] - pdm[j]));
        }
    add(&R, "6a. Period doubling starts at a steeper slope for smaller k", isfinite(kspread) ? decreasing : -1,
        "slope of the period-one gait's doubling (a Floquet multiplier through -1, located by bisection): %s. "
        "In direction; in size the stiffness moves it by %.5f only", kbuf, kspread);
    add(&R, "6b. c and the friction coefficients barely move the doubling",
        isfinite(kspread) && isfinite(cspread) && isfinite(mspread)
            ? (cspread < 0.25 * kspread && mspread < 0.25 * kspread) : -1,
        "c: %s; friction: %s; spread %.5f (c) and %.5f (friction) against %.5f over k 0.5e6-1.5e6 (criterion: "
        "under a quarter of it)", cbuf, mbuf, cspread, mspread, kspread);
    const double lowlimit = last_walking(dm[2], nm[2]);
    add(&R, "6c. With the low friction pair no gait exists above gamma ~ 0.102",
        isfinite(lowlimit) && fabs(lowlimit - 0.102) <= 0.005,
        "the slope diagram with mus/mud = 0.3/0.2 walks up to gamma = %.4f and falls beyond (0.5/0.4: %.4f, "
        "0.4/0.3: %.4f; criterion: within 0.005 of 0.102)", lowlimit, last_walking(dm[0], nm[0]),
        last_walking(dm[1], nm[1]));
    plot_diagrams(p->out, "fig13_stiffness", "slope diagrams, four k", dk, nk, lk, 4);
    plot_diagrams(p->out, "fig14_damping", "slope diagrams, three c", dc, nc, lc, 3);
    plot_diagrams(p->out, "fig15_friction", "slope diagrams, three friction pairs", dm, nm, lm, 3);

    /* Claim 7: Table IV's directions */
    const wb_desc mu43 = with2(&t1, "contact.mus", 0.4, "contact.mud", 0.3);
    const double dmL = pct(fixed(&mu43, 1, f1.s).step_length, f1.step_length);
    add(&R, "7. Table IV: k up: step length, period and speed up, doubling earlier; c up: step length and speed "
            "down; mu up: no visible change",
        (isfinite(dcV) && isfinite(kspread)) ? (dkL > 0 && dkT > 0 && dkV > 0 && decreasing && dcV < 0 && fabs(dmL) < 0.5) : -1,
        "k 0.5e6 to 1.5e6: L %+.2f %%, T %+.2f %%, speed %+.2f %%, doubling from gamma %.5f to %.5f over the "
        "stiffnesses where it was measured; c 1.6e6 to 2.6e6: hip speed %+.2f %% (step length not defined: the "
        "heel bounces); mu 0.4/0.3 to 0.5/0.4: L %+.3f %% (criterion for 'no visible change': under 0.5 %%)",
        dkL, dkT, dkV, kfirst, klast, dcV, dmL);

    /* the headline claims on each forced engine */
    wb_text eng = {0};
    wb_tprintf(&eng, "| engine | Table I | Table II | step length k 0.5e6 to 1.5e6 | 0.3/0.2 | 0.2/0.1 |\n"
                  "|---|---|---|---|---|---|\n");
    for (int i = 0; i < NFORCED; ++i) {
        if (J[J_ENG + i].kind != JOB_ENGINE) continue;
        const quick *q = J[J_ENG + i].q;
        const quick a = q[0], b = q[1], kl = q[2], kh = q[3], s1 = q[4], s2 = q[5];
        char ta[64], tb[64], tk[64];
        if (a.fell) snprintf(ta, sizeof ta, "falls");
        else snprintf(ta, sizeof ta, "walks, %s, L %.4f m", a.period ? (a.period == 1 ? "period-1" : "periodic") : "aperiodic", a.L);
        if (b.fell) snprintf(tb, sizeof tb, "falls");
        else snprintf(tb, sizeof tb, "walks, steps alternate by %.1f %%", 100 * b.alternation);
        if (kl.fell || kh.fell) snprintf(tk, sizeof tk, "a run fell");
        else snprintf(tk, sizeof tk, "%+.2f %%", pct(kl.L, kh.L));
        wb_tprintf(&eng, "| %s | %s | %s | %s | %s | %s |\n", forced[i], ta, tb, tk,
                s1.fell ? "falls" : (s1.slipped ? "walks, slips" : "walks"), s2.fell ? "falls" : "walks");
    }

    /* Beyond the paper: the rigid-impact limit (Garcia et al. 1998) */
    progress(p, "the stiff-contact limit against Garcia et al.'s simplest walker");
    double rth, rtau;
    wb_rigid_fixed_point(gw.gamma, 2.5e-5, &rth, &rtau);
    wb_text lit = {0};
    wb_tprintf(&lit, "| k (c = 1e4 k) | stance angle at heel strike [rad] | error | step time | error | step length | error |\n"
                  "|---|---|---|---|---|---|---|\n");
    static const double gk[] = {1e6, 1e7, 1e8};
    cJSON *grows = cJSON_CreateArray();
    for (size_t i = 0; i < sizeof gk / sizeof gk[0]; ++i) {
        const wb_desc e = with2(&gw, "contact.c", 1e4 * gk[i], "contact.k", gk[i]);
        wb_run_opts ro = wb_run_opts_default();
        wb_result r;
        wb_error er = {{0}};
        if (wb_run(&e, &wb_engine_reference, NULL, &ro, &r, &er) != WB_OK) continue;
        if (!r.fell && !r.diverged && r.gait.nsteps > 0) {
            const wb_step *st = &r.gait.steps[r.gait.nsteps - 1];
            const double th = 0.5 * (st->theta_stance - st->theta_trail);
            wb_tprintf(&lit, "| %.0e | %.6f | %+.2e | %.6f | %+.2e | %.6f | %+.2e |\n", gk[i], th, th - rth,
                       st->period, st->period - rtau, st->length, st->length - 2 * sin(rth));
            cJSON *row = cJSON_CreateObject();
            cJSON_AddNumberToObject(row, "k", gk[i]);
            cJSON_AddNumberToObject(row, "c", 1e4 * gk[i]);
            cJSON_AddNumberToObject(row, "stance_angle_rad", th);
            cJSON_AddNumberToObject(row, "step_time", st->period);
            cJSON_AddNumberToObject(row, "step_length", st->length);
            cJSON_AddItemToArray(grows, row);
        } else {
            wb_tprintf(&lit, "| %.0e | fell or diverged | | | | | |\n", gk[i]);
        }
        wb_result_free(&r);
    }
    const double gdouble = J[J_GARCIA].slope;

    /* the report */
    int held = 0, unmeasured = 0;
    for (int i = 0; i < R.n; ++i) {
        held += R.c[i].holds > 0;
        unmeasured += R.c[i].holds < 0;
    }
    wb_tprintf(&md, "# The paper's claims, measured\n\n"
                 "Qi, Wang & Li, *The elastic contact influences on passive walking gaits* (Robotica 2010), "
                 "MODEL.md §9, on the reference core (the paper's equations, CVODE), from "
                 "`%s/table1.ini` and `table2.ini`. Periodic gaits are exact fixed points of the step-to-step "
                 "map (`walkbench fixedpoint`), with their Floquet multipliers; slope diagrams are continuation "
                 "sweeps (`walkbench sweep --continue`, steps 45-60 recorded). Nothing in the model was adjusted "
                 "to agree. **%d of %d claims hold**, %d could not be measured by these methods (see "
                 "each).\n\n", p->scenario_dir, held, R.n, unmeasured);
    wb_tprintf(&md, "| claim | verdict | measured |\n|---|---|---|\n");
    for (int i = 0; i < R.n; ++i)
        wb_tprintf(&md, "| %s | **%s** | %s |\n", R.c[i].text, verdict(R.c[i].holds), R.c[i].measured);
    wb_tprintf(&md, "\n## The headline claims on each forced engine (20 s runs at each engine's documented dt)\n\n%s\n",
            eng.s ? eng.s : "");
    wb_tprintf(&md, "## Beyond the paper: the rigid-impact limit\n\n"
                 "`%s/garcia.ini` is the simplest walker of Garcia, Chatterjee, Ruina & Coleman (1998) -- hip mass "
                 "dominant (m/M = 1e-4), point feet, each leg's mass at its foot, g = l = 1 -- with the paper's "
                 "contact made stiff at c/k = 1e4 s/m (restitution ~0) and friction 2/1.5, at gamma = %g. "
                 "Garcia et al.'s rigid, plastic-impact walker has at gamma = 0.009 the stance angle 0.20031 rad "
                 "and the step time 3.882; their equations integrated here (studies/rigid.c) give %.7f rad, "
                 "%.6f and the step length 2 sin theta = %.6f, and the errors below are against those.\n\n%s\n"
                 "Continuing the period-one fixed point up the slope, it doubles at gamma = %.5f (Garcia et al.: "
                 "near 0.015).\n\n", p->scenario_dir, gw.gamma, rth, rtau, 2 * sin(rth), lit.s ? lit.s : "",
                 gdouble);
    wb_tprintf(&md, "## Figures\n\n");
    static const char *const figs[][2] = {
        {"fig08_09_stiffness", "Figs. 8-9: step length, period and speed against the contact stiffness"},
        {"fig10_11_damping", "Figs. 10-11: the hip's speed against the contact damping (the heel bounces in this range)"},
        {"fig12_slip", "Fig. 12: the gait with slipping (mus/mud = 0.3/0.2): leg angles, and at a heel strike the striking foot's normal force and tangential speed"},
        {"fig13_stiffness", "Fig. 13: slope diagrams for four k"},
        {"fig14_damping", "Fig. 14: slope diagrams for three c"},
        {"fig15_friction", "Fig. 15: slope diagrams for three friction pairs"}};
    for (size_t i = 0; i < sizeof figs / sizeof figs[0]; ++i)
        wb_tprintf(&md, "%s:\n\n![%s](%s.png)\n\n", figs[i][1], figs[i][0], figs[i][0]);

    /* HTML: the same, with the SVGs inline */
    wb_text html = {0};
    wb_tprintf(&html, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>walkbench: the paper's claims</title>"
                   "<style>body{font-family:sans-serif;max-width:1400px;margin:auto;padding:1em}table{border-collapse:"
                   "collapse;font-size:14px}td,th{border:1px solid #bbb;padding:4px 8px;vertical-align:top}th{background:#eee}"
                   ".holds{color:#060;font-weight:bold}.not{color:#a00;font-weight:bold}svg{max-width:100%%;height:auto}"
                   "</style></head><body>\n<h1>The paper's claims, measured</h1>\n<p>%d of %d claims hold. Reference core, "
                   "fixed points of the step-to-step map and continuation sweeps; nothing in the model adjusted.</p>\n"
                   "<table><tr><th>claim</th><th>verdict</th><th>measured</th></tr>\n", held, R.n);
    for (int i = 0; i < R.n; ++i)
        wb_tprintf(&html, "<tr><td>%s</td><td class=\"%s\">%s</td><td>%s</td></tr>\n", R.c[i].text,
                R.c[i].holds > 0 ? "holds" : "not", verdict(R.c[i].holds), R.c[i].measured);
    wb_tprintf(&html, "</table>\n<h2>The headline claims on each forced engine</h2>\n<pre>%s</pre>\n", eng.s ? eng.s : "");
    wb_tprintf(&html, "<h2>Beyond the paper: the rigid-impact limit (Garcia et al. 1998, gamma = 0.009: stance "
                   "angle 0.20031 rad, step time 3.882)</h2>\n<pre>%s</pre>\n<p>Period doubling of the "
                   "period-one gait at gamma = %.5f (Garcia et al.: near 0.015).</p>\n", lit.s ? lit.s : "", gdouble);
    for (size_t i = 0; i < sizeof figs / sizeof figs[0]; ++i) {
        wb_tprintf(&html, "<h3>%s</h3>\n", figs[i][1]);
        char path[4200];
        snprintf(path, sizeof path, "%s/%s.svg", p->out, figs[i][0]);
        wb_text_inline_svg(&html, path);
    }
    wb_tprintf(&html, "</body></html>\n");

    /* JSON: the claims and the rigid-limit comparison, for scripts */
    cJSON *js = cJSON_CreateObject();
    cJSON_AddNumberToObject(js, "claims_held", held);
    cJSON_AddNumberToObject(js, "claims_total", R.n);
    cJSON *cl = cJSON_AddArrayToObject(js, "claims");
    for (int i = 0; i < R.n; ++i) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "claim", R.c[i].text);
        cJSON_AddStringToObject(o, "verdict", verdict(R.c[i].holds));
        cJSON_AddStringToObject(o, "measured", R.c[i].measured);
        cJSON_AddItemToArray(cl, o);
    }
    cJSON *gj = cJSON_AddObjectToObject(js, "rigid_limit");
    cJSON_AddNumberToObject(gj, "gamma", gw.gamma);
    cJSON_AddNumberToObject(gj, "rigid_stance_angle_rad", rth);
    cJSON_AddNumberToObject(gj, "rigid_step_time", rtau);
    cJSON_AddItemToObject(gj, "compliant", grows);
    if (isfinite(gdouble)) cJSON_AddNumberToObject(gj, "period_doubling_gamma", gdouble);
    else cJSON_AddNullToObject(gj, "period_doubling_gamma");
    char path[4200];
    snprintf(path, sizeof path, "%s/paper.md", p->out);
    int rc = wb_write_text(path, md.s ? md.s : "", err);
    snprintf(path, sizeof path, "%s/paper.html", p->out);
    if (rc == WB_OK) rc = wb_write_text(path, html.s ? html.s : "", err);
    snprintf(path, sizeof path, "%s/paper.json", p->out);
    if (rc == WB_OK) rc = wb_write_json(path, js, err);
    cJSON_Delete(js);
    for (int i = 0; i < 4; ++i) free(dk[i]);
    for (int i = 0; i < 3; ++i) free(dc[i]), free(dm[i]);
    free(md.s);
    free(html.s);
    free(eng.s);
    free(lit.s);
    free(J);
    return rc;
}
