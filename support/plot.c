/* walkbench — plot pages as PNG and SVG (plot.h). */
#include "plot.h"

#include <errno.h>
#include <plplot.h>
#include <stdio.h>
#include <string.h>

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
    int rc = WB_OK;
    for (int k = 0; k < 2; ++k) {
        char path[4200], tmp[4300];
        snprintf(path, sizeof path, "%s/%s.%s", dir, name, ext[k]);
        snprintf(tmp, sizeof tmp, "%s.tmp", path);
        plsdev(dev[k]);
        plsfnam(tmp);
        plspage(0, 0, width, height, 0, 0);
        palette();
        plssub(nx, ny);
        plinit();
        draw(user);
        plend();
        if (rename(tmp, path) != 0 && rc == WB_OK)
            rc = wb_fail(err, WB_ERR_IO, "%s: cannot rename into place: %s", path, strerror(errno));
    }
    return rc;
}
