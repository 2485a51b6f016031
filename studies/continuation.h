/* walkbench — continuation of a periodic gait along one scenario key, and
 * the bifurcations met on the way (`walkbench fixedpoint --vary`, the
 * doubling slopes of `walkbench paper`).
 *
 * Natural-parameter continuation: the key takes the values of a wb_vary in
 * turn, each fixed point solved by Newton (wb_fp_solve) from the previous
 * value's one.  The criterion for a bifurcation between two values is one
 * number: how many Floquet multipliers lie outside the unit circle.  It
 * changes by one when a real multiplier crosses -1 (a period doubling) or
 * +1 (a fold), by two when a complex pair crosses (a Neimark-Sacker
 * bifurcation), and not at all when two multipliers meet on the real axis
 * and part again (inside the circle or outside it) -- which a count of the
 * real multipliers beyond -1 alone would take for two doublings, and a look
 * at the dominant multiplier alone would miss behind a larger one.  The
 * change is located by bisection on the key, WB_CONT_BISECTIONS halvings of
 * the interval (more with an engine's sensitivities: wb_cont_bisections),
 * each midpoint a Newton solve from the lower side's fixed
 * point; what crossed is read off which class of multiplier (real below
 * -1, real above +1, complex) changed its count across the final bracket.
 */
#ifndef WALKBENCH_CONTINUATION_H
#define WALKBENCH_CONTINUATION_H

#include "fixedpoint.h"
#include "sweep.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Halvings of the interval between two values: the paper's slope step of
 *  0.005 gives a bracket of 3.1e-7 (the doubling slopes are printed to
 *  1e-5, the README's to 1e-6), `--vary ...:0.02` one of 1.2e-6.  The
 *  multipliers by central differences locate a doubling to no better
 *  (their noise: +-2.5e-6 in the slope, docs/studies.md). */
enum { WB_CONT_BISECTIONS = 14 };

/** An engine whose multipliers come from forward sensitivities (the
 *  reference: known to ~1e-9, a doubling's slope to ~1e-11) is bisected on
 *  until the bracket is below this: the paper's step of 0.005 takes 19
 *  halvings, 0.04 takes 22. */
#define WB_CONT_BRACKET_SENS 1e-8

/** The halvings of an interval of this width on engine e with the
 *  Jacobian's method m: WB_CONT_BISECTIONS, or more with forward
 *  sensitivities (WB_FP_SENS, or WB_FP_AUTO on an engine that has them),
 *  down to a bracket below WB_CONT_BRACKET_SENS. */
int wb_cont_bisections(const wb_engine_ops *e, wb_fp_method m, double width);

typedef enum wb_bif_kind {
    WB_BIF_PERIOD_DOUBLING, /**< a real multiplier through -1 */
    WB_BIF_FOLD,            /**< a real multiplier through +1 */
    WB_BIF_NEIMARK_SACKER   /**< a complex pair through the unit circle */
} wb_bif_kind;

/** "period_doubling", "fold", "neimark_sacker". */
const char *wb_bif_name(wb_bif_kind kind);

/** The multipliers outside the unit circle, by class. */
typedef struct wb_unstable {
    int below_m1; /**< real, below -1 */
    int above_p1; /**< real, above +1 */
    int complex;  /**< complex, modulus above 1 (pairs count two) */
} wb_unstable;

wb_unstable wb_cont_unstable(const wb_fixedpoint *fp);

/** Whether the count outside the unit circle differs between a and b, and
 *  if so (*kind) what crossed: an odd change below -1 a doubling, else an
 *  odd change above +1 a fold, else a change among the complex ones a
 *  Neimark-Sacker bifurcation. */
int wb_cont_crossed(const wb_unstable *a, const wb_unstable *b, wb_bif_kind *kind);

/** What else happened across a located change of the count. */
typedef enum wb_bif_jump {
    WB_JUMP_NONE,       /**< a crossing: the multiplier near the unit circle on both sides */
    WB_JUMP_MULTIPLIER, /**< the fixed point moves on continuously but the multiplier jumps
                             across the circle (off it by more than 0.05 on a side): the
                             map is not smooth there (a slip or a bounce starting) */
    WB_JUMP_ORBIT       /**< the fixed point itself jumps (by more than 1e-3): Newton
                             reached another orbit, not a bifurcation of this one */
} wb_bif_jump;

/** One bifurcation, located. */
typedef struct wb_bifurcation {
    wb_bif_kind kind;
    double value;       /**< the key's value: the bracket's midpoint */
    double lo, hi;      /**< the bracket: the lower side's count at lo, changed at hi */
    int bisections;     /**< wb_cont_bisections's, fewer if a midpoint had no fixed point or
                             (limited) the map's precision was reached */
    int limited;        /**< bisection stopped at a midpoint (least squares) whose multiplier
                             was within 2 of its uncertainties of the unit circle: [lo, hi]
                             is as precise as the engine's map allows */
    double re[2], im[2]; /**< the multiplier nearest the crossing (-1, +1, the circle) at lo and hi */
    wb_bif_jump jump;   /**< judged only after every bisection (else NONE) */
} wb_bifurcation;

enum {
    WB_CONT_STOP_LOST = 1,     /**< stop at the first value without a fixed point */
    WB_CONT_STOP_DOUBLING = 2  /**< stop at the first period doubling */
};

typedef struct wb_cont_plan {
    const wb_desc *base;
    const wb_engine_ops *engine;
    int period;             /**< the n of P^n */
    wb_fp_method method;    /**< the Jacobian's (WB_FP_AUTO: the engine's default), with
                                 WB_FP_NO_UNCERTAINTY where only the count matters */
    int halvings;           /**< > 0: bisect this many times, whatever the method
                                 (0: wb_cont_bisections's) */
    wb_vary vary;           /**< the key and its values */
    int stop;               /**< WB_CONT_STOP_* flags; 0: every value */
    /** each value's fixed point (converged or not), in order (nullable) */
    void (*on_point)(void *user, double value, const wb_fixedpoint *fp);
    /** each bifurcation as it is located (nullable) */
    void (*on_event)(void *user, const wb_bifurcation *b);
    void *user;
} wb_cont_plan;

typedef struct wb_cont_result {
    int points;             /**< values with a fixed point */
    int events;             /**< bifurcations located */
    double first_doubling;  /**< the first period doubling's value (not an orbit jump), NaN if none */
    double lost_at;         /**< the first value without a fixed point, NaN if none */
} wb_cont_result;

/** Continues p's fixed point along p->vary.  The bifurcations between two
 *  values are reported (on_event) before the second value's point
 *  (on_point): when the bisection shows that Newton reached another orbit
 *  at that value, the value is solved again from the bracket's near side,
 *  which keeps the continuation on its branch.  After a value without a
 *  fixed point the next starts again from the description's state (walked
 *  40 steps); no bifurcation is looked for across such a gap, nor between
 *  two values whose orbits differ in least period.  Returns WB_OK, or
 *  WB_ERR_INPUT before any solve for a parameter of an engine other than
 *  p->engine (wb_vary_check), or wb_fp_solve's error (a value that makes
 *  the description invalid: WB_ERR_INPUT, naming it).  On a rough map
 *  (least squares) a value whose fixed point has a multiplier within 2 of
 *  its uncertainties of the unit circle cannot tell which side it is on:
 *  it ends no bracket, and a crossing is looked for between the values on
 *  either side of it that can. */
int wb_continue(const wb_cont_plan *p, wb_cont_result *r, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
