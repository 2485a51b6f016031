/* walkbench — plot pages, drawn once by PLplot and written as PNG and SVG.
 *
 * The benchmark's plots, the paper's figures and the sweep's diagram are
 * each one page of panels drawn by a callback; the page is drawn twice,
 * through PLplot's pngcairo and svgcairo drivers, the PNG for the
 * Markdown reports and the SVG to inline in the HTML ones.  Every page
 * uses one colour map 0 (below), so a colour index means the same in
 * every plot of the project.  A long series is drawn at the resolution
 * of its panel (wb_plot_decimate, wb_plot_curve): a column of pixels shows
 * a sample's least and greatest value, not the hundred samples between.
 */
#ifndef WALKBENCH_PLOT_H
#define WALKBENCH_PLOT_H

#include "walkbench/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Colour map 0 of every page: 0 the white background, 1 black (axes,
 *  labels, the reference's curves), 2 .. WB_PLOT_NCOLOURS - 1 the series
 *  in turn (red, blue, green, purple, orange, brown, pink, grey, olive,
 *  cyan).  A series s takes 2 + s % (WB_PLOT_NCOLOURS - 2). */
enum { WB_PLOT_NCOLOURS = 12 };

/** Draws one page with PLplot calls (plenv, plline, ... ; plinit and
 *  plend are the page's business, not the callback's). */
typedef void (*wb_plot_draw)(void *user);

/** Draws a page of nx by ny panels (plssub), width by height pixels, with
 *  draw(user) into dir/name.png and dir/name.svg, each written by PLplot
 *  through a wb_atomic (walkbench/report.h): renamed into place only when
 *  every byte reached the disk, so that no half-written plot ever has the
 *  final name.  Returns WB_OK, or WB_ERR_IO when a file could not be
 *  written (its temporary removed; the message in err, nullable, names
 *  the file and the system's reason). */
int wb_plot_page(const char *dir, const char *name, int width, int height, int nx, int ny, wb_plot_draw draw,
                 void *user, wb_error *err);

/** The most samples wb_plot_decimate keeps of ny value arrays at `bins`
 *  columns: a least and a greatest value per array and column, and the
 *  series' two ends. */
#define WB_PLOT_KEEP_MAX(ny, bins) (2 * (ny) * (bins) + 2)

/** The samples of a long series that a plot `bins` pixel columns wide can
 *  show.  The n samples are at t[i] (non-decreasing: time, or the x of a
 *  curve y(x)), with values y[c][i] for each of the ny arrays; the range
 *  t[0] .. t[n-1] is cut into `bins` equal columns, and in each column,
 *  for each array, the sample of its least and the sample of its greatest
 *  value are kept (the first of equal ones; NaN is never an extreme), with
 *  the series' first and last sample.  So every extreme a column holds --
 *  the spike of a contact force at heel strike, a curve's peak -- is drawn
 *  at its own value and time, and the line between two kept samples of a
 *  column stays within the span that column shows anyway.  Writes the kept
 *  samples' indices in increasing order to keep (room for
 *  WB_PLOT_KEEP_MAX(ny, bins), or n if less) and returns their number;
 *  a series of no more than WB_PLOT_KEEP_MAX(ny, bins) samples is kept
 *  whole (0, 1, ..., n - 1). */
int wb_plot_decimate(int n, const double *t, const double *const *y, int ny, int bins, int *keep);

/** plline(n, x, y) at what the current viewport (plenv's, or plvpor's)
 *  can show: the samples wb_plot_decimate keeps, at one column per pixel
 *  of the viewport's width, of x and y over t (t == x: a curve y(x) over
 *  its x, so only y is binned; otherwise a curve (x, y) traced over time
 *  t, both binned).  Every plot of a long series draws it through this. */
void wb_plot_curve(int n, const double *t, const double *x, const double *y);

#ifdef __cplusplus
}
#endif
#endif
