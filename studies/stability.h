/* walkbench — the gait's stability in each engine (`walkbench stability`).
 *
 * For each engine mode, at its documented dt (or the plan's): Table I's
 * period-one fixed point and its dominant Floquet multiplier with its
 * uncertainty (fixedpoint.h: central differences for the reference, least
 * squares on the slow manifold for a rough map), the walk back from the
 * four documented pushes (Prony), Table II's period-two fixed point, and
 * the period-doubling slope of Table I's gait: continuation along the
 * slope from 0.02 by WB_STAB_GAMMA_STEP, the doubling located by bisection
 * down to the precision the engine's map allows (continuation.h).  Each
 * mode is one unit of the journaled pool, so a study stopped and resumed
 * computes only the rest; stability.json, stability.md and stability.html
 * are written into the output folder, and the bench and the paper take the
 * JSON (--stability FILE) for a section of their reports.
 */
#ifndef WALKBENCH_STABILITY_H
#define WALKBENCH_STABILITY_H

#include "fixedpoint.h"
#include "walkbench/desc.h"
#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The slope's continuation: from the scenario's gamma to WB_STAB_GAMMA_TO by
 *  this step [rad] (the paper's doubling search's step). */
#define WB_STAB_GAMMA_STEP 0.005
#define WB_STAB_GAMMA_TO 0.12

/** One fixed point, as the report needs it. */
typedef struct wb_stab_fp {
    int converged, period, stable;
    int method;                 /**< wb_fp_method */
    double mod, u_mod;          /**< the dominant multiplier's modulus and its uncertainty */
    double re, im, u_re, u_im;  /**< the dominant multiplier (im >= 0) and its uncertainties */
    double step_length;         /**< [m], the orbit's mean */
    double noise;               /**< the map's roughness (0: not measured) */
    char why[160];              /**< no fixed point: why */
} wb_stab_fp;

/** One engine's stability. */
typedef struct wb_stability {
    char engine[32];
    double dt;                  /**< [s]; 0 adaptive */
    int have;                   /**< a result (0: its unit was lost) */
    wb_stab_fp t1, t2;          /**< Table I period 1, Table II period 2 */
    wb_push_response push[WB_NPUSH]; /**< from Table I's fixed point (none fitted if it has none) */
    int doubling_found;         /**< a period doubling of Table I's gait along the slope */
    double doubling;            /**< its slope [rad] (the bracket's middle), NaN if none */
    double doubling_lo, doubling_hi; /**< the bracket [rad] */
    int doubling_limited;       /**< the bracket is the map's precision (continuation.h) */
    double lost_at;             /**< the first slope without a fixed point [rad], NaN if none */
    double wall;                /**< wall-clock seconds of the study [s] */
} wb_stability;

/** The study of one engine, e at the description's dt (the descriptions
 *  carry the settings; t1 and t2 are Tables I and II).  Returns WB_OK
 *  (no fixed point and falls are results), or an error when a run could
 *  not be made. */
int wb_stability_of(const wb_desc *t1, const wb_desc *t2, const wb_engine_ops *e, wb_stability *out, wb_error *err);

/** The record as JSON (the journal's and stability.json's), and back;
 *  read returns 0, or -1 when o is not such a record. */
struct cJSON *wb_stability_json(const wb_stability *s);
int wb_stability_read(const struct cJSON *o, wb_stability *s);

/** Reads a stability.json: *out (malloc'ed) and *n.  WB_ERR_INPUT naming
 *  the file and what is wrong. */
int wb_stability_load(const char *path, wb_stability **out, int *n, wb_error *err);

/** The section "Gait stability" of a report: a table of the records
 *  against the reference's (the record named "reference" among them, if
 *  any) and the text that reads it. */
struct wb_doc;
void wb_stability_section(struct wb_doc *d, int level, const wb_stability *s, int n, const char *source);

/** `walkbench stability`'s plan. */
typedef struct wb_stability_plan {
    const wb_desc *t1, *t2;     /**< Tables I and II, with the plan's settings */
    const wb_engine_ops *const *engines;
    int nengines;
    double dt;                  /**< > 0: every fixed-step engine at this dt */
    int jobs;
    const char *out;
    int resume, progress;
    double unit_timeout;
} wb_stability_plan;

/** Runs the plan on the journaled pool and writes stability.json, .md and
 *  .html into plan->out.  Returns WB_OK, or the pool's error (stopped,
 *  lost, input, I/O) with the message in err. */
int wb_stability_run(const wb_stability_plan *p, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
