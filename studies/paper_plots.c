/* walkbench — `walkbench paper`'s figures (paper_internal.h): the trends of
 * Figs. 8-11, the slipping gait of Fig. 12 and the slope diagrams of
 * Figs. 13-15, each a page of support/plot.h (PNG and SVG). */
#include "paper_internal.h"

#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>

#include "plot.h"
#include "walkbench/reference.h"
#include "walkbench/run.h"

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
static int plot_trend(const char *dir, const char *name, const char *xlabel, const double *x, const double *L,
                      const double *T, int n, wb_error *err)
{
    double v[16];
    for (int i = 0; i < n; ++i) v[i] = L[i] / T[i];
    const double *ys[3] = {L, T, v};
    const char *yl[3] = {"step length [m]", "step period [s]", "speed [m/s]"};
    trend t = {xlabel, x, ys, yl, n, 3};
    return wb_plot_page(dir, name, 3 * PANEL_W, PANEL_H, 3, 1, draw_trend, &t, err);
}

/* One quantity against a parameter (Figs. 10-11). */
static int plot_one(const char *dir, const char *name, const char *xlabel, const char *ylabel, const double *x,
                    const double *y, int n, wb_error *err)
{
    trend t = {xlabel, x, &y, &ylabel, n, 1};
    return wb_plot_page(dir, name, PANEL_W, PANEL_H, 1, 1, draw_trend, &t, err);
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

/* A panel over [xlo, xhi] x [ylo, yhi] with its labels, and y against x
 * as a thick line, at the panel's resolution. */
static void line_panel(double xlo, double xhi, double ylo, double yhi, const char *xlabel, const char *ylabel,
                       const char *title, int n, const double *x, const double *y)
{
    plcol0(1);
    plenv(xlo, xhi, ylo, yhi, 0, 0);
    pllab(xlabel, ylabel, title);
    plcol0(2);
    plwidth(2);
    wb_plot_curve(n, x, x, y);
    plwidth(1);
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
    wb_plot_curve(tr->n, tr->t, tr->t, tr->th1);
    plcol0(4);
    wb_plot_curve(tr->n, tr->t, tr->t, tr->th2);
    plwidth(1);
    const double *Nl = tr->N[tr->leg] + a;
    double *vl = malloc((size_t)m * sizeof *vl); /* [mm/s] */
    if (!vl) return;
    for (int i = 0; i < m; ++i) vl[i] = 1e3 * tr->vt[tr->leg][a + i];
    const double vd = 1e3 * sp->vd;
    double nhi = 1e-9, vlo = -vd, vhi = vd;
    for (int i = 0; i < m; ++i) nhi = fmax(nhi, Nl[i]), vlo = fmin(vlo, vl[i]), vhi = fmax(vhi, vl[i]);
    line_panel(ms[0], ms[m - 1], 0, 1.1 * nhi, "t - heel strike [ms]", "N [N]", "the striking foot", m, ms, Nl);
    const double pad = 0.1 * (vhi - vlo);
    line_panel(ms[0], ms[m - 1], vlo - pad, vhi + pad, "t - heel strike [ms]", "tangential speed vt [mm/s]",
               "slip: |vt| > vd (dashed)", m, ms, vl);
    plcol0(6);
    pllsty(2);
    const double xs[2] = {ms[0], ms[m - 1]}, up[2] = {vd, vd}, dn[2] = {-vd, -vd};
    plline(2, xs, up);
    plline(2, xs, dn);
    pllsty(1);
    free(vl);
}

static int plot_slip(const char *dir, const wb_desc *slip, wb_error *perr)
{
    int rc = WB_OK;
    wb_desc d = *slip;
    d.run.output_dt = 1e-4;
    trace tr = {.t0 = 9.0, .t_strike = NAN, .leg = -1};
    wb_run_opts ro = wb_run_opts_default();
    ro.time = 10.0;
    ro.on_sample = trace_sample;
    ro.user = &tr;
    wb_result r;
    wb_error err = {{0}};
    const int ok = wb_run(&d, &wb_engine_reference, &ro, &r, &err) == WB_OK;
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
        if (m > 1) rc = wb_plot_page(dir, "fig12_slip", 3 * PANEL_W, PANEL_H, 3, 1, draw_slip, &sp, perr);
        free(ms);
    }
    free(tr.t), free(tr.th1), free(tr.th2);
    for (int k = 0; k < 2; ++k) free(tr.N[k]), free(tr.vt[k]);
    return rc;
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

static int plot_diagrams(const char *dir, const char *name, const char *title, wb_sweep_point *const *pts,
                         const int *npts, const char *const *labels, int nser, wb_error *err)
{
    diagrams g = {title, pts, npts, labels, nser};
    return wb_plot_page(dir, name, 2 * PANEL_W, PANEL_H, 1, 1, draw_diagrams, &g, err);
}

int paper_plots(const wb_paper_plan *p, const paper_scenarios *s, const paper_measures *m, const paper_jobs *j,
                wb_error *err)
{
    /* k and c in units of 1e6, so that PLplot draws no axis exponent (it
     * sat on the axis label) */
    double kx[PAPER_NTREND];
    for (int i = 0; i < PAPER_NTREND; ++i) kx[i] = 1e-6 * paper_trend_k[i];
    int rc = plot_trend(p->out, "fig08_09_stiffness", "contact stiffness k [10#u6#d N/m#u1.5#d]", kx, m->kL, m->kT,
                        PAPER_NTREND, err);
    /* the hip's speed where the runs walked */
    double x[PAPER_NTREND], v[PAPER_NTREND];
    int n = 0;
    for (int i = 0; i < PAPER_NTREND; ++i)
        if (isfinite(m->cV[i])) x[n] = 1e-6 * paper_trend_c[i], v[n++] = m->cV[i];
    if (rc == WB_OK && n >= 2)
        rc = plot_one(p->out, "fig10_11_damping", "contact damping c [10#u6#d N s/m#u2.5#d]", "hip speed [m/s]", x, v,
                      n, err);
    if (rc == WB_OK) rc = plot_slip(p->out, &s->slip, err);

    char labk[PAPER_NK][32], labc[PAPER_NC][32], labm[PAPER_NMU][32];
    const char *lk[PAPER_NK], *lc[PAPER_NC], *lm[PAPER_NMU];
    for (int i = 0; i < PAPER_NK; ++i) {
        snprintf(labk[i], sizeof labk[i], "k = %g", paper_k[i]);
        lk[i] = labk[i];
    }
    for (int i = 0; i < PAPER_NC; ++i) {
        snprintf(labc[i], sizeof labc[i], "c = %g", paper_c[i]);
        lc[i] = labc[i];
    }
    for (int i = 0; i < PAPER_NMU; ++i) {
        snprintf(labm[i], sizeof labm[i], "mus/mud = %.1f/%.1f", paper_mu[i][0], paper_mu[i][1]);
        lm[i] = labm[i];
    }
    if (rc == WB_OK)
        rc = plot_diagrams(p->out, "fig13_stiffness", "slope diagrams, four k", j->gk, j->ngk, lk, PAPER_NK, err);
    if (rc == WB_OK)
        rc = plot_diagrams(p->out, "fig14_damping", "slope diagrams, three c", j->gc, j->ngc, lc, PAPER_NC, err);
    if (rc == WB_OK)
        rc = plot_diagrams(p->out, "fig15_friction", "slope diagrams, three friction pairs", j->gm, j->ngm, lm,
                           PAPER_NMU, err);
    return rc;
}
