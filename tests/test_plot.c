/* Tests of the plots' decimation (support/plot.c): a long series is drawn
 * at the resolution of its panel, a least and a greatest value per pixel
 * column, so that a figure of 20 panels of 2000 samples each is not 7.9 MB
 * of SVG -- and the decimation must not lose what the figure shows: the
 * spike of a contact force at heel strike (the bench's Figs. 5-6 panels),
 * a curve's peak, its ends. */
#include "test_util.h"

#include <math.h>
#include <plplot.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "plot.h"
#include "walkbench/report.h"

enum { N = 100000, BINS = 200 };

/* A contact force over time, as the bench plots it: zero in swing, a hump
 * in stance, a one-sample spike at each heel strike and a small chatter
 * (a deterministic hash, not a random draw, so every run is the same). */
static void force_series(double *t, double *y, int n)
{
    for (int i = 0; i < n; ++i) {
        t[i] = 1e-4 * i;
        const double phase = fmod(t[i], 1.0);
        const unsigned h = (unsigned)i * 2654435761u;
        y[i] = phase < 0.5 ? 100 * sin(2 * M_PI * phase) + 1e-3 * (double)(h % 1000) : 0;
        if (i % 10000 == 17) y[i] = 500 + i / 1000.0; /* the strikes, each higher than the last */
    }
    y[74321] = -80; /* and one dip below everything */
}

/* Every column's least and greatest value among the kept samples are the
 * column's own (1 if so). */
static int columns_keep_extremes(const double *t, const double *y, int n, const int *keep, int m, int bins)
{
    const double span = t[n - 1] - t[0];
    double *lo = malloc(2 * (size_t)bins * sizeof *lo), *hi = lo + bins;
    double *klo = malloc(2 * (size_t)bins * sizeof *klo), *khi = klo + bins;
    for (int b = 0; b < bins; ++b) lo[b] = klo[b] = INFINITY, hi[b] = khi[b] = -INFINITY;
    for (int i = 0; i < n; ++i) {
        int b = (int)((t[i] - t[0]) / span * bins);
        if (b >= bins) b = bins - 1;
        lo[b] = fmin(lo[b], y[i]), hi[b] = fmax(hi[b], y[i]);
    }
    for (int k = 0; k < m; ++k) {
        const int i = keep[k];
        int b = (int)((t[i] - t[0]) / span * bins);
        if (b >= bins) b = bins - 1;
        klo[b] = fmin(klo[b], y[i]), khi[b] = fmax(khi[b], y[i]);
    }
    int ok = 1;
    for (int b = 0; b < bins; ++b) ok &= lo[b] == klo[b] && hi[b] == khi[b];
    free(lo);
    free(klo);
    return ok;
}

/* A long series comes down to the bound, in order, its ends kept, and
 * every pixel column still shows its whole span: the global extremes (a
 * spike of one sample, a dip of one) at their own index, so at their own
 * value and time.  A decimation that sampled every k-th point would miss
 * the one-sample spikes; one that kept each column's first and last too
 * would pass the bound by twice. */
static void long_series_keeps_extremes_and_ends_within_the_bound(void **state)
{
    (void)state;
    double *t = malloc(N * sizeof *t), *y = malloc(N * sizeof *y);
    int *keep = malloc(WB_PLOT_KEEP_MAX(1, BINS) * sizeof *keep);
    force_series(t, y, N);
    const double *ys[1] = {y};
    const int m = wb_plot_decimate(N, t, ys, 1, BINS, keep);
    assert_true(m <= WB_PLOT_KEEP_MAX(1, BINS));
    assert_true(m >= BINS); /* each column holds samples: at least one each */
    for (int k = 1; k < m; ++k) assert_true(keep[k] > keep[k - 1]);
    assert_int_equal(keep[0], 0);
    assert_int_equal(keep[m - 1], N - 1);
    /* the global extremes: the last strike's spike and the dip, exactly */
    int imax = 0, imin = 0;
    for (int i = 0; i < N; ++i) {
        if (y[i] > y[imax]) imax = i;
        if (y[i] < y[imin]) imin = i;
    }
    assert_int_equal(imax, 90017);
    assert_int_equal(imin, 74321);
    int has_max = 0, has_min = 0;
    for (int k = 0; k < m; ++k) has_max |= keep[k] == imax, has_min |= keep[k] == imin;
    assert_true(has_max);
    assert_true(has_min);
    /* every strike, not only the highest: each is its column's maximum */
    for (int s = 17; s < N; s += 10000) {
        int kept = 0;
        for (int k = 0; k < m; ++k) kept |= keep[k] == s;
        assert_true(kept);
    }
    assert_true(columns_keep_extremes(t, y, N, keep, m, BINS));
    free(t);
    free(y);
    free(keep);
}

/* The ends are kept even where they are no extreme of their column: a
 * sine started and ended mid-swing (a decimation that kept only extremes
 * would start the curve late and end it early). */
static void ends_are_kept_where_they_are_no_extreme(void **state)
{
    (void)state;
    double *t = malloc(N * sizeof *t), *y = malloc(N * sizeof *y);
    int *keep = malloc(WB_PLOT_KEEP_MAX(1, 10) * sizeof *keep);
    for (int i = 0; i < N; ++i) t[i] = i, y[i] = sin(0.3 + 1e-3 * i); /* 1.6 periods a column */
    const double *ys[1] = {y};
    const int m = wb_plot_decimate(N, t, ys, 1, 10, keep);
    assert_true(m <= WB_PLOT_KEEP_MAX(1, 10));
    assert_int_equal(keep[0], 0);
    assert_int_equal(keep[m - 1], N - 1);
    assert_true(columns_keep_extremes(t, y, N, keep, m, 10));
    free(t);
    free(y);
    free(keep);
}

/* A series no longer than the bound is drawn as it is, sample for sample;
 * one sample more, and it is decimated (so the bound is the threshold,
 * not some other number). */
static void short_series_is_kept_whole(void **state)
{
    (void)state;
    enum { B = 50, M = WB_PLOT_KEEP_MAX(1, B) };
    double t[M + 1], y[M + 1];
    int keep[M + 1];
    for (int i = 0; i <= M; ++i) t[i] = i, y[i] = (i * 37) % 11; /* jagged: few samples are extremes */
    const double *ys[1] = {y};
    assert_int_equal(wb_plot_decimate(M, t, ys, 1, B, keep), M);
    for (int i = 0; i < M; ++i) assert_int_equal(keep[i], i);
    const int m = wb_plot_decimate(M + 1, t, ys, 1, B, keep);
    assert_true(m < M + 1);
    assert_true(m <= M);
    assert_int_equal(wb_plot_decimate(0, t, ys, 1, B, keep), 0);
    assert_int_equal(wb_plot_decimate(1, t, ys, 1, B, keep), 1);
}

/* A curve traced over time (the phase portrait: theta against omega)
 * keeps each column's extremes of both coordinates, within 2 * 2 * bins
 * + 2; NaN is never an extreme, and times out of order or NaN do not
 * break the bound. */
static void both_coordinates_and_bad_times(void **state)
{
    (void)state;
    double *t = malloc(N * sizeof *t), *a = malloc(N * sizeof *a), *b = malloc(N * sizeof *b);
    int *keep = malloc(WB_PLOT_KEEP_MAX(2, BINS) * sizeof *keep);
    for (int i = 0; i < N; ++i) t[i] = 1e-3 * i, a[i] = sin(1e-3 * i), b[i] = cos(3e-3 * i);
    b[500] = 7; /* omega's jump at a heel strike */
    const double *ys[2] = {a, b};
    int m = wb_plot_decimate(N, t, ys, 2, BINS, keep);
    assert_true(m <= WB_PLOT_KEEP_MAX(2, BINS));
    assert_true(columns_keep_extremes(t, a, N, keep, m, BINS));
    assert_true(columns_keep_extremes(t, b, N, keep, m, BINS));
    /* NaN values and times: the bound holds, and no NaN value is kept --
     * samples 1000 .. 1999 are two whole columns of NaN */
    for (int i = 1000; i < 2000; ++i) a[i] = b[i] = NAN;
    t[30000] = NAN;
    t[40000] = 0; /* back in time */
    m = wb_plot_decimate(N, t, ys, 2, BINS, keep);
    assert_true(m <= WB_PLOT_KEEP_MAX(2, BINS));
    for (int k = 1; k < m; ++k) assert_true(keep[k] > keep[k - 1]);
    for (int k = 0; k < m; ++k) assert_false(keep[k] >= 1000 && keep[k] < 2000);
    free(t);
    free(a);
    free(b);
    free(keep);
}

/* ---- through PLplot: the figure shows what the whole series showed ---------- */

typedef struct page_data {
    const double *t, *y;
    int n, decimated;
} page_data;

static void draw_series(void *user)
{
    const page_data *p = user;
    plcol0(1);
    plenv(0, 10, -100, 600, 0, 0);
    plcol0(2); /* red: the curve's colour, for the reading below */
    if (p->decimated) wb_plot_curve(p->n, p->t, p->t, p->y);
    else plline(p->n, p->t, p->y);
}

/* The points and the extent of the red curve in an SVG PLplot wrote. */
static void red_curve(const char *svg, int *points, double *lo, double *hi)
{
    *points = 0;
    *lo = INFINITY, *hi = -INFINITY;
    for (const char *p = svg; (p = strstr(p, "stroke:rgb(83.921569%,15.294118%,15.686275%)"));) {
        const char *d = strstr(p, " d=\""), *end = d ? strchr(d + 4, '"') : NULL;
        if (!end) break;
        int coord = 0;
        for (const char *q = d + 4; q < end;) {
            char *e;
            const double v = strtod(q, &e);
            if (e == q) {
                ++q;
                continue;
            }
            if (coord++ % 2) { /* y, in the page's pixels */
                *lo = fmin(*lo, v), *hi = fmax(*hi, v);
                ++*points;
            }
            q = e;
        }
        p = end;
    }
}

/* wb_plot_curve draws a 100000-sample series in no more points than the
 * viewport has columns allow, and the curve reaches the same top and
 * bottom pixel as the whole series drawn by plline: the spike and the dip
 * survive in the figure itself. */
static void curve_in_a_figure_keeps_its_extent(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_plot_XXXXXX";
    assert_non_null(mkdtemp(dir));
    double *t = malloc(N * sizeof *t), *y = malloc(N * sizeof *y);
    force_series(t, y, N);
    wb_error err = {{0}};
    enum { W = 500 };
    int pts[2];
    double lo[2], hi[2];
    for (int k = 0; k < 2; ++k) {
        page_data p = {t, y, N, k};
        assert_int_equal(wb_plot_page(dir, k ? "decimated" : "whole", W, 300, 1, 1, draw_series, &p, &err), WB_OK);
        char path[1100];
        snprintf(path, sizeof path, "%s/%s.svg", dir, k ? "decimated" : "whole");
        char *svg = wb_read_file(path, NULL);
        assert_non_null(svg);
        red_curve(svg, &pts[k], &lo[k], &hi[k]);
        free(svg);
    }
    /* PLplot drops the samples that fall on the same device unit as the one
     * before, and still draws tens of thousands: 46125 with this cairo */
    assert_true(pts[0] > 10 * pts[1]);
    assert_true(pts[1] <= WB_PLOT_KEEP_MAX(1, W) + 10); /* a viewport narrower than the page */
    assert_true(pts[1] > 100);
    assert_true(lo[0] == lo[1]);
    assert_true(hi[0] == hi[1]);
    free(t);
    free(y);
    remove_tree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(long_series_keeps_extremes_and_ends_within_the_bound),
        cmocka_unit_test(ends_are_kept_where_they_are_no_extreme),
        cmocka_unit_test(short_series_is_kept_whole),
        cmocka_unit_test(both_coordinates_and_bad_times),
        cmocka_unit_test(curve_in_a_figure_keeps_its_extent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
