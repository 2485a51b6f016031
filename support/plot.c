/* walkbench — plot pages as PNG and SVG (plot.h). */
#include "plot.h"

#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>

#include "walkbench/report.h"

static const PLINT PALETTE[WB_PLOT_NCOLOURS][3] = {
    {255, 255, 255}, {0, 0, 0},      {214, 39, 40},   {31, 119, 180},  {44, 160, 44},   {148, 103, 189},
    {255, 127, 14},  {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34},  {23, 190, 207}};

static void palette(void)
{
    PLINT r[WB_PLOT_NCOLOURS], g[WB_PLOT_NCOLOURS], b[WB_PLOT_NCOLOURS];
    for (int i = 0; i < WB_PLOT_NCOLOURS; ++i) {
        r[i] = PALETTE[i][0];
        g[i] = PALETTE[i][1];
        b[i] = PALETTE[i][2];
    }
    plscmap0(r, g, b, WB_PLOT_NCOLOURS);
}

int wb_plot_page(const char *dir, const char *name, int width, int height, int nx, int ny, wb_plot_draw draw,
                 void *user, wb_error *err)
{
    static const char *const dev[2] = {"pngcairo", "svgcairo"}, *const ext[2] = {"png", "svg"};
    for (int k = 0; k < 2; ++k) {
        char path[4200];
        snprintf(path, sizeof path, "%s/%s.%s", dir, name, ext[k]);
        wb_atomic a;
        if (wb_atomic_open(&a, path, err) != WB_OK) return WB_ERR_IO;
        /* PLplot writes through our stream (and closes it at plend), so
         * that every byte it writes is checked before the rename */
        plsdev(dev[k]);
        plsfile(a.f);
        plspage(0, 0, width, height, 0, 0);
        palette();
        plssub(nx, ny);
        plinit();
        draw(user);
        plend();
        if (!a.error && a.bytes == 0) { /* a driver that wrote nothing is no plot */
            wb_atomic_abort(&a);
            return wb_fail(err, WB_ERR_IO, "%s: PLplot's %s driver wrote nothing", path, dev[k]);
        }
        if (wb_atomic_commit(&a, err) != WB_OK) return WB_ERR_IO;
    }
    return WB_OK;
}

/* The column of t among bins over [t0, t0 + span], never below the last
 * one (a t out of order or NaN stays in it), so there are at most bins. */
static int column_of(double t, double t0, double span, int bins, int last)
{
    const double u = span > 0 ? (t - t0) / span * bins : 0;
    int k = u >= bins ? bins - 1 : u > 0 ? (int)u : 0; /* a NaN u is neither: 0 */
    return k > last ? k : last;
}

int wb_plot_decimate(int n, const double *t, const double *const *y, int ny, int bins, int *keep)
{
    if (n <= 0) return 0;
    if (bins < 1) bins = 1;
    if (n <= WB_PLOT_KEEP_MAX(ny, bins)) {
        for (int i = 0; i < n; ++i) keep[i] = i;
        return n;
    }
    const double t0 = t[0], span = t[n - 1] - t[0];
    int m = 0, col = 0;
    keep[m++] = 0;
    for (int i = 0; i < n;) {
        col = column_of(t[i], t0, span, bins, col);
        int j = i + 1;
        while (j < n && column_of(t[j], t0, span, bins, col) == col) ++j;
        /* samples i .. j-1 make this column: each array's extremes, in
         * increasing order after what is already kept */
        const int from = m;
        for (int c = 0; c < ny; ++c) {
            int lo = -1, hi = -1;
            for (int k = i; k < j; ++k) {
                const double v = y[c][k];
                if (isnan(v)) continue;
                if (lo < 0 || v < y[c][lo]) lo = k;
                if (hi < 0 || v > y[c][hi]) hi = k;
            }
            for (int e = 0; e < 2; ++e) {
                const int k = e ? hi : lo;
                if (k < 0) continue;
                int at = m++; /* insertion into keep[from .. m) */
                while (at > from && keep[at - 1] > k) keep[at] = keep[at - 1], --at;
                keep[at] = k;
            }
        }
        int w = from; /* drop repeats: an index that is both, or was kept */
        for (int r = from; r < m; ++r)
            if (keep[r] != keep[w - 1]) keep[w++] = keep[r];
        m = w;
        i = j;
    }
    if (keep[m - 1] != n - 1) keep[m++] = n - 1;
    return m;
}

void wb_plot_curve(int n, const double *t, const double *x, const double *y)
{
    /* the viewport's width in pixels: its extent in normalized device
     * coordinates times the page's width */
    PLFLT vx0, vx1, vy0, vy1, xp, yp;
    PLINT xleng, yleng, xoff, yoff;
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plgpage(&xp, &yp, &xleng, &yleng, &xoff, &yoff);
    const double px = (vx1 - vx0) * xleng;
    const int bins = px >= 1 && px < 1e6 ? (int)ceil(px) : 1;
    const double *ys[2] = {y, x};
    const int ny = t == x ? 1 : 2;
    const int cap = n < WB_PLOT_KEEP_MAX(ny, bins) ? n : WB_PLOT_KEEP_MAX(ny, bins);
    const size_t room = cap > 0 ? (size_t)cap : 1;
    int *keep = malloc(room * sizeof *keep);
    PLFLT *kx = malloc(room * sizeof *kx), *ky = malloc(room * sizeof *ky);
    if (keep && kx && ky) {
        const int m = wb_plot_decimate(n, t, ys, ny, bins, keep);
        for (int k = 0; k < m; ++k) kx[k] = x[keep[k]], ky[k] = y[keep[k]];
        plline(m, kx, ky);
    } else if (n > 0) {
        plline(n, x, y); /* without memory: the whole series */
    }
    free(keep);
    free(kx);
    free(ky);
}
