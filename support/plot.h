/* walkbench — plot pages, drawn once by PLplot and written as PNG and SVG.
 *
 * The benchmark's plots, the paper's figures and the sweep's diagram are
 * each one page of panels drawn by a callback; the page is drawn twice,
 * through PLplot's pngcairo and svgcairo drivers, the PNG for the
 * Markdown reports and the SVG to inline in the HTML ones.  Every page
 * uses one colour map 0 (below), so a colour index means the same in
 * every plot of the project.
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

#ifdef __cplusplus
}
#endif
#endif
