/* walkbench — a population of walkers: a seeded Latin hypercube over a
 * documented design space (`walkbench bench --population N --seed S`).
 *
 * Each walker is a base scenario (of those given, the one whose slope is
 * nearest the walker's: Table I's or Table II's by default) with the
 * design space's WB_POP_NDIMS keys drawn from their ranges
 * (docs/population.md gives each range and its reason).  The draw is
 * GSL's Mersenne Twister (gsl_rng_mt19937, a sequence defined by its
 * algorithm, the same on every machine) stratified by a Latin hypercube:
 * each key's range is cut into N equal strata (equal in log for a
 * log-scaled key), every stratum holds exactly one walker, and the
 * strata of the keys are paired by independent random permutations.
 * Every drawn value is rounded to WB_POP_DIGITS significant digits, so a
 * walker is the same description to the bit on every machine (the last
 * bit of a libm's exp may differ; six digits do not) and is written
 * exactly as a scenario key's value.
 */
#ifndef WALKBENCH_POPULATION_H
#define WALKBENCH_POPULATION_H

#include "fixedpoint.h"
#include "walkbench/desc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Keys of the design space. */
/** Keys of the design space.  A hip mass (model.M) is not among them:
 *  the 3-D engines' builds have none (docs/model.md §8), so a walker with
 *  one would run on the reference alone. */
enum { WB_POP_NDIMS = 12 };

/** Significant digits each drawn value is rounded to. */
#define WB_POP_DIGITS 6

/** The largest population (a walker a unit of the journaled pool). */
#define WB_POP_MAX 10000

/** How a key's drawn value u (in the key's range) becomes the key's value. */
typedef enum wb_pop_scale {
    WB_POP_ABS,   /**< the value itself: the range is absolute */
    WB_POP_BASE,  /**< u times the base scenario's value (a body
                       dimension: the range is a factor around it) */
    WB_POP_OF     /**< u times the walker's value of key `of` (a ratio:
                       mud = u * mus keeps mud <= mus) */
} wb_pop_scale;

/** One key of the design space. */
typedef struct wb_pop_dim {
    const char *key;    /**< scenario key, "section.key": "model.gamma" */
    const char *name;   /**< column name with its unit: "gamma_rad",
                             "m_factor", "mud_over_mus" */
    double lo, hi;      /**< the range of u */
    int log;            /**< strata equal in log u (a range over a factor of
                             2 or more) */
    wb_pop_scale scale;
    const char *of;     /**< WB_POP_OF: the key it multiplies (drawn
                             before it) */
    const char *why;    /**< the range's reason, one line */
} wb_pop_dim;

/** The design space, in drawing order. */
extern const wb_pop_dim wb_pop_dims[WB_POP_NDIMS];

/** Draws n points (1 <= n <= WB_POP_MAX) of the Latin hypercube with
 *  seed (>= 1: GSL's mt19937 takes 0 as its default seed, 4357) into
 *  u[i * WB_POP_NDIMS + j], each in [0, 1): point i lies in stratum
 *  floor(n u) of every key, each stratum of a key taken once.  Returns
 *  WB_OK, WB_ERR_INPUT for a bad n or seed, WB_ERR_NOMEM. */
int wb_pop_lhs(int n, unsigned long seed, double *u, wb_error *err);

/** Walker from the unit point u[WB_POP_NDIMS]: the base of nbase
 *  scenarios whose slope is nearest the drawn slope (the first of two as
 *  near), with every key of the design space set both legs alike, and
 *  its initial state carried over from that base scaled to the walker's
 *  legs: the hip put where the base's stance foot stood as deep in the
 *  ground as the base's, the rates scaled by sqrt(g / l) (a walk's time
 *  scale), the speeds by sqrt(g l) (fixedpoint walks 40 steps from it, so
 *  it need only start a walk).  values[j] (nullable) receive the keys'
 *  values as set, *base (nullable) the base's index.  Returns WB_OK, or
 *  WB_ERR_INPUT when the walker is not a valid description (message
 *  naming the key). */
int wb_pop_walker(const wb_desc *bases, int nbase, const double u[WB_POP_NDIMS], wb_desc *out,
                  double values[WB_POP_NDIMS], int *base, wb_error *err);

/** Least step of wb_pop_gait's walk from the base: 1/16 of the way (four
 *  halvings of a first step that is the whole way). */
#define WB_POP_MIN_STEP (1.0 / 16)

/** Steps walked at each stage of it: a stable gait's error shrinks by its
 *  largest multiplier per step (0.25 to 0.7 over the default design
 *  space), 0.7^20 = 8e-4, a close start for Newton. */
#define WB_POP_WALK_STEPS 20

/** How a walker's gait was found. */
typedef struct wb_pop_gait_info {
    int base;            /**< the base it was walked from */
    int stages;          /**< stages walked */
    double reached;      /**< how far from the base to the walker (1: all
                              the way) */
} wb_pop_gait_info;

/** Most bases wb_pop_gait tries. */
#define WB_POP_MAX_BASES 16

/** The walker's periodic gait on the reference e, walked over from a
 *  base, the nbase bases tried in the order of their slopes' distance
 *  from the walker's until one reaches it (Table II's period-two gait at
 *  0.11 rad is fragile: few walkers are reached from it).  From a base:
 *  the base's gait (wb_fp_solve of period 2 from the base's state
 *  walked 40 steps: Table I's period one, Table II's period two), then
 *  the design space's keys moved together from the base's values to the
 *  walker's in stages, WB_POP_WALK_STEPS steps walked at each from the
 *  last stage's state, a stage's step halved when the walker falls (down
 *  to WB_POP_MIN_STEP) and doubled when it walks; then Newton's method
 *  from the walked state.  (The walker's own state, scaled from its
 *  base's, reaches a gait for only a third of the default design space's
 *  walkers: a passive gait's basin is small.)  *fp is the walker's
 *  (converged, and stable or not), or not converged with why.  Returns
 *  as wb_fp_solve. */
int wb_pop_gait(const wb_desc *bases, int nbase, const wb_desc *walker, const wb_engine_ops *e, wb_fixedpoint *fp,
                wb_pop_gait_info *info, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
