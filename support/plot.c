/* walkbench — plot pages as PNG and SVG (plot.h). */
#include "plot.h"

#include <plplot.h>
#include <stdio.h>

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
