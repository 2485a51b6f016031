/* walkbench — the benchmark's plots, drawn by PLplot (harness.h).
 *
 * Every plot is a page of support/plot.h, written as PNG and SVG.  Per
 * scenario: the leg angles over two strides and the
 * phase portrait of leg 1, each engine at its documented dt over the
 * reference; the normal and friction force of leg 1's foot over one step
 * (the paper's Figs. 5-6); the error against dt; and the error against
 * the cost (wall time per simulated second).  Each trajectory's curve is
 * drawn at its panel's resolution (wb_plot_curve: a pixel column's least
 * and greatest sample), so a heel strike's force spike is drawn exactly.
 */
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness_internal.h"
#include "plot.h"

typedef struct plot_ctx {
    const wb_bench_plan *plan;
    const wb_bench_row *rows;
    int nrows, s;
    const wb_bench_row *ref;      /* the reference's row of this scenario */
    const wb_bench_row *def[32];  /* each other engine's documented-dt row */
    int ndef;
    int maxtraj;                  /* the longest kept trajectory among them */
} plot_ctx;

typedef void (*draw_fn)(const plot_ctx *c);

/* A page's drawing: fn on the scenario's context. */
typedef struct page {
    const plot_ctx *c;
    draw_fn fn;
} page;

static void draw_page(void *user)
{
    const page *pg = user;
    pg->fn(pg->c);
}

/* The colour of engine e's curves. */
static int colour(int e) { return 2 + e % (WB_PLOT_NCOLOURS - 2); }

/* The window of two strides: from the latest heel strike of leg 1 that
 * leaves two strides (four steps) inside the kept trajectory. */
static int window(const wb_bench_row *r, double span, double *t0)
{
    if (!r->ntraj) return 0;
    const double tend = r->traj[(size_t)(r->ntraj - 1) * WB_TRAJ_COLS + WB_TRAJ_T];
    const double tbeg = r->traj[WB_TRAJ_T];
    for (int k = r->nstrikes - 1; k >= 0; --k)
        if (r->strike_leg[k] == 0 && r->strike_t[k] >= tbeg && r->strike_t[k] + span <= tend + 1e-9) {
            *t0 = r->strike_t[k];
            return 1;
        }
    return 0;
}

/* Column col of r within [t0, t0 + span), time shifted to start at 0
 * (x and y hold r->ntraj). */
static int series(const wb_bench_row *r, double t0, double span, int col, PLFLT *x, PLFLT *y)
{
    int n = 0;
    for (int i = 0; i < r->ntraj; ++i) {
        const double *row = r->traj + (size_t)i * WB_TRAJ_COLS;
        if (row[WB_TRAJ_T] < t0 || row[WB_TRAJ_T] >= t0 + span) continue;
        x[n] = row[WB_TRAJ_T] - t0;
        y[n++] = col < 0 ? 0 : row[col];
    }
    return n;
}

/* k arrays for a panel's series, each as long as the longest kept
 * trajectory (NULL without memory; the caller frees the first). */
static int scratch(const plot_ctx *c, int k, PLFLT **a)
{
    const size_t n = c->maxtraj > 0 ? (size_t)c->maxtraj : 1;
    PLFLT *p = malloc((size_t)k * n * sizeof *p);
    for (int i = 0; i < k; ++i) a[i] = p ? p + (size_t)i * n : NULL;
    return p != NULL;
}

static double stride_span(const wb_bench_row *r) { return 4.0 * r->step_period; }

static void panel_limits(const PLFLT *v, int n, PLFLT *lo, PLFLT *hi)
{
    for (int i = 0; i < n; ++i) {
        if (v[i] < *lo) *lo = v[i];
        if (v[i] > *hi) *hi = v[i];
    }
}

/* The reference's curve (xr, yr) over its times tr, thick in black, and
 * engine e's (x, y) over t in its colour (in the current line style), each
 * at the panel's resolution (wb_plot_curve). */
static void against_reference(int nr, const PLFLT *tr, const PLFLT *xr, const PLFLT *yr, int n, const PLFLT *t,
                              const PLFLT *x, const PLFLT *y, int e)
{
    plwidth(2.5);
    plcol0(1);
    wb_plot_curve(nr, tr, xr, yr);
    plwidth(1.2);
    plcol0(colour(e));
    wb_plot_curve(n, t, x, y);
}

/* What engine e's panel shows: two of the reference's strides (2 s when
 * it has none), from *t0 in the engine's run and *tr0 in the reference's;
 * whether both have them. */
static int engine_window(const plot_ctx *c, int e, double *span, double *t0, double *tr0)
{
    *span = isfinite(c->ref->step_period) ? stride_span(c->ref) : 2.0;
    return window(c->def[e], *span, t0) && window(c->ref, *span, tr0);
}

/* One panel per engine: reference in black, the engine in colour. */
static void draw_angles(const plot_ctx *c)
{
    PLFLT *a[4];
    if (!scratch(c, 4, a)) return;
    PLFLT *x = a[0], *y = a[1], *xr = a[2], *yr = a[3];
    plschr(0, 0.8);
    for (int e = 0; e < c->ndef; ++e) {
        const wb_bench_row *r = c->def[e];
        double t0, tr0, span;
        const int have = engine_window(c, e, &span, &t0, &tr0);
        plcol0(1);
        plenv(0, span, -0.8, 0.8, 0, 0);
        pllab("t [s]", "leg angles [rad]", r->engine);
        if (!have) {
            plptex(span / 2, 0, 1, 0, 0.5, r->verdict == WB_WALKS ? "no full strides" : "did not walk");
            continue;
        }
        for (int leg = 0; leg < 2; ++leg) {
            const int col = leg ? WB_TRAJ_TH2 : WB_TRAJ_TH1;
            const int nr = series(c->ref, tr0, span, col, xr, yr);
            const int n = series(r, t0, span, col, x, y);
            pllsty(leg ? 2 : 1);
            against_reference(nr, xr, xr, yr, n, x, x, y, e);
        }
        pllsty(1);
        plwidth(1);
    }
    free(a[0]);
}

static void draw_phase(const plot_ctx *c)
{
    PLFLT *a[6];
    if (!scratch(c, 6, a)) return;
    PLFLT *x = a[0], *y = a[1], *w = a[2], *xr = a[3], *yr = a[4], *wr = a[5];
    plschr(0, 0.8);
    for (int e = 0; e < c->ndef; ++e) {
        const wb_bench_row *r = c->def[e];
        double t0, tr0, span;
        const int have = engine_window(c, e, &span, &t0, &tr0);
        int n = 0, nr = 0;
        PLFLT lo = -0.5, hi = 0.5, wlo = -2.5, whi = 2.5;
        if (have) {
            nr = series(c->ref, tr0, span, WB_TRAJ_TH1, xr, yr);
            series(c->ref, tr0, span, WB_TRAJ_W1, xr, wr);
            n = series(r, t0, span, WB_TRAJ_TH1, x, y);
            series(r, t0, span, WB_TRAJ_W1, x, w);
            panel_limits(yr, nr, &lo, &hi);
            panel_limits(wr, nr, &wlo, &whi);
        }
        plcol0(1);
        plenv(lo, hi, wlo, whi, 0, 0);
        pllab("theta1 [rad]", "omega1 [rad/s]", r->engine);
        if (!have) {
            plptex((lo + hi) / 2, 0, 1, 0, 0.5, "did not walk");
            continue;
        }
        against_reference(nr, xr, yr, wr, n, x, y, w, e); /* theta and omega over time */
        plwidth(1);
    }
    free(a[0]);
}

/* Leg 1's foot over one step from its heel strike: N solid, f dashed. */
static void draw_forces(const plot_ctx *c)
{
    PLFLT *a[4];
    if (!scratch(c, 4, a)) return;
    PLFLT *x = a[0], *y = a[1], *xr = a[2], *yr = a[3];
    plschr(0, 0.8);
    const double span = isfinite(c->ref->step_period) ? 2.0 * c->ref->step_period : 1.0;
    for (int e = 0; e < c->ndef; ++e) {

        const wb_bench_row *r = c->def[e];
        double t0, tr0;
        const int have = window(r, span, &t0) && window(c->ref, span, &tr0);
        const double top = 1.15 * fmax(c->ref->peak_normal, isfinite(r->peak_normal) ? r->peak_normal : 0);
        plcol0(1);
        plenv(0, span / 2, -0.6 * top, isfinite(top) && top > 0 ? top : 100, 0, 0);
        pllab("t after heel strike [s]", "N, f of foot 1 [N]", r->engine);
        if (!have) {
            plptex(span / 4, 0, 1, 0, 0.5, "did not walk");
            continue;
        }
        for (int k = 0; k < 2; ++k) {
            const int col = k ? WB_TRAJ_F1 : WB_TRAJ_N1;
            const int nr = series(c->ref, tr0, span / 2, col, xr, yr);
            const int n = series(r, t0, span / 2, col, x, y);
            pllsty(k ? 2 : 1);
            against_reference(nr, xr, xr, yr, n, x, x, y, e);
        }
        pllsty(1);
        plwidth(1);
    }
    free(a[0]);
}

/* |error| = max of the step length's and period's relative errors. */
static double gait_error(const wb_bench_row *r)
{
    if (r->verdict != WB_WALKS) return NAN;
    return fmax(fabs(r->err_length), fabs(r->err_period));
}

static void draw_error(const plot_ctx *c, int against_wall)
{
    static PLFLT x[64], y[64];
    plschr(0, 0.9);
    PLFLT xlo = 1e30, xhi = -1e30;
    for (int k = 0; k < c->nrows; ++k) {
        const wb_bench_row *r = &c->rows[k];
        if (strcmp(r->scenario, c->plan->scenarios[c->s]) || r->dt <= 0) continue;
        const double v = against_wall ? r->wall_time / fmax(r->sim_time, 1e-9) : r->dt;
        if (v > 0 && isfinite(v)) {
            xlo = fmin(xlo, log10(v));
            xhi = fmax(xhi, log10(v));
        }
    }
    if (!(xhi > xlo)) xlo = -6, xhi = -2;

    plcol0(1);
    plenv(xlo - 0.1, xhi + 0.1, -5, 0.5, 0, against_wall ? 30 : 30);
    pllab(against_wall ? "wall time per simulated second [s]" : "time step dt [s]",
          "max |rel. error| of step length, period", c->plan->scenarios[c->s]);
    /* the 1 % and 5 % bars */
    const PLFLT bx[2] = {xlo - 0.1, xhi + 0.1}, b1[2] = {-2, -2}, b5[2] = {log10(0.05), log10(0.05)};
    pllsty(3);
    plline(2, bx, b1);
    plline(2, bx, b5);
    pllsty(1);
    for (int e = 0; e < c->ndef; ++e) {
        int n = 0;
        for (int k = 0; k < c->nrows && n < 64; ++k) {
            const wb_bench_row *r = &c->rows[k];
            if (strcmp(r->scenario, c->plan->scenarios[c->s]) || strcmp(r->engine, c->def[e]->engine)) continue;
            const double err = gait_error(r);
            if (!(err > 0)) continue;
            x[n] = log10(against_wall ? r->wall_time / r->sim_time : r->dt);
            y[n++] = log10(fmax(err, 1e-5));
        }
        /* ladder order is by dt; against the wall time it is also sorted */
        plcol0(colour(e));
        plwidth(2);
        plline(n, x, y);
        plpoin(n, x, y, 17);
        plptex(xhi + 0.05, -4.75 + 0.3 * e, 1, 0, 1.0, c->def[e]->engine);
    }
    plwidth(1);
}

static void draw_error_dt(const plot_ctx *c) { draw_error(c, 0); }
static void draw_error_wall(const plot_ctx *c) { draw_error(c, 1); }

int wb_bench_plots(const wb_bench_plan *plan, const wb_bench_row *rows, int nrows, int s,
                   char names[][64], int *nnames, wb_error *err)
{
    plot_ctx c = {plan, rows, nrows, s, NULL, {0}, 0, 0};
    for (int k = 0; k < nrows; ++k) {
        const wb_bench_row *r = &rows[k];
        if (strcmp(r->scenario, plan->scenarios[s]) || !wb_bench_drawn(r)) continue;
        if (!strcmp(r->engine, "reference"))
            c.ref = r;
        else if (c.ndef < 32)
            c.def[c.ndef++] = r;
        else
            continue;
        if (r->ntraj > c.maxtraj) c.maxtraj = r->ntraj;
    }
    *nnames = 0;
    if (!c.ref || c.ndef == 0) return WB_OK;
    char base[64];
    const char *slash = strrchr(plan->scenarios[s], '/');
    snprintf(base, sizeof base, "%s", slash ? slash + 1 : plan->scenarios[s]);
    char *dot = strrchr(base, '.');
    if (dot) *dot = '\0';
    const int nx = c.ndef > 4 ? 4 : c.ndef, ny = (c.ndef + nx - 1) / nx;
    struct { const char *suffix; draw_fn fn; int grid; } plots[] = {
        {"angles", draw_angles, 1}, {"phase", draw_phase, 1}, {"forces", draw_forces, 1},
        {"error_dt", draw_error_dt, 0}, {"error_wall", draw_error_wall, 0}};
    for (size_t p = 0; p < sizeof plots / sizeof plots[0]; ++p) {
        snprintf(names[*nnames], 64, "%.40s_%s", base, plots[p].suffix);
        page pg = {&c, plots[p].fn};
        const int rc = plots[p].grid
                           ? wb_plot_page(plan->out, names[*nnames], 360 * nx, 280 * ny, nx, ny, draw_page, &pg, err)
                           : wb_plot_page(plan->out, names[*nnames], 900, 560, 1, 1, draw_page, &pg, err);
        if (rc != WB_OK) return rc;
        (*nnames)++;
    }
    return WB_OK;
}
