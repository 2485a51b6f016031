/* walkbench — the walker animated, as a self-contained piece of HTML.
 *
 * `walkbench run --out DIR` writes DIR/walker.html and `walkbench bench`
 * puts one animation per scenario into report.html: the walker on its
 * ramp (the ramp at slope gamma; each leg from the hip to its foot's
 * centre, the round foot as a circle of radius r; the contact force at
 * each foot as an arrow (f, N) from the foot's lowest point), one panel
 * per run side by side on a shared clock, with play/pause, a speed and a
 * time slider.  Inline JavaScript draws each panel on a canvas from the
 * embedded data; nothing is fetched.  No element has an id (a report may
 * hold several animations and many inlined SVGs).
 *
 * The data are the runs' trajectories decimated to WB_ANIM_FPS frames a
 * second: a sample is kept when it is the first at or after a frame time
 * k / WB_ANIM_FPS (so every frame is a sample of the trajectory, at its
 * own time, not an interpolation).  They are embedded as
 *   <script type="application/json" class="wb-anim-data">{...}</script>
 * with "gamma" [rad], "legs" [{"l", "r"} x 2] [m], "weight" [N] (the
 * walker's, for the force scale), "fps", and "tracks": [{"name", "t",
 * "x0", "y0", "th1", "th2", "N1", "f1", "N2", "f2"}], each an array over
 * the frames (s, m, rad, N), t to 1e-6 s, positions to 1e-5 m, angles to
 * 1e-5 rad, forces to 1e-3 N.
 */
#ifndef WALKBENCH_ANIM_H
#define WALKBENCH_ANIM_H

#include "textbuf.h"
#include "walkbench/desc.h"
#include "walkbench/run.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Frames per second of the animations' data. */
#define WB_ANIM_FPS 50

/** The columns of one frame: time [s], hip position [m], leg angles [rad],
 *  each foot's normal and friction force [N]. */
enum { WB_ANIM_T, WB_ANIM_X0, WB_ANIM_Y0, WB_ANIM_TH1, WB_ANIM_TH2, WB_ANIM_N1, WB_ANIM_F1, WB_ANIM_N2,
       WB_ANIM_F2, WB_ANIM_COLS };

/** One run's frames. */
typedef struct wb_anim_track {
    char name[48];    /**< the panel's title (the engine) */
    double span;      /**< keep only the last span seconds (0: all) */
    int n, cap;
    double *v;        /**< n frames of WB_ANIM_COLS (owned) */
    long frame;       /**< the frame index k of the last frame kept */
} wb_anim_track;

/** An empty track named name, keeping the last span seconds (0: all). */
void wb_anim_track_init(wb_anim_track *t, const char *name, double span);

/** Offers one trajectory sample (WB_ANIM_COLS values); kept when it is the
 *  first at or after a new frame time. */
void wb_anim_track_add(wb_anim_track *t, const double row[WB_ANIM_COLS]);

/** The same from a run's sample; samples at events are not frames. */
void wb_anim_track_sample(wb_anim_track *t, const wb_sample *s);

void wb_anim_track_free(wb_anim_track *t);

/** Appends the animation of the n tracks of a walker d (its geometry and
 *  slope) to html: controls, panels, data and script; autoplay starts it
 *  playing. */
void wb_anim_html(wb_text *html, const wb_desc *d, const wb_anim_track *tracks, int n, int autoplay);

/** Writes a page holding the animation alone to path, atomically. */
int wb_anim_page(const char *path, const char *title, const wb_desc *d, const wb_anim_track *tracks, int n,
                 wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
